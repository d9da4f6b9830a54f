// A job's page: summary, progress, actions, the request (the case), the live events (newest
// first, the last kMaxEvents) and the result by kind. The events stream (SSE) from the start for
// an optimisation (its history plot) and from the last kMaxEvents for the others.
import {api} from '../api.js';
import {actionButtons} from '../actions.js';
import {fill, h, jsonBlock} from '../dom.js';
import {showError} from '../errors.js';
import {loadModelInfo} from '../session.js';
import {fmtBytes, fmtClock, fmtDuration, fmtNumber, fmtTime, isFinal, kindName, stateName} from '../format.js';
import {hasProgress, progressBar, progressOf} from '../progress.js';
import {watchJob} from '../sse.js';
import {optimisationHistory, renderOptimisationResult} from '../results/optimisation.js';
import {renderStudyResult} from '../results/study.js';
import {renderAnalysisResult} from '../results/analysis.js';
import {renderForcedResult} from '../results/forced.js';

const kMaxEvents = 200;  // events kept in the list (the store keeps them all)
const kEventsIdleWait_ms = 2000;  // a finished job's events wait for an idle page at most this long

export async function renderJobPage(root, jobId, signal) {
  const summary = h('dl', {class: 'summary'});
  const progress = progressBar('job-progress');
  const actions = h('div', {class: 'actions'});
  const requestBox = h('div', {class: 'request'});
  const eventsList = h('ol', {class: 'events', testid: 'job-events', reversed: true});
  const eventsNote = h('span', {class: 'muted'});
  const live = h('div', {class: 'live'});
  const resultBox = h('div', {class: 'result'});
  const title = h('h1', {}, 'Job ', h('span', {class: 'mono'}, jobId));
  fill(root,
    h('section', {class: 'page-job', testid: 'job-page'},
      h('div', {class: 'page-head'}, h('a', {href: '#/jobs', class: 'back'}, '‹ Jobs'), title, h('div', {class: 'spacer'}), actions),
      h('div', {class: 'grid-2'},
        h('section', {class: 'card'}, h('h2', {}, 'Summary'), summary, progress),
        h('section', {class: 'card events-card'}, h('h2', {}, 'Events ', eventsNote), eventsList)),
      live,
      h('section', {class: 'card'}, h('h2', {}, 'Result'), resultBox),
      h('section', {class: 'card'}, h('h2', {}, 'Request'), requestBox)));

  // The caller's role (the actions) and the outputs' units: GetModelInfo, asked for beside the job.
  const [response] = await Promise.all([api.getJob(jobId, {signal}), loadModelInfo().catch(() => null)]);
  let job = response.job;
  let lastEvent = null;
  let resultShown = false;
  let history = null;
  let eventCount = 0;

  const kind = kindName(job.kind);
  if (kind === 'optimisation') history = optimisationHistory(live, job);
  fill(requestBox, jsonBlock(job.request || {}, {summary: 'The request as the server stored it (the case)', testid: 'job-request'}));
  showSummary();
  fill(resultBox, h('p', {class: 'muted'}, isFinal(job.state) ? 'Loading the result…' : 'The result appears here when the job has finished.'));

  function showSummary() {
    const state = stateName(job.state);
    const waited = job.started_unix_ms && job.created_unix_ms ? fmtDuration(job.started_unix_ms - job.created_unix_ms) : '—';
    const ran = job.started_unix_ms ? fmtDuration((job.finished_unix_ms || Date.now()) - job.started_unix_ms) : '—';
    const rows = [
      ['Kind', h('span', {testid: 'job-kind'}, kind)],
      ['State', h('span', {class: `badge state-${state}`, testid: 'job-state'}, state)],
      ['Owner', job.owner || '—'],
      ['Created', fmtTime(job.created_unix_ms)],
      ['Started', `${fmtTime(job.started_unix_ms)} (waited ${waited})`],
      ['Finished', job.finished_unix_ms ? `${fmtTime(job.finished_unix_ms)} (ran ${ran})` : '—'],
      ['Model version', h('span', {class: 'mono'}, job.model_version || '—')],
      ['Result', job.result_bytes ? fmtBytes(job.result_bytes) : 'none yet'],
    ];
    if (job.rerun_of) rows.push(['Re-run of', h('a', {class: 'mono', href: `#/job/${encodeURIComponent(job.rerun_of)}`}, job.rerun_of)]);
    if (job.error_message) rows.push(['Message', h('span', {class: 'job-message', testid: 'job-message'}, job.error_message)]);
    fill(summary, rows.map(([k, v]) => [h('dt', {}, k), h('dd', {}, v)]));
    progress.update(progressOf(job, lastEvent), job.state);
    fill(actions, actionButtons(job, {onDone: afterAction}));
  }

  function afterAction(action, response) {
    if (action === 'rerun' && response?.job) location.hash = `#/job/${encodeURIComponent(response.job.job_id)}`;
    else if (action === 'delete') location.hash = '#/jobs';
    else refresh();
  }

  async function refresh() {
    try {
      job = (await api.getJob(jobId, {signal})).job;
      showSummary();
      if (isFinal(job.state)) await showResult();
    } catch (e) {
      if (!signal.aborted) showError(e, `job ${jobId}`);
    }
  }

  async function showResult() {
    if (resultShown) return;
    resultShown = true;
    const ctx = {signal, job};
    try {
      if (kind === 'study') {
        if (!job.result_bytes) fill(resultBox, noResult());
        else await renderStudyResult(resultBox, job, ctx);
        return;
      }
      let result = job.result;
      if (!result && job.result_bytes > 0) result = await api.result(jobId, {signal});
      if (!result) { fill(resultBox, noResult()); return; }
      if (kind === 'optimisation') renderOptimisationResult(resultBox, job, result.optimisation || {}, ctx);
      else if (kind === 'analysis') renderAnalysisResult(resultBox, result.analysis || {}, ctx);
      else if (kind === 'forced') renderForcedResult(resultBox, result.forced || {}, job);
      else fill(resultBox, jsonBlock(result, {summary: 'Result'}));
    } catch (e) {
      resultShown = false;
      if (!signal.aborted) showError(e, `result of ${jobId}`);
    }
  }

  function noResult() {
    const state = stateName(job.state);
    return h('p', {class: 'muted'}, state === 'succeeded' ? 'This job has no result.' : `The job ${state} without a result.`);
  }

  function addEvent(ev) {
    eventCount += 1;
    const state = stateName(ev.state);
    const bits = [];
    if (ev.evaluations_total > 0) {
      bits.push(`${ev.evaluations_done} / ${ev.evaluations_total}`);
    } else if (ev.current_point && Object.keys(ev.current_point).length) {
      bits.push(`start ${(ev.start || 0) + 1}, iteration ${ev.iteration}`, `objective ${fmtNumber(ev.objective)}`);
      if (ev.best_point && Object.keys(ev.best_point).length && Number.isFinite(ev.best_objective)) bits.push(`best ${fmtNumber(ev.best_objective)}`);
      if (ev.infeasibility) bits.push(`infeasibility ${fmtNumber(ev.infeasibility)}`);
    } else if (ev.evaluations_done > 0) {
      bits.push(`${ev.evaluations_done} evaluations`);
    }
    const li = h('li', {class: `event state-${state}`, testid: 'job-event', data: {sequence: ev.sequence}},
      h('span', {class: 'ev-seq mono'}, `#${ev.sequence}`),
      h('span', {class: 'ev-time'}, fmtClock(ev.unix_ms)),
      h('span', {class: `badge small state-${state}`}, state),
      h('span', {class: 'ev-text'}, [ev.message, bits.join(' · ')].filter(Boolean).join(' — ')));
    eventsList.insertBefore(li, eventsList.firstChild);
    while (eventsList.children.length > kMaxEvents) eventsList.removeChild(eventsList.lastChild);
    // The sequence numbers count every event of the job, the ones before this page's too.
    const all = Math.max(eventCount, ev.sequence || 0);
    const shown = eventsList.children.length;
    eventsNote.textContent = shown < all ? `(newest ${shown} of ${all})` : `(${all})`;
  }

  const after = kind === 'optimisation' ? 0 : Math.max(0, (job.last_sequence || 0) - kMaxEvents);
  const startEvents = () => watchJob(jobId, {
    after, signal,
    onEvent: (ev) => {
      if (hasProgress(ev)) lastEvent = ev;
      addEvent(ev);
      history?.add(ev);
      // A finished job's replayed events do not move its state back.
      if (!isFinal(job.state) && ev.state && ev.state !== 'JOB_STATE_UNSPECIFIED' && ev.state !== job.state) {
        job.state = ev.state;
        if (isFinal(ev.state)) refresh(); else showSummary();
      } else {
        progress.update(progressOf(job, lastEvent), job.state);
      }
    },
    onEnd: () => { if (!resultShown) refresh(); },
    onError: (e) => showError(e, `events of ${jobId}`),
  });
  if (isFinal(job.state) && kind !== 'optimisation') {
    // A finished job's events are its history: asked for once its result is drawn and the page
    // is idle, so that the result's requests and drawing come first (an optimisation's history
    // plot needs them at once).
    await showResult();
    const idle = window.requestIdleCallback || ((fn) => setTimeout(fn, 0));
    idle(() => { if (!signal.aborted) startEvents(); }, {timeout: kEventsIdleWait_ms});
    return;
  }
  startEvents();
  if (isFinal(job.state)) await showResult();
}
