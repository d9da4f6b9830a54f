// Start a job from a form generated from GetModelInfo: one input per case field (placeholder:
// the default), the kind's own fields, then POST /api/jobs. A server error naming a field shows
// its message next to that input (data-testid="field-error", class "invalid") and in the error box.
import {api} from '../api.js';
import {fill, h} from '../dom.js';
import {showError} from '../errors.js';
import {unitOf, withUnit} from '../format.js';
import {loadModelInfo} from '../session.js';
import {kAnalyses, kEnumFields, kFlagFields, kIntegerFields} from '../case_fields.js';

const kKinds = ['optimisation', 'study', 'analysis', 'forced'];
const kDefaultStudyOutput = 'traction_force_rms_n';
const kDefaultStudyLevels = 5;  // StudyVariable.levels when unset

class FieldError extends Error {
  constructor(field, message) {
    super(message);
    this.field = field;
  }
}

export async function renderStartPage(root, signal) {
  const info = await loadModelInfo();
  if (signal.aborted) return;
  let defaults = {};
  try {
    defaults = JSON.parse(info.default_case_json || '{}');
  } catch {
    defaults = {};
  }
  const outputs = (info.outputs || []).map((o) => o.name);
  const numericFields = info.numeric_case_fields || [];

  const kindSel = h('select', {testid: 'start-kind', name: 'kind', 'aria-label': 'kind'}, kKinds.map((k) => h('option', {value: k}, k)));
  const submit = h('button', {type: 'submit', class: 'btn btn-primary', testid: 'start-submit'}, 'Start job');
  const submitError = h('span', {class: 'submit-error'});
  const sections = {
    optimisation: optimisationSection(outputs),
    study: studySection(numericFields, outputs),
    analysis: analysisSection(),
    forced: forcedSection(outputs),
  };
  const caseSection = caseFields(numericFields, defaults);
  // Only the chosen kind's fields are in the page (test ids stay unique); the others keep their
  // values while away.
  const kindSlot = h('div', {class: 'kind-slot'});
  const form = h('form', {class: 'start-form', novalidate: true},
    h('div', {class: 'card'}, h('h2', {}, 'What to run'), h('div', {class: 'field-row'}, h('label', {}, 'Kind ', kindSel)), kindSlot),
    caseSection.el,
    h('div', {class: 'form-actions'}, submit, submitError));
  fill(root, h('section', {class: 'page-start', testid: 'start-page'},
    h('div', {class: 'page-head'}, h('h1', {}, 'Start a job')),
    h('p', {class: 'muted'}, 'Blank fields keep their defaults (shown greyed). Units are SI, as in each field\u2019s name.'),
    form));

  const showKind = () => fill(kindSlot, sections[kindSel.value].el);
  kindSel.addEventListener('change', showKind);
  showKind();

  form.addEventListener('submit', async (e) => {
    e.preventDefault();
    clearFieldErrors(form);
    submitError.textContent = '';
    let body;
    try {
      const kase = caseSection.value();
      body = {[kindSel.value]: sections[kindSel.value].value(kase)};
    } catch (err) {
      if (err instanceof FieldError) { markField(form, err.field, err.message) || (submitError.textContent = err.message); return; }
      throw err;
    }
    submit.disabled = true;
    try {
      const r = await api.startJob(body, {signal});
      location.hash = `#/job/${encodeURIComponent(r.job.job_id)}`;
    } catch (err) {
      if (signal.aborted) return;
      showError(err, 'starting the job');
      if (err.field && !markField(form, err.field, err.message)) submitError.textContent = `${err.field}: ${err.message}`;
    } finally {
      submit.disabled = false;
    }
  });
}

// ---- errors next to fields

function clearFieldErrors(form) {
  for (const el of form.querySelectorAll('[data-testid="field-error"]')) el.remove();
  for (const el of form.querySelectorAll('.invalid')) el.classList.remove('invalid');
}

// The input a server field names: "reference_case_changes.line_spacing_hz", "base_case.seed",
// "request.case.speed_m_s", "variables[1].lower", "options.points", "max_iterations", ...
function inputFor(form, field) {
  let f = String(field).replace(/^(optimisation|study|analysis|forced)\./, '').replace(/^request\./, '');
  const variable = /^variables\[(\d+)\]\.?(\w*)/.exec(f);
  if (variable) {
    const row = form.querySelectorAll('[data-testid="study-variable"]')[Number(variable[1])];
    if (!row) return null;
    return row.querySelector(`[data-testid="variable-${variable[2] || 'name'}"]`) || row.querySelector('[data-testid="variable-name"]');
  }
  if (/^options(\.|$)/.test(f)) return form.querySelector('[data-testid="field-options"]');
  f = f.replace(/^(reference_case_changes|base_case|case)\./, '').replace(/^scenarios\[\d+\]\.case\./, '');
  f = f.replace(/^overrides\..*/, 'overrides').replace(/\[\d+\]$/, '');
  return form.querySelector(`[data-testid="field-${CSS.escape(f)}"]`);
}

function markField(form, field, message) {
  const input = inputFor(form, field);
  if (!input) return false;
  input.classList.add('invalid');
  const note = h('span', {class: 'field-error', testid: 'field-error', role: 'alert'}, message);
  // Beside the input (in its label); a study variable's under its row (the row stays one line).
  const row = input.closest('.variable-row');
  if (row) row.append(note);
  else input.insertAdjacentElement('afterend', note);
  const details = input.closest('details');
  if (details) details.open = true;
  input.focus();
  return true;
}

// ---- inputs

function numberInput(testid, placeholder, title) {
  return h('input', {type: 'text', inputmode: 'decimal', name: testid.replace(/^field-/, ''), testid, placeholder, title, size: 12});
}

function readNumber(input, field, {integer = false} = {}) {
  const t = input.value.trim();
  if (t === '') return undefined;
  const v = Number(t);
  if (!Number.isFinite(v)) throw new FieldError(field, `${field}: "${t}" is not a number`);
  if (integer && !Number.isInteger(v)) throw new FieldError(field, `${field}: ${t} is not an integer`);
  return v;
}

function triSelect(testid, defaultText) {
  return h('select', {testid, name: testid.replace(/^field-/, '')},
    h('option', {value: ''}, `default (${defaultText})`), h('option', {value: 'true'}, 'true'), h('option', {value: 'false'}, 'false'));
}

function labelled(name, input, hint = '') {
  const unit = unitOf(name);
  return h('div', {class: 'field'}, h('label', {}, h('span', {class: 'field-head'}, h('span', {class: 'field-name'}, name), unit ? h('span', {class: 'unit'}, unit) : null), input),
           hint ? h('span', {class: 'hint'}, hint) : null);
}

function outputsSelect(outputs, chosen, testid = 'field-outputs') {
  return h('select', {multiple: true, testid, name: 'outputs', size: Math.min(8, outputs.length)},
           outputs.map((o) => h('option', {value: o, selected: chosen.includes(o)}, withUnit(o))));
}

// ---- the case

function caseFields(numericFields, defaults) {
  const inputs = new Map();
  const numeric = numericFields.map((name) => {
    const d = defaults[name];
    const input = numberInput(`field-${name}`, d === null || d === undefined ? 'parameter set' : String(d), `default: ${d ?? 'the parameter set\u2019s value'}`);
    inputs.set(name, {input, kind: 'number'});
    return labelled(name, input);
  });
  const enums = Object.entries(kEnumFields).map(([name, values]) => {
    const sel = h('select', {testid: `field-${name}`, name},
      h('option', {value: ''}, `default (${defaults[name] ?? values[0][1]})`), values.map(([v, word]) => h('option', {value: v}, word)));
    inputs.set(name, {input: sel, kind: 'enum'});
    return labelled(name, sel);
  });
  const flags = kFlagFields.map((name) => {
    const sel = triSelect(`field-${name}`, String(defaults[name] ?? false));
    inputs.set(name, {input: sel, kind: 'flag'});
    return labelled(name, sel);
  });
  const overrides = h('textarea', {testid: 'field-overrides', name: 'overrides', rows: 3, cols: 50,
                                   placeholder: 'drive.guidance_stiffness=2.5e7  (one parameter-file key=value a line)'});
  const el = h('div', {class: 'card'}, h('h2', {}, 'The case'),
    h('div', {class: 'fields'}, numeric),
    h('details', {class: 'more-fields'}, h('summary', {}, 'Models, operating point, flags and parameter overrides'),
      h('div', {class: 'fields'}, enums, flags), labelled('overrides', overrides, 'parameter-file keys in their SI units')));
  return {
    el,
    value() {
      const out = {};
      for (const [name, {input, kind}] of inputs) {
        if (kind === 'number') {
          const v = readNumber(input, name, {integer: kIntegerFields.has(name)});
          if (v !== undefined) out[name] = v;
        } else if (input.value !== '') {
          out[name] = kind === 'flag' ? input.value === 'true' : input.value;
        }
      }
      const ov = parseLines(overrides, 'overrides');
      if (Object.keys(ov).length) {
        out.overrides = {};
        for (const [k, v] of Object.entries(ov)) {
          const x = Number(v);
          if (!Number.isFinite(x)) throw new FieldError('overrides', `overrides: ${k} = "${v}" is not a number`);
          out.overrides[k] = x;
        }
      }
      return out;
    },
  };
}

// "key=value" lines (blank lines and # comments skipped).
function parseLines(textarea, field) {
  const out = {};
  for (const raw of textarea.value.split('\n')) {
    const line = raw.trim();
    if (!line || line.startsWith('#')) continue;
    const eq = line.indexOf('=');
    if (eq <= 0) throw new FieldError(field, `${field}: "${line}" is not key=value`);
    out[line.slice(0, eq).trim()] = line.slice(eq + 1).trim();
  }
  return out;
}

// ---- the kinds

function optimisationSection(outputs) {
  const maxIt = numberInput('field-max_iterations', '100', 'Ipopt iterations per start');
  const starts = numberInput('field-starts', '1', 'starts (after the first: a Latin hypercube)');
  const recheck = triSelect('field-time_recheck', 'true');
  const objective = h('select', {testid: 'field-objective', name: 'objective'},
    h('option', {value: ''}, 'default (traction_force_rms_n)'), outputs.map((o) => h('option', {value: o}, withUnit(o))));
  const quick = h('button', {type: 'button', class: 'btn', testid: 'quick-optimisation',
                             title: 'line_spacing_hz 0.5, max_iterations 3, time_recheck false: a result in seconds'}, 'Quick trial settings');
  const el = h('div', {class: 'kind-fields'},
    h('div', {class: 'fields'},
      labelled('objective', objective, 'minimised over the reference scenarios'),
      labelled('max_iterations', maxIt), labelled('starts', starts),
      labelled('time_recheck', recheck, 'about 2 s: the optimum re-checked in the time domain')),
    h('p', {class: 'hint'}, 'The variables are the reference problem\u2019s (guidance stiffness, coupling damping, crown position); ',
      'the case fields below are applied to every reference scenario (reference_case_changes). ', quick));
  quick.addEventListener('click', () => {
    maxIt.value = '3';
    recheck.value = 'false';
    const spacing = el.closest('form')?.querySelector('[data-testid="field-line_spacing_hz"]');
    if (spacing) spacing.value = '0.5';
  });
  return {
    el,
    value(kase) {
      const r = {reference_case_changes: kase};
      const it = readNumber(maxIt, 'max_iterations', {integer: true});
      const st = readNumber(starts, 'starts', {integer: true});
      if (it !== undefined) r.max_iterations = it;
      if (st !== undefined) r.starts = st;
      if (recheck.value) r.time_recheck = recheck.value === 'true';
      if (objective.value) r.objective = objective.value;
      return r;
    },
  };
}

function studySection(numericFields, outputs) {
  const rows = h('div', {class: 'variables'});
  const add = h('button', {type: 'button', class: 'btn', testid: 'add-variable'}, '+ Variable');
  const design = h('select', {testid: 'field-design', name: 'design'},
    h('option', {value: ''}, 'grid (full factorial)'), h('option', {value: 'STUDY_DESIGN_LATIN_HYPERCUBE'}, 'Latin hypercube'));
  const samples = numberInput('field-samples', '16', 'Latin hypercube: cases');
  const outs = outputsSelect(outputs, outputs.includes(kDefaultStudyOutput) ? [kDefaultStudyOutput] : outputs.slice(0, 1));
  const addRow = (name = numericFields[0] || '') => {
    const nameSel = h('select', {testid: 'variable-name', 'aria-label': 'variable'}, numericFields.map((f) => h('option', {value: f, selected: f === name}, withUnit(f))));
    const row = h('div', {class: 'variable-row', testid: 'study-variable'},
      nameSel,
      h('label', {}, 'lower ', numberInput('variable-lower', 'lower')),
      h('label', {}, 'upper ', numberInput('variable-upper', 'upper')),
      h('label', {}, 'levels ', numberInput('variable-levels', String(kDefaultStudyLevels))),
      h('button', {type: 'button', class: 'btn btn-small', testid: 'remove-variable', 'aria-label': 'remove this variable'}, '×'));
    row.querySelector('[data-testid="remove-variable"]').addEventListener('click', () => row.remove());
    rows.append(row);
  };
  add.addEventListener('click', () => addRow());
  addRow(numericFields.includes('guidance_stiffness_n_m') ? 'guidance_stiffness_n_m' : numericFields[0]);
  const el = h('div', {class: 'kind-fields'},
    h('h3', {}, 'Variables'), rows, add,
    h('div', {class: 'fields'}, labelled('design', design), labelled('samples', samples, 'Latin hypercube only'),
      labelled('outputs', outs, 'Ctrl/Shift-click for several')),
    h('p', {class: 'hint'}, 'The case fields below are the base case every row starts from.'));
  return {
    el,
    value(kase) {
      const variables = [...rows.querySelectorAll('[data-testid="study-variable"]')].map((row, i) => {
        const get = (part, opts) => readNumber(row.querySelector(`[data-testid="variable-${part}"]`), `variables[${i}].${part}`, opts);
        const v = {name: row.querySelector('[data-testid="variable-name"]').value};
        const lower = get('lower');
        const upper = get('upper');
        const levels = get('levels', {integer: true});
        if (lower === undefined) throw new FieldError(`variables[${i}].lower`, 'lower is required');
        v.lower = lower;
        v.upper = upper === undefined ? lower : upper;
        if (levels !== undefined) v.levels = levels;
        return v;
      });
      const r = {base_case: kase, variables, outputs: [...outs.selectedOptions].map((o) => o.value)};
      if (design.value) r.design = design.value;
      const n = readNumber(samples, 'samples', {integer: true});
      if (n !== undefined) r.samples = n;
      return r;
    },
  };
}

function analysisSection() {
  const name = h('select', {testid: 'field-analysis', name: 'analysis'}, kAnalyses.map((a) => h('option', {value: a}, a)));
  const options = h('textarea', {testid: 'field-options', name: 'options', rows: 4, cols: 50, placeholder: 'points=400\nmodel=bending'});
  const el = h('div', {class: 'fields kind-fields'},
    labelled('analysis', name, 'as the wheelset program\u2019s command'),
    labelled('options', options, 'the command\u2019s options without "--", one key=value a line'));
  return {
    el,
    value(kase) {
      return {analysis: name.value, request: {case: kase, options: parseLines(options, 'options')}};
    },
  };
}

function forcedSection(outputs) {
  const outs = outputsSelect(outputs.filter((o) => o.includes('_time_')), []);
  const el = h('div', {class: 'fields kind-fields'},
    labelled('outputs', outs, 'none chosen: the four time-domain RMS values'));
  return {
    el,
    value(kase) {
      const chosen = [...outs.selectedOptions].map((o) => o.value);
      return chosen.length ? {case: kase, outputs: chosen} : {case: kase};
    },
  };
}

