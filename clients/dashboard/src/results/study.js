// A study: the server-paged table, a scatter of any two columns and parallel coordinates over
// every numeric column, both from /table/sample (at most kSampleRows rows, evenly spaced over the
// rows the filters match), and the CSV download (the server streams it).
import {api} from '../api.js';
import {fill, h} from '../dom.js';
import {showError} from '../errors.js';
import {fmtNumber, prettyUnit, withUnit} from '../format.js';
import {drawing, echart, parallelOption, plotBox, scatterOption} from '../plots.js';
import {StudyTable} from '../tables.js';

const kSampleRows = 2000;  // points a plot draws at most (the page stays responsive at 100 000 rows)

// Resolves once the table's first page and the plots are drawn.
export function renderStudyResult(el, job, {signal}) {
  const jobId = job.job_id;
  const csvBtn = h('button', {type: 'button', class: 'btn', testid: 'csv-download', title: 'The whole study as the CLI writes it'},
                   `Download ${jobId}-study.csv`);
  const tableBox = h('div', {class: 'study-table-box'});
  // The study's warnings (e.g. rows about an unstable regime), as study.csv's "# warning:" lines.
  const warningsBox = h('ul', {class: 'warnings', testid: 'study-warnings', hidden: true});
  const xSel = h('select', {testid: 'scatter-x', 'aria-label': 'scatter x'});
  const ySel = h('select', {testid: 'scatter-y', 'aria-label': 'scatter y'});
  const sampleNote = h('p', {class: 'plot-note', testid: 'sample-count'}, 'loading the sample for the plots…');
  const scatter = plotBox('scatter-plot', 'Scatter');
  const parallel = plotBox('parallel-plot', 'Parallel coordinates', 'Every numeric column of the sample; colour follows the last axis. Drag on an axis to brush.');
  scatter.box.querySelector('h3').append(' ', h('label', {class: 'inline'}, 'x ', xSel), ' ', h('label', {class: 'inline'}, 'y ', ySel));
  fill(el,
    h('div', {class: 'toolbar'}, h('div', {class: 'spacer'}), csvBtn),
    warningsBox,
    tableBox,
    sampleNote,
    h('div', {class: 'grid-2 plots'}, scatter.box, parallel.box));

  let sample = null;
  let query = {failed: 'include', filter: []};
  let sampleCtrl = null;
  let scatterChart = null;
  let parallelChart = null;
  const chartsReady = Promise.all([echart(scatter.body), echart(parallel.body)]).then(([s, p]) => {
    scatterChart = s;
    parallelChart = p;
    if (signal.aborted) { s.dispose(); p.dispose(); }
  });
  signal.addEventListener('abort', () => { scatterChart?.dispose(); parallelChart?.dispose(); }, {once: true});

  const table = new StudyTable(tableBox, jobId, {
    signal,
    onColumns: (columns) => {
      const numeric = columns.filter((c) => c.role !== 'error');
      const options = (sel) => fill(sel, numeric.map((c) => h('option', {value: c.name}, withUnit(c.name, c.unit))));
      options(xSel);
      options(ySel);
      const firstIn = numeric.find((c) => c.role === 'input');
      const firstOut = numeric.find((c) => c.role === 'output');
      if (firstIn) xSel.value = firstIn.name;
      if (firstOut) ySel.value = firstOut.name;
      else if (numeric[1]) ySel.value = numeric[1].name;
      drawScatter();  // the sample may have come before the columns
    },
    onQuery: (q) => { query = q; loadSample(); },
  });
  xSel.addEventListener('change', drawScatter);
  ySel.addEventListener('change', drawScatter);
  csvBtn.addEventListener('click', () => download(jobId, csvBtn, signal));

  async function loadSample() {
    sampleCtrl?.abort();
    const ctrl = new AbortController();
    sampleCtrl = ctrl;
    signal.addEventListener('abort', () => ctrl.abort(), {once: true});
    try {
      sample = await api.sample(jobId, {...query, sort: undefined, order: undefined, max_rows: kSampleRows}, {signal: ctrl.signal});
      await chartsReady;
      if (ctrl.signal.aborted) return;
      if (sample.warnings?.length && warningsBox.hidden) {
        fill(warningsBox, sample.warnings.map((w) => h('li', {}, w)));
        warningsBox.hidden = false;
      }
      const s = sample.rows.length;
      const m = sample.matched_rows;
      sampleNote.textContent = s < m ? `plot shows ${s} of ${m} rows (sampled evenly: about 1 in ${Math.round(sample.stride)})` : `plot shows ${s} of ${m} rows`;
      drawScatter();
      drawParallel();
    } catch (e) {
      if (!ctrl.signal.aborted) showError(e, 'study sample');
    }
  }

  function drawScatter() {
    if (!sample || !xSel.value || !scatterChart) return;
    const cols = sample.columns.map((c) => c.name);
    const xi = cols.indexOf(xSel.value);
    const yi = cols.indexOf(ySel.value);
    const points = sample.rows.filter((r) => Number.isFinite(r[xi]) && Number.isFinite(r[yi])).map((r) => [r[xi], r[yi]]);
    const xc = sample.columns[xi];
    const yc = sample.columns[yi];
    const option = scatterOption({xLabel: withUnit(xc.name, xc.unit), yLabel: withUnit(yc.name, yc.unit), points, name: `${points.length} rows`});
    option.tooltip.formatter = (p) => `${xc.name}: ${fmtNumber(p.value[0], prettyUnit(xc.unit))}<br>${yc.name}: ${fmtNumber(p.value[1], prettyUnit(yc.unit))}`;
    drawing(scatter.body, points.length);
    scatterChart.chart.setOption(option, true);
    scatter.noteEl.textContent = `${yc.name} against ${xc.name}: ${points.length} points`;
  }

  function drawParallel() {
    if (!parallelChart) return;
    const idx = sample.columns.map((c, i) => [c, i]).filter(([c]) => c.role !== 'error');
    const axes = idx.map(([c]) => ({name: withUnit(c.name, c.unit)}));
    const rows = sample.rows.filter((r) => idx.every(([, i]) => Number.isFinite(r[i]))).map((r) => idx.map(([, i]) => r[i]));
    drawing(parallel.body, rows.length);
    parallelChart.chart.setOption(parallelOption({axes, rows}), true);
  }

  // Settles when the first page and the plots are drawn (each reports its own failure).
  return Promise.all([table.load(), loadSample()]);
}

// The CSV with the Authorization header (no token in a URL) → a Blob → a download named
// <id>-study.csv, as the server's Content-Disposition says.
async function download(jobId, button, signal) {
  button.disabled = true;
  const label = button.textContent;
  button.textContent = 'Downloading…';
  try {
    const blob = await api.studyCsv(jobId, {signal});
    const url = URL.createObjectURL(blob);
    const a = h('a', {href: url, download: `${jobId}-study.csv`, hidden: true});
    document.body.append(a);
    a.click();
    a.remove();
    setTimeout(() => URL.revokeObjectURL(url), 10000);
  } catch (e) {
    showError(e, 'CSV download');
  } finally {
    button.disabled = false;
    button.textContent = label;
  }
}
