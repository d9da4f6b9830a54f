// An analysis report: the summary JSON, the warnings, and each ReportTable as a line chart
// (x = its first numeric column, the other numeric columns as series, at most kMaxPlotPoints
// points) with its name; text columns in a table beside it. This covers the forced spectra and
// time histories, the Hopf and bifurcation diagrams, identification residuals, Campbell and
// start-up tables.
import {fill, h, jsonBlock} from '../dom.js';
import {fmtNumber, unitOf} from '../format.js';
import {decimate, linePlot} from '../plots.js';

const kMaxPlotPoints = 5000;  // decimated client-side beyond this (a time history has 100 000+)
const kMaxTextRows = 200;     // text-column rows listed (the CSV has them all)
const kMaxYAxes = 3;          // y axes of different units in one chart (more would squeeze the plot)

export function renderAnalysisResult(el, report, {signal}) {
  const parts = [
    h('p', {}, 'Analysis ', h('strong', {testid: 'analysis-name'}, report.analysis || '?'),
      report.model_version ? h('span', {class: 'muted'}, ` · ${report.model_version}`) : null),
  ];
  if (report.warnings?.length) {
    parts.push(h('ul', {class: 'warnings', testid: 'analysis-warnings'}, report.warnings.map((w) => h('li', {}, w))));
  }
  parts.push(jsonBlock(report.summary_json || '{}', {summary: 'Summary', open: !(report.tables?.length), testid: 'analysis-summary'}));
  const plots = h('div', {class: 'report-tables'});
  parts.push(plots);
  if (report.files?.length) {
    parts.push(h('div', {}, report.files.map((f) => jsonBlock(f.text, {summary: `File ${f.name}`, open: false}))));
  }
  fill(el, parts);
  const charts = [];
  for (const table of report.tables || []) charts.push(reportTable(plots, table));
  signal.addEventListener('abort', () => { for (const c of charts) c?.destroy(); }, {once: true});
}

function reportTable(container, table) {
  const numeric = (table.columns || []).filter((c) => c.values?.length);
  const text = (table.columns || []).filter((c) => c.text?.length);
  const card = h('section', {class: 'card plot-card report-table', data: {table: table.name}},
                 h('h3', {}, table.name || 'table'),
                 (table.comments || []).map((c) => h('p', {class: 'plot-note'}, c.replace(/^#\s*/, ''))));
  container.append(card);
  let chart = null;
  if (numeric.length >= 2) {
    const x = numeric[0];
    const ys = numeric.slice(1);
    const {columns, stride} = decimate([x.values, ...ys.map((c) => c.values)], kMaxPlotPoints);
    // One y scale per unit (amplitude in m/N and phase in rad do not share an axis).
    // Beyond kMaxYAxes units the series share one axis (its label lists the units).
    const distinct = [...new Set(ys.map((c) => unitOf(c.name)))];
    const units = distinct.length <= kMaxYAxes ? distinct : [distinct.filter(Boolean).join(', ')];
    const scaleOf = (c) => (units.length === 1 ? 'y0' : `y${units.indexOf(unitOf(c.name))}`);
    const n = x.values.length;
    card.append(h('p', {class: 'plot-note'}, `${ys.length} series against ${x.name}; ` +
      (stride > 1 ? `plot shows ${columns[0].length} of ${n} points (decimated)` : `${n} points`)));
    const body = h('div', {class: 'plot-body', testid: 'report-plot', data: {table: table.name}});
    const positive = (c) => c.every((v) => !Number.isFinite(v) || v > 0);
    // A log axis where every value on it is positive (a phase is not: its axis stays linear).
    const logScales = new Set(units.map((u, i) => `y${i}`).filter((k) => ys.every((c, j) => scaleOf(c) !== k || positive(columns[j + 1]))));
    const logX = h('input', {type: 'checkbox', disabled: !positive(columns[0])});
    const logY = h('input', {type: 'checkbox', disabled: logScales.size === 0});
    card.querySelector('h3').append(h('span', {class: 'spacer'}),
      h('label', {class: 'inline', title: 'logarithmic x axis (positive x only)'}, logX, ' log x'),
      h('label', {class: 'inline', title: 'logarithmic y axes where their values are positive'}, logY, ' log y'));
    card.append(body);
    const draw = () => {
      chart?.destroy();
      chart = linePlot(body, {
        xLabel: labelOf(x.name),
        yAxes: units.map((u, i) => ({
          scale: `y${i}`, label: u ? `value (${u})` : 'value', log: logY.checked && logScales.has(`y${i}`),
          firstSeries: ys.findIndex((c) => scaleOf(c) === `y${i}`),
        })),
        series: ys.map((c) => ({label: labelOf(c.name), scale: scaleOf(c)})),
        data: columns, logX: logX.checked,
      });
    };
    logX.addEventListener('change', draw);
    logY.addEventListener('change', draw);
    draw();
  } else if (numeric.length === 1) {
    card.append(h('p', {class: 'plot-note'}, `one numeric column (${numeric[0].name}): listed below`));
  }
  if (text.length || numeric.length === 1) card.append(textTable([...numeric.slice(0, 1), ...text]));
  return {destroy: () => chart?.destroy()};
}

function labelOf(name) {
  const unit = unitOf(name);
  return unit ? `${name} (${unit})` : name;
}

// The text columns (with the first numeric column as the key) as a table.
function textTable(columns) {
  const n = Math.max(...columns.map((c) => (c.values?.length || c.text?.length || 0)));
  const shown = Math.min(n, kMaxTextRows);
  const rows = [];
  for (let i = 0; i < shown; ++i) {
    rows.push(h('tr', {}, columns.map((c) => (c.values?.length
      ? h('td', {class: 'num'}, fmtNumber(c.values[i]))
      : h('td', {}, c.text[i] ?? '')))));
  }
  return h('div', {class: 'table-wrap'},
    h('table', {class: 'data compact', testid: 'report-text-table'},
      h('thead', {}, h('tr', {}, columns.map((c) => h('th', {scope: 'col'}, labelOf(c.name))))),
      h('tbody', {}, rows)),
    shown < n ? h('p', {class: 'muted'}, `first ${shown} of ${n} rows`) : null);
}
