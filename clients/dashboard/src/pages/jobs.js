// The jobs page: every job with kind, state, owner, progress and times; filters (state, kind and
// owner on the server, a job-id text on the page shown), sortable headers (within the page shown:
// the server pages newest first), paging by the server's page tokens (50 per page), cancel /
// re-run / delete as the role allows, and a selection to compare.
// Live without refresh: ListJobs is polled every 2 s (new jobs, state changes) and each running
// or queued job on the page (up to kMaxLiveStreams) streams its events for its progress.
import {api, isAwaitingToken} from '../api.js';
import {actionButtons} from '../actions.js';
import {fill, h, sortable} from '../dom.js';
import {showError} from '../errors.js';
import {fmtTime, isFinal, kindName, stateName} from '../format.js';
import {hasProgress, progressBar, progressOf} from '../progress.js';
import {loadModelInfo} from '../session.js';
import {watchJob} from '../sse.js';

const kPageSize = 50;          // jobs per page (the spec's paging unit)
const kPoll_ms = 2000;         // new jobs and state changes appear within this
// Each stream holds one of the browser's 6 connections to the server: leave room for the API.
const kMaxLiveStreams = 3;
const kOwnerDelay_ms = 400;    // typing an owner waits this long before asking the server

const kStates = ['', 'queued', 'running', 'succeeded', 'failed', 'cancelled', 'interrupted'];
const kKinds = ['', 'optimisation', 'study', 'analysis', 'forced'];
const kColumns = [
  {key: 'select', label: '', sortable: false},
  {key: 'job_id', label: 'Job'},
  {key: 'kind', label: 'Kind'},
  {key: 'state', label: 'State'},
  {key: 'owner', label: 'Owner'},
  {key: 'progress', label: 'Progress'},
  {key: 'created_unix_ms', label: 'Created'},
  {key: 'started_unix_ms', label: 'Started'},
  {key: 'finished_unix_ms', label: 'Finished'},
  {key: 'actions', label: '', sortable: false},
];

// Remembered across visits of the page in this tab: the selection to compare.
const selected = new Set();

export function renderJobsPage(root, signal) {
  const st = {
    tokens: [''],           // page tokens: tokens[i] fetches page i
    page: 0,
    next: '',
    jobs: [],
    sort: {key: 'created_unix_ms', dir: -1},
    lastEvent: new Map(),   // job id → its latest event (progress)
    streams: new Map(),     // job id → watcher
    rows: new Map(),        // job id → {tr, cells, actionsKey}
    loading: false,
    again: false,           // load() once more when the one in flight is done
  };

  const stateSel = h('select', {testid: 'state-filter', 'aria-label': 'state'},
                     kStates.map((s) => h('option', {value: s}, s || 'any state')));
  const kindSel = h('select', {testid: 'kind-filter', 'aria-label': 'kind'},
                    kKinds.map((k) => h('option', {value: k}, k || 'any kind')));
  const ownerIn = h('input', {type: 'search', testid: 'owner-filter', placeholder: 'user name', 'aria-label': 'owner',
                             title: 'Only the jobs this user started (the exact name; empty: everybody\'s)'});
  const textIn = h('input', {type: 'search', testid: 'text-filter', placeholder: 'job id, this page', 'aria-label': 'job id on this page'});
  const compareBtn = h('button', {type: 'button', class: 'btn btn-primary', testid: 'compare-button', disabled: true}, 'Compare selected');
  const prevBtn = h('button', {type: 'button', class: 'btn', testid: 'prev-page', disabled: true}, '‹ Newer');
  const nextBtn = h('button', {type: 'button', class: 'btn', testid: 'next-page', disabled: true}, 'Older ›');
  const pageInfo = h('span', {class: 'muted', testid: 'jobs-count'});
  const liveNote = h('span', {class: 'live-note', title: `The list is polled every ${kPoll_ms / 1000} s; progress of running jobs streams live.`}, 'live');
  const tbody = h('tbody');
  const headCells = kColumns.map((c) => {
    const th = h('th', {scope: 'col', class: c.sortable === false ? '' : 'sortable', data: {key: c.key}}, c.label);
    if (c.sortable !== false) sortable(th, () => {
      st.sort = st.sort.key === c.key ? {key: c.key, dir: -st.sort.dir} : {key: c.key, dir: 1};
      render();
    });
    return th;
  });
  const empty = h('p', {class: 'empty', hidden: true}, 'No jobs here. ', h('a', {href: '#/start'}, 'Start one'), '.');

  fill(root,
    h('section', {class: 'page-jobs', testid: 'jobs-page'},
      h('div', {class: 'page-head'},
        h('h1', {}, 'Jobs'), liveNote,
        h('div', {class: 'spacer'}),
        h('a', {class: 'btn btn-primary', href: '#/start'}, 'Start a job')),
      h('div', {class: 'toolbar'},
        h('label', {}, 'State ', stateSel), h('label', {}, 'Kind ', kindSel), h('label', {}, 'Owner ', ownerIn),
        h('label', {}, 'Find ', textIn),
        h('div', {class: 'spacer'}), compareBtn),
      h('div', {class: 'table-wrap'},
        h('table', {class: 'data jobs', testid: 'jobs-table'}, h('thead', {}, h('tr', {}, headCells)), tbody)),
      empty,
      h('div', {class: 'pager'}, prevBtn, pageInfo, nextBtn)));

  // A new server-side filter starts again from the newest page.
  const refilter = () => { st.tokens = ['']; st.page = 0; load(); };
  stateSel.addEventListener('change', refilter);
  kindSel.addEventListener('change', refilter);
  let ownerTimer = null;
  ownerIn.addEventListener('input', () => { clearTimeout(ownerTimer); ownerTimer = setTimeout(refilter, kOwnerDelay_ms); });
  textIn.addEventListener('input', render);
  prevBtn.addEventListener('click', () => { if (st.page > 0) { st.page -= 1; load(); } });
  nextBtn.addEventListener('click', () => {
    if (!st.next) return;
    st.tokens[st.page + 1] = st.next;
    st.page += 1;
    load();
  });
  compareBtn.addEventListener('click', () => {
    if (selected.size >= 2) location.hash = `#/compare/${[...selected].map(encodeURIComponent).join(',')}`;
  });

  async function load({quiet = false} = {}) {
    if (st.loading) {  // a filter changed while a page was on its way: ask again after it
      if (!quiet) st.again = true;
      return;
    }
    st.loading = true;
    try {
      // The caller's role decides the actions shown: GetModelInfo beside the first page (then at once).
      const query = {state: stateSel.value, kind: kindSel.value, owner: ownerIn.value.trim(), page_size: kPageSize,
                     page_token: st.tokens[st.page]};
      const [r] = await Promise.all([api.listJobs(query, {signal}), loadModelInfo().catch(() => null)]);
      st.jobs = r.jobs || [];
      st.next = r.next_page_token || '';
      render();
      follow();
    } catch (e) {
      if (!signal.aborted) showError(e, quiet ? 'refreshing the jobs' : 'listing the jobs');
    } finally {
      st.loading = false;
      if (st.again) { st.again = false; load(); }
    }
  }

  // Streams for the running and queued jobs on the page; closed for the others.
  function follow() {
    const live = st.jobs.filter((j) => !isFinal(j.state)).slice(0, kMaxLiveStreams);
    const wanted = new Set(live.map((j) => j.job_id));
    for (const [id, w] of st.streams) if (!wanted.has(id)) { w.close(); st.streams.delete(id); }
    for (const job of live) {
      if (st.streams.has(job.job_id)) continue;
      // The latest event is enough for the progress: start just before it.
      const after = Math.max(0, (job.last_sequence || 0) - 1);
      st.streams.set(job.job_id, watchJob(job.job_id, {
        after, signal,
        onEvent: (ev) => {
          if (hasProgress(ev)) st.lastEvent.set(job.job_id, ev);
          const j = st.jobs.find((x) => x.job_id === job.job_id);
          if (j && ev.state && ev.state !== 'JOB_STATE_UNSPECIFIED') j.state = ev.state;
          if (j) updateRow(j);
        },
        onEnd: () => { st.streams.delete(job.job_id); load({quiet: true}); },
        onError: (e) => { st.streams.delete(job.job_id); showError(e, `events of ${job.job_id}`); },
      }));
    }
  }

  function visibleJobs() {
    const text = textIn.value.trim().toLowerCase();
    const list = st.jobs.filter((j) => !text || j.job_id.toLowerCase().includes(text));
    const {key, dir} = st.sort;
    const value = (j) => {
      if (key === 'kind') return kindName(j.kind);
      if (key === 'state') return stateName(j.state);
      if (key === 'progress') return progressOf(j, st.lastEvent.get(j.job_id)).fraction ?? -1;
      return j[key] ?? '';
    };
    return list.map((j, i) => [j, i]).sort((a, b) => {
      const va = value(a[0]);
      const vb = value(b[0]);
      return (va < vb ? -dir : va > vb ? dir : 0) || a[1] - b[1];  // stable
    }).map(([j]) => j);
  }

  function render() {
    const list = visibleJobs();
    const keep = new Set(list.map((j) => j.job_id));
    for (const [id, row] of st.rows) if (!keep.has(id)) { row.tr.remove(); st.rows.delete(id); }
    list.forEach((job, i) => {
      const row = st.rows.get(job.job_id) || makeRow(job);
      updateRow(job);
      if (tbody.children[i] !== row.tr) tbody.insertBefore(row.tr, tbody.children[i] || null);
    });
    for (const th of headCells) {
      th.classList.toggle('sorted-asc', th.dataset.key === st.sort.key && st.sort.dir > 0);
      th.classList.toggle('sorted-desc', th.dataset.key === st.sort.key && st.sort.dir < 0);
    }
    empty.hidden = list.length > 0;
    prevBtn.disabled = st.page === 0;
    nextBtn.disabled = !st.next;
    const filtered = list.length === st.jobs.length ? '' : ` (${list.length} shown)`;
    pageInfo.textContent = `page ${st.page + 1} · ${st.jobs.length} jobs${filtered}`;
    updateCompare();
  }

  function makeRow(job) {
    const check = h('input', {type: 'checkbox', testid: 'compare-check', 'aria-label': `select ${job.job_id} to compare`, checked: selected.has(job.job_id)});
    check.addEventListener('change', () => {
      if (check.checked) selected.add(job.job_id); else selected.delete(job.job_id);
      updateCompare();
    });
    const cells = {
      id: h('td', {class: 'mono'}, h('a', {href: `#/job/${encodeURIComponent(job.job_id)}`}, job.job_id)),
      kind: h('td', {class: 'job-kind'}),
      state: h('td', {}, h('span', {class: 'badge', testid: 'job-state'})),
      owner: h('td', {class: 'owner'}),
      progress: h('td', {class: 'progress-cell'}, progressBar('job-progress')),
      created: h('td', {class: 'time'}),
      started: h('td', {class: 'time'}),
      finished: h('td', {class: 'time'}),
      actions: h('td', {class: 'actions'}),
    };
    const tr = h('tr', {testid: 'job-row', 'data-job-id': job.job_id},
                 h('td', {}, check), cells.id, cells.kind, cells.state, cells.owner, cells.progress,
                 cells.created, cells.started, cells.finished, cells.actions);
    const row = {tr, cells, check, actionsKey: ''};
    st.rows.set(job.job_id, row);
    return row;
  }

  function updateRow(job) {
    const row = st.rows.get(job.job_id);
    if (!row) return;
    const {cells} = row;
    const state = stateName(job.state);
    cells.kind.textContent = kindName(job.kind);
    const badge = cells.state.firstChild;
    badge.textContent = state;
    badge.className = `badge state-${state}`;
    cells.owner.textContent = job.owner || '—';
    cells.progress.firstChild.update(progressOf(job, st.lastEvent.get(job.job_id)), job.state);
    cells.created.textContent = fmtTime(job.created_unix_ms);
    cells.started.textContent = fmtTime(job.started_unix_ms);
    cells.finished.textContent = fmtTime(job.finished_unix_ms);
    row.check.checked = selected.has(job.job_id);
    const key = `${state}|${job.owner}`;
    if (row.actionsKey !== key) {
      row.actionsKey = key;
      fill(cells.actions, actionButtons(job, {compact: true, onDone: (kind, r) => afterAction(kind, job, r)}));
    }
  }

  function afterAction(kind, job, response) {
    if (kind === 'cancel' && response?.job) Object.assign(job, response.job);
    if (kind === 'delete') selected.delete(job.job_id);
    if (kind === 'cancel') updateRow(job);
    load({quiet: true});
  }

  function updateCompare() {
    compareBtn.disabled = selected.size < 2;
    compareBtn.textContent = selected.size ? `Compare selected (${selected.size})` : 'Compare selected';
  }

  load();
  const timer = setInterval(() => { if (!document.hidden && !isAwaitingToken()) load({quiet: true}); }, kPoll_ms);
  signal.addEventListener('abort', () => {
    clearInterval(timer);
    for (const w of st.streams.values()) w.close();
  }, {once: true});
}
