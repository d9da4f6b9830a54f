// An optimisation: the live history plot (objective and best objective per iterate event), then
// the result: status, the optimum table (variables and constraints, active ones highlighted),
// every scenario's outputs at the optimum against the reference, and the Pareto front if any.
import {fill, h} from '../dom.js';
import {showError} from '../errors.js';
import {fmtNumber, fmtValue, unitOf, withUnit} from '../format.js';
import {echart, linePlot, plotBox, scatterOption} from '../plots.js';

const kDefaultObjective = 'traction_force_rms_n';  // the reference problem's objective

function objectiveName(job) {
  return job.request?.optimisation?.objective || kDefaultObjective;
}

// The history plot, fed event by event; returns {add(event)}.
export function optimisationHistory(container, job) {
  const objective = objectiveName(job);
  const unit = unitOf(objective);
  // A Pareto front's events are its points (each one solve), not Ipopt iterates.
  const pareto = Boolean(job.request?.optimisation?.pareto);
  const {box, body, noteEl} = plotBox('history-plot', pareto ? 'Pareto front: points as they are solved' : 'Optimisation history',
    pareto ? `${objective} at each point of the front, against the event sequence number. Waiting for the first point…`
      : `${objective} at each iterate and the best feasible value so far, against the event sequence number. Waiting for the first iterate…`);
  container.append(box);
  const xs = [];
  const ys = [];
  const best = [];
  const plot = linePlot(body, {
    xLabel: 'event sequence',
    yLabel: withUnit('objective', unit),
    series: [{label: `objective (${unit || '-'})`, points: true}, {label: `best objective (${unit || '-'})`, dash: [6, 4], show: !pareto}],
    data: [xs, ys, best],
    integerX: true,
  });
  let frame = 0;
  body.dataset.points = '0';
  return {
    add(ev) {
      // Iterate events carry the current point; the state changes (accepted, started) do not.
      if (!ev.current_point || !Object.keys(ev.current_point).length) return;
      xs.push(ev.sequence);
      ys.push(ev.objective);
      // No best yet (no feasible iterate: NaN, or a Pareto point: no best point) is a gap.
      const hasBest = ev.best_point && Object.keys(ev.best_point).length && Number.isFinite(ev.best_objective);
      best.push(hasBest ? ev.best_objective : null);
      body.dataset.points = String(xs.length);
      noteEl.textContent = pareto
        ? `${xs.length} of ${ev.evaluations_total || '?'} points; latest: ${objective} ${fmtNumber(ev.objective, unit)}`
        : `${xs.length} iterates; latest: start ${(ev.start || 0) + 1}, iteration ${ev.iteration}, objective ${fmtNumber(ev.objective, unit)}`;
      if (!frame) frame = requestAnimationFrame(() => { frame = 0; plot.setData([xs, ys, best]); });
    },
  };
}

export function renderOptimisationResult(el, job, r, ctx) {
  const objective = r.pareto?.objective || objectiveName(job);
  const unit = unitOf(objective);
  const opt = r.optimum || {};
  const ref = r.reference || {};
  const change = ref.objective ? (opt.objective - ref.objective) / Math.abs(ref.objective) : NaN;
  const facts = [
    ['Status', h('span', {class: `status status-${r.status}`, testid: 'optimisation-status'}, r.status || '—')],
    ['Message', r.message || '—'],
    ['Iterations', String(r.iterations ?? 0)],
    ['Evaluations', String(r.evaluations ?? 0)],
  ];
  if (!r.pareto?.points?.length) {
    facts.push([`${objective} at the optimum`, fmtNumber(opt.objective, unit)],
               [`${objective} at the reference`, fmtNumber(ref.objective, unit)],
               ['Change', Number.isFinite(change) ? `${(100 * change).toFixed(2)} %` : '—']);
    if (Number.isFinite(opt.objective_time)) facts.push(['Time-domain re-check (optimum / reference)', `${fmtNumber(opt.objective_time, unit)} / ${fmtNumber(ref.objective_time, unit)}`]);
    if (Number.isFinite(r.kkt_residual)) facts.push(['KKT residual (relative)', fmtNumber(r.kkt_residual)]);
  }
  const parts = [
    h('dl', {class: 'summary', testid: 'optimisation-summary'}, facts.map(([k, v]) => [h('dt', {}, k), h('dd', {}, v)])),
  ];
  if (r.variable_reports?.length || r.constraints?.length || opt.variables) parts.push(optimumTable(r));
  if (r.outputs?.length) parts.push(scenarioOutputs(r.outputs, objective));
  fill(el, parts);
  if (r.pareto?.points?.length) paretoPlot(el, r.pareto, ctx);
}

function optimumTable(r) {
  const opt = r.optimum?.variables || {};
  const ref = r.reference?.variables || {};
  const reports = r.variable_reports?.length ? r.variable_reports
    : Object.keys(opt).map((name) => ({name, value: opt[name]}));
  const varRows = reports.map((v) => h('tr', {class: v.active_bound ? 'active' : ''},
    h('th', {scope: 'row'}, withUnit(v.name)),
    h('td', {class: 'num'}, fmtNumber(ref[v.name])),
    h('td', {class: 'num strong'}, fmtNumber(v.value ?? opt[v.name])),
    h('td', {class: 'num'}, fmtNumber(v.lower)),
    h('td', {class: 'num'}, fmtNumber(v.upper)),
    h('td', {}, v.active_bound || '—'),
    h('td', {class: 'num'}, fmtNumber(v.gradient))));
  const conRows = (r.constraints || []).map((c) => {
    const bound = [c.lower !== undefined ? `≥ ${fmtNumber(c.lower)}` : '', c.upper !== undefined ? `≤ ${fmtNumber(c.upper)}` : ''].filter(Boolean).join(', ');
    // A negative slack off the bound: the point breaks the constraint (e.g. stopped at max_iterations).
    const violated = !c.active && c.slack < 0;
    return h('tr', {class: c.active ? 'active' : violated ? 'violated' : '', testid: 'constraint-row'},
      h('th', {scope: 'row'}, c.name || c.output, c.scenario && !(c.name || '').includes(c.scenario) ? h('span', {class: 'muted'}, ` @ ${c.scenario}`) : null),
      h('td', {class: 'num'}, fmtValue(c.output, c.reference_value)),
      h('td', {class: 'num strong'}, fmtValue(c.output, c.value)),
      h('td', {}, `${bound} ${unitOf(c.output)}`.trim()),
      h('td', {class: 'num'}, fmtNumber(c.slack)),
      h('td', {}, c.active ? h('span', {class: 'badge active-badge'}, `active (${c.active_bound})`)
        : violated ? h('span', {class: 'badge violated-badge'}, 'violated') : 'no'),
      h('td', {class: 'num'}, c.active ? fmtNumber(c.sensitivity) : '—'));
  });
  const head = (...cols) => h('tr', {class: 'section-head'}, cols.map((c) => h('th', {scope: 'col'}, c)));
  return h('div', {class: 'table-wrap'},
    h('table', {class: 'data optimum', testid: 'optimum-table'},
      h('tbody', {class: 'variables'},
        head('Design variable', 'Reference', 'Optimum', 'Lower', 'Upper', 'Active bound', 'Gradient'), varRows),
      conRows.length ? h('tbody', {class: 'constraints'},
        head('Constraint', 'At reference', 'At optimum', 'Bound', 'Slack', 'Active', 'Sensitivity'), conRows) : null));
}

// The objective's change is coloured (lower is better); the other outputs' are not judged.
function scenarioOutputs(outputs, objective) {
  return h('div', {class: 'scenario-outputs', testid: 'scenario-outputs'}, outputs.map((s) => {
    const names = [...new Set([...Object.keys(s.reference || {}), ...Object.keys(s.optimum || {})])].sort();
    return h('details', {class: 'scenario', open: outputs.length <= 2},
      h('summary', {}, `Scenario ${s.scenario || '(reference)'}: ${names.length} outputs, optimum against reference`),
      h('div', {class: 'table-wrap'}, h('table', {class: 'data compact'},
        h('thead', {}, h('tr', {}, ['Output', 'Reference', 'Optimum', 'Change'].map((c) => h('th', {scope: 'col'}, c)))),
        h('tbody', {}, names.map((n) => {
          const a = s.reference?.[n];
          const b = s.optimum?.[n];
          const d = Number.isFinite(a) && Number.isFinite(b) && a !== 0 ? (b - a) / Math.abs(a) : NaN;
          return h('tr', {},
            h('th', {scope: 'row'}, n),
            h('td', {class: 'num'}, s.reference_errors?.[n] ? h('span', {class: 'err', title: s.reference_errors[n]}, 'failed') : fmtValue(n, a)),
            h('td', {class: 'num'}, s.optimum_errors?.[n] ? h('span', {class: 'err', title: s.optimum_errors[n]}, 'failed') : fmtValue(n, b)),
            h('td', {class: `num ${n !== objective ? '' : d < 0 ? 'better' : d > 0 ? 'worse' : ''}`}, Number.isFinite(d) ? `${(100 * d).toFixed(2)} %` : '—'));
        })))));
  }));
}

function paretoPlot(el, front, ctx) {
  const xLabel = withUnit(front.versus);
  const yLabel = withUnit(front.objective);
  const {box, body} = plotBox('pareto-plot', 'Pareto front',
    `${front.objective} against ${front.versus}${front.versus_scenario ? ` at ${front.versus_scenario}` : ''}; ` +
    `${front.points.length} points, dominated ones grey${front.monotone ? '' : ' (not monotone)'}.`);
  el.append(box);
  const pts = front.points.filter((p) => !p.dominated).map((p) => [p.versus, p.objective]).sort((a, b) => a[0] - b[0]);
  const dominated = front.points.filter((p) => p.dominated).map((p) => [p.versus, p.objective]);
  echart(body).then(({chart, dispose}) => {
    if (ctx.signal.aborted) { dispose(); return; }
    chart.setOption(scatterOption({xLabel, yLabel, points: pts, name: 'front', extra: [
      {name: 'front line', type: 'line', data: pts, symbol: 'none', lineStyle: {width: 1}},
      {name: 'dominated', type: 'scatter', data: dominated, itemStyle: {color: '#9aa3ad'}},
    ]}));
    ctx.signal.addEventListener('abort', dispose, {once: true});
  }, (e) => showError(e, 'Pareto plot'));
}
