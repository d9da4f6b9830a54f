// A job's progress from its last event: a fraction (null: unknown) and a text.
// Studies and analyses report evaluations_done / evaluations_total; an optimisation reports its
// Ipopt iteration (of max_iterations per start when the request is known).
import {h} from './dom.js';
import {isFinal, stateName} from './format.js';

const kDefaultMaxIterations = 100;  // StartOptimisationRequest.max_iterations when unset

export function progressOf(job, lastEvent) {
  const state = stateName(isFinal(job.state) ? job.state : (lastEvent?.state || job.state));
  if (state === 'succeeded') return {fraction: 1, text: '100 %'};
  if (state === 'queued') return {fraction: 0, text: 'queued'};
  const ev = lastEvent || {};
  let fraction = null;
  let text = '';
  if (ev.evaluations_total > 0) {
    fraction = Math.min(1, ev.evaluations_done / ev.evaluations_total);
    text = `${Math.round(100 * fraction)} % (${ev.evaluations_done} / ${ev.evaluations_total})`;
  } else if (ev.iteration > 0 || (ev.current_point && Object.keys(ev.current_point).length)) {
    const opt = job.request?.optimisation;
    const maxIt = opt ? (opt.max_iterations ?? kDefaultMaxIterations) : 0;
    const starts = opt ? (opt.starts ?? 1) : 1;
    const start = ev.start || 0;  // 0: the given start point
    const iteration = ev.iteration || 0;
    if (maxIt > 0) fraction = Math.min(1, (start * maxIt + iteration) / (starts * maxIt));
    text = `iteration ${iteration}${maxIt ? ` / ${maxIt}` : ''}${starts > 1 ? `, start ${start + 1} / ${starts}` : ''}`;
  } else if (state === 'running') {
    text = 'running';
  }
  if (state === 'failed' || state === 'cancelled' || state === 'interrupted') text = text ? `${state} at ${text}` : state;
  return {fraction, text};
}

// Whether an event says how far the job is (the state changes and the final event do not).
export function hasProgress(ev) {
  return ev.evaluations_total > 0 || (ev.current_point && Object.keys(ev.current_point).length > 0);
}

// The bar: role=progressbar with aria-valuenow (0..100, absent while unknown).
export function progressBar(testid = 'job-progress') {
  const fill = h('span', {class: 'progress-fill'});
  const label = h('span', {class: 'progress-label'});
  const el = h('div', {class: 'progress', testid, role: 'progressbar', 'aria-valuemin': '0', 'aria-valuemax': '100'},
               h('span', {class: 'progress-track'}, fill), label);
  el.update = ({fraction, text}, state = '') => {
    el.dataset.state = stateName(state);
    if (fraction === null || fraction === undefined) {
      // Unknown: moving stripes while it runs, an empty bar once it has ended.
      const running = !isFinal(state);
      el.removeAttribute('aria-valuenow');
      el.classList.toggle('indeterminate', running);
      fill.style.width = running ? '100%' : '0';
    } else {
      el.setAttribute('aria-valuenow', String(Math.round(100 * fraction)));
      el.classList.remove('indeterminate');
      fill.style.width = `${(100 * fraction).toFixed(1)}%`;
    }
    label.textContent = text;
  };
  return el;
}
