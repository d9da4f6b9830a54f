// The dashboard's entry: top bar (service, server version, caller), token box, error box and the
// hash router: #/jobs (default), #/job/<id>, #/compare/<id>,<id>[,...], #/start.
import {onUnauthenticated, setToken} from './api.js';
import {clear} from './dom.js';
import {clearErrors, installErrorBox, showError} from './errors.js';
import {loadModelInfo} from './session.js';
import {ensureEcharts} from './plots.js';
import {renderJobsPage} from './pages/jobs.js';
import {renderJobPage} from './pages/job.js';
import {renderComparePage} from './pages/compare.js';
import {renderStartPage} from './pages/start.js';

const routes = {
  jobs: (el, _arg, signal) => renderJobsPage(el, signal),
  job: (el, arg, signal) => renderJobPage(el, decodeURIComponent(arg || ''), signal),
  compare: (el, arg, signal) => renderComparePage(el, (arg || '').split(',').map((s) => decodeURIComponent(s.trim())).filter(Boolean), signal),
  start: (el, _arg, signal) => renderStartPage(el, signal),
};

let current = null;  // {ctrl: AbortController}: the page shown, stopped on navigation

function parseHash() {
  const path = (location.hash || '').replace(/^#\/?/, '');
  const slash = path.indexOf('/');
  const name = slash < 0 ? path : path.slice(0, slash);
  const arg = slash < 0 ? '' : path.slice(slash + 1);
  return routes[name] ? {name, arg} : {name: 'jobs', arg: ''};
}

function route() {
  if (current) current.ctrl.abort();  // stops the old page's streams, polls and fetches
  const {name, arg} = parseHash();
  for (const a of document.querySelectorAll('.nav a')) a.classList.toggle('active', a.dataset.route === name);
  const el = clear(document.getElementById('page'));
  const ctrl = new AbortController();
  current = {ctrl};
  Promise.resolve()
    .then(() => routes[name](el, arg, ctrl.signal))
    .catch((e) => { if (!ctrl.signal.aborted) showError(e); });
}

async function showWhoAmI() {
  const version = document.querySelector('[data-testid="server-version"]');
  const who = document.querySelector('[data-testid="caller"]');
  try {
    const info = await loadModelInfo({force: true});
    version.textContent = info.server_version || 'wheelset-server';
    version.title = [`model ${info.model_version || '?'}`, `revision ${info.git_revision || '?'}`].join('\n');
    const role = info.caller_role || 'admin';
    who.textContent = info.caller_name ? `${info.caller_name} · ${role}` : `open server · ${role}`;
    who.dataset.role = role;
  } catch (e) {
    version.textContent = e.status === 401 ? 'wheelset-server' : 'server unreachable';
    who.textContent = e.status === 401 ? 'token needed' : '';
    showError(e, 'model info');
  }
}

function installTokenBox() {
  const box = document.getElementById('token-box');
  const input = document.getElementById('token-input');
  onUnauthenticated(() => {
    box.hidden = false;
    input.focus();
  });
  document.getElementById('token-form').addEventListener('submit', (e) => {
    e.preventDefault();
    setToken(input.value.trim());
    input.value = '';
    box.hidden = true;
    clearErrors();  // the 401s the token answers
    showWhoAmI().then(route);
  });
}

installErrorBox();
installTokenBox();
window.addEventListener('hashchange', () => {
  clearErrors();  // errors belong to the page they happened on
  route();
});
// A job page most likely plots with ECharts (a study, a front): its 0.6 MB starts loading now, so
// that the browser compiles it while the page's first requests are answered.
if (parseHash().name === 'job') ensureEcharts().catch(() => {});  // a failure is reported where it is used
// The page's first requests go out beside GetModelInfo's, not after it: a page that needs the
// caller's role or the outputs' units awaits loadModelInfo() (the same call) with its own first fetch.
showWhoAmI();
route();
