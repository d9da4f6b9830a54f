// Two or more jobs side by side: kind, state, and a row for every field any of them has: the
// request's case fields (flattened: reference_case_changes.line_spacing_hz, base_case..., options),
// the optimum's variables and objective (optimisations), the values (forced), the summary's
// numbers (analyses). Cells that differ between the jobs get class "differs".
import {api} from '../api.js';
import {fill, h} from '../dom.js';
import {showError} from '../errors.js';
import {fmtTime, fmtValue, kindName, stateName} from '../format.js';

const kNotCompared = new Set(['created']);
const kMaxResultBytes = 4 * 1024 * 1024;  // results fetched for the comparison at most (a study's rows are not compared)

export async function renderComparePage(root, ids, signal) {
  const input = h('input', {type: 'text', testid: 'compare-ids', placeholder: 'job-…, job-…', value: ids.join(', '), size: 60,
                            'aria-label': 'job ids to compare'});
  const go = h('button', {type: 'submit', class: 'btn btn-primary'}, 'Compare');
  const onlyDiff = h('input', {type: 'checkbox', testid: 'only-differences'});
  const body = h('div', {class: 'compare-body'});
  const form = h('form', {class: 'toolbar'}, h('label', {}, 'Jobs ', input), go,
                 h('label', {class: 'inline'}, onlyDiff, ' only rows that differ'));
  fill(root, h('section', {class: 'page-compare', testid: 'compare-page'},
    h('div', {class: 'page-head'}, h('h1', {}, 'Compare jobs')), form, body));
  form.addEventListener('submit', (e) => {
    e.preventDefault();
    const list = input.value.split(/[\s,]+/).filter(Boolean);
    location.hash = `#/compare/${list.map(encodeURIComponent).join(',')}`;
  });
  onlyDiff.addEventListener('change', () => body.classList.toggle('only-differences', onlyDiff.checked));

  if (ids.length < 2) {
    fill(body, h('p', {class: 'muted'}, 'Choose two or more jobs: tick them on the ', h('a', {href: '#/jobs'}, 'Jobs'),
                 ' page and press Compare, or type their ids above.'));
    return;
  }
  fill(body, h('p', {class: 'muted'}, 'Loading…'));
  const jobs = await Promise.all(ids.map((id) => loadJob(id, signal)));
  const columns = jobs.map((j) => flatten(j));
  const keys = [];
  const seen = new Set();
  for (const c of columns) for (const k of c.keys()) if (!seen.has(k)) { seen.add(k); keys.push(k); }
  const rows = keys.map((k) => {
    const values = columns.map((c) => c.get(k));
    // Creation times always differ: not a difference of the designs.
    const differs = !kNotCompared.has(k) && new Set(values.map((v) => JSON.stringify(v ?? null))).size > 1;
    return h('tr', {class: differs ? 'differs' : 'same'},
      h('th', {scope: 'row', class: 'mono'}, k),
      values.map((v) => h('td', {class: `num${differs ? ' differs' : ''}`}, show(k, v))));
  });
  fill(body, h('div', {class: 'table-wrap'}, h('table', {class: 'data compare', testid: 'compare-table'},
    h('thead', {}, h('tr', {}, h('th', {scope: 'col'}, 'Field'),
      jobs.map((j) => h('th', {scope: 'col'}, h('a', {class: 'mono', href: `#/job/${encodeURIComponent(j.job_id)}`}, j.job_id))))),
    h('tbody', {}, rows))),
    h('p', {class: 'muted'}, `${keys.length} rows, ${rows.filter((r) => r.classList.contains('differs')).length} differ.`));
}

async function loadJob(id, signal) {
  try {
    const job = (await api.getJob(id, {signal})).job;
    if (!job.result && job.result_bytes > 0 && job.result_bytes <= kMaxResultBytes && kindName(job.kind) !== 'study') {
      job.result = await api.result(id, {signal});
    }
    return job;
  } catch (e) {
    if (!signal.aborted) showError(e, `job ${id}`);
    return {job_id: id, missing: true};
  }
}

function show(key, v) {
  if (v === undefined) return h('span', {class: 'muted'}, '—');
  return typeof v === 'number' ? fmtValue(key.split(' @ ')[0], v) : String(v);
}

// The job as field → value rows, in a stable order: job facts, request, result.
function flatten(job) {
  const out = new Map();
  if (job.missing) { out.set('kind', 'not found'); return out; }
  out.set('kind', kindName(job.kind));
  out.set('state', stateName(job.state));
  out.set('owner', job.owner || '');
  out.set('created', fmtTime(job.created_unix_ms));
  out.set('model_version', job.model_version || '');
  const req = job.request || {};
  const kind = Object.keys(req)[0];
  if (kind) {
    // The case first, under one name whatever the kind (so an optimisation's and a study's
    // line_spacing_hz share a row), then the rest of the request.
    const body = {...req[kind]};
    const path = kCaseOf[kind];
    let kase = body;
    for (const k of path.slice(0, -1)) kase = kase?.[k];
    const last = path[path.length - 1];
    if (kase && kase[last]) {
      walk(out, 'case', kase[last]);
      if (path.length === 1) delete body[last];
      else body[path[0]] = {...body[path[0]], [last]: undefined};
    }
    walk(out, `request.${kind}`, body);
  }
  const res = job.result || {};
  if (res.optimisation) {
    const o = res.optimisation;
    out.set('result.status', o.status);
    out.set('result.iterations', o.iterations);
    for (const [k, v] of Object.entries(o.optimum?.variables || {})) out.set(`optimum.${k}`, v);
    // The objective's name in the key gives the row its unit.
    const objective = job.request?.optimisation?.objective || 'traction_force_rms_n';
    out.set(`optimum.objective: ${objective}`, o.optimum?.objective);
    out.set(`reference.objective: ${objective}`, o.reference?.objective);
    // Every output at the optimum, by output then scenario (one output's rows side by side).
    const rows = [];
    for (const s of o.outputs || []) for (const [k, v] of Object.entries(s.optimum || {})) rows.push([`optimum.${k} @ ${s.scenario}`, v]);
    rows.sort((a, b) => (a[0] < b[0] ? -1 : a[0] > b[0] ? 1 : 0));
    for (const [k, v] of rows) out.set(k, v);
  }
  if (res.forced) for (const [k, v] of Object.entries(res.forced.values || {})) out.set(`values.${k}`, v);
  if (res.analysis) {
    try {
      walk(out, 'summary', JSON.parse(res.analysis.summary_json || '{}'), 2);
    } catch {
      // not JSON: nothing to compare
    }
  }
  return out;
}

// Where each kind's request keeps its case.
const kCaseOf = {
  optimisation: ['reference_case_changes'],
  study: ['base_case'],
  analysis: ['request', 'case'],
  forced: ['case'],
};

const kMaxDepth = 6;  // nested request fields flattened this deep (deeper ones as JSON)

function walk(out, prefix, value, depth = kMaxDepth) {
  if (value === null || value === undefined) return;
  if (Array.isArray(value)) {
    if (depth <= 0 || value.length > 20) { out.set(prefix, JSON.stringify(value)); return; }
    value.forEach((v, i) => {
      // a study's or an optimisation's variables by their names: the same variable lines up
      const label = v && typeof v === 'object' && v.name ? v.name : String(i);
      walk(out, `${prefix}[${label}]`, v, depth - 1);
    });
    return;
  }
  if (typeof value === 'object') {
    if (depth <= 0) { out.set(prefix, JSON.stringify(value)); return; }
    for (const [k, v] of Object.entries(value)) if (!(k === 'name' && /\]$/.test(prefix))) walk(out, `${prefix}.${k}`, v, depth - 1);
    return;
  }
  if (value === '') return;  // an unset string field (protobuf prints it empty)
  out.set(prefix, value);
}
