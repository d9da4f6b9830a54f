// What the dashboard's browser test stands on: the paths from CMake (environment), a
// wheelset-server with a fresh store and --http on free loopback ports, its JSON API from Node,
// Debian's chromium through playwright-core, and a watch on every page's console and error box.
import {spawn, execFileSync} from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import {createRequire} from 'node:module';

const kStartup_ms = 10000;   // the server logs its two ports
const kShutdown_ms = 15000;  // SIGTERM to exit (streams ended, jobs interrupted)
const kPoll_ms = 100;        // job-state polling through the API
const kCommand_ms = 30000;   // one CLI command (`wheelset job get`)
// Chromium logs a failed response as a console error a moment after the fetch settles.
const kConsoleGrace_ms = 500;

// The paths CMake passes (tests/CMakeLists.txt, browser.dashboard's ENVIRONMENT).
export function paths() {
  const need = (name) => {
    const v = process.env[name];
    if (!v) throw new Error(`${name} is not set (run the test through ctest: browser.dashboard)`);
    return v;
  };
  return {
    server: need('WHEELSET_SERVER'),
    cli: need('WHEELSET_CLI'),
    site: need('WHEELSET_DASHBOARD_SITE'),
    screenshots: need('WHEELSET_SCREENSHOT_DIR'),
    nodeDir: need('WHEELSET_BROWSER_NODE_DIR'),  // where `npm ci` installed playwright-core
    chromium: process.env.WHEELSET_CHROMIUM || '/usr/bin/chromium',
  };
}

// playwright-core from the build tree's node_modules (the source tree has none).
export function playwright(nodeDir) {
  return createRequire(path.join(nodeDir, 'package.json'))('playwright-core');
}

// Chromium as the spec launches it: headless, no sandbox (root in a container), nothing that
// reaches the network, a fresh temporary profile per launch. Chromium 156's headless mode also
// builds the omnibox pop-up (a WebUI page of ~400 modules, in a renderer of its own) at start,
// at times while the page under test loads on this 2-core machine; a headless browser never shows
// it, and a user's browser builds it when the browser starts, not when a page loads.
export async function launchBrowser({chromium, executablePath}) {
  return chromium.launch({
    executablePath,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
           '--disable-component-update', '--disable-sync',
           '--disable-features=WebUIOmniboxPopup,WebUIOmniboxFullPopup,WebUIOmniboxAimPopup'],
  });
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

// A wheelset-server with a fresh store in a new temporary directory: {base, grpcAddress, work,
// log, api, tokens, stop()}; `users` [[name, role], ...] are added to the store first (tokens: name
// -> token; api then calls as the first of them).
export async function startServer(server, site, extra = [], users = []) {
  const work = fs.mkdtempSync(path.join(os.tmpdir(), 'wheelset_browser_'));
  const log = path.join(work, 'server.log');
  const tokens = {};
  for (const [name, role] of users) {
    const file = path.join(work, `${name}.token`);
    execFileSync(server, ['users', 'add', name, '--role', role, '--store', path.join(work, 'jobs.db'), '--token-out', file],
                 {timeout: kCommand_ms, stdio: 'pipe'});
    tokens[name] = fs.readFileSync(file, 'utf8').trim();
  }
  const out = fs.openSync(log, 'a');
  const proc = spawn(server, ['--listen', '127.0.0.1:0', '--http', '127.0.0.1:0', '--store', path.join(work, 'jobs.db'),
                              '--dashboard-dir', site, ...extra], {stdio: ['ignore', 'ignore', out]});
  // A test that dies before its after() leaves no server behind.
  process.once('exit', () => { if (proc.exitCode === null) proc.kill('SIGKILL'); });
  const deadline = Date.now() + kStartup_ms;
  let grpcPort = 0, httpPort = 0;
  while (Date.now() < deadline && (!grpcPort || !httpPort) && proc.exitCode === null) {
    for (const line of fs.readFileSync(log, 'utf8').split('\n')) {
      if (!line.startsWith('{')) continue;
      const doc = JSON.parse(line);
      if (doc.event === 'listening') grpcPort = doc.port;
      if (doc.event === 'http_listening') httpPort = doc.port;
    }
    if (!grpcPort || !httpPort) await sleep(50);
  }
  if (!grpcPort || !httpPort) {
    proc.kill('SIGKILL');
    throw new Error(`the server did not log its ports: ${fs.readFileSync(log, 'utf8').slice(-2000)}`);
  }
  const base = `http://127.0.0.1:${httpPort}`;
  return {
    base, work, log, tokens, grpcAddress: `127.0.0.1:${grpcPort}`, api: new Api(base, users.length ? tokens[users[0][0]] : ''),
    async stop() {
      if (proc.exitCode !== null) return proc.exitCode;
      const exited = new Promise((r) => proc.once('exit', (code) => r(code)));
      proc.kill('SIGTERM');
      const code = await Promise.race([exited, sleep(kShutdown_ms).then(() => 'timeout')]);
      if (code === 'timeout') proc.kill('SIGKILL');
      fs.closeSync(out);
      return code;
    },
  };
}

// The JSON API from Node (the checks' own calls: starting jobs, waiting for states).
export class Api {
  constructor(base, token = '') {
    this.base = base;
    this.token = token;
  }

  async call(method, route, body) {
    const init = {method, headers: this.token ? {Authorization: `Bearer ${this.token}`} : {}};
    if (body !== undefined) {
      init.headers['Content-Type'] = 'application/json';
      init.body = JSON.stringify(body);
    }
    const res = await fetch(this.base + route, init);
    const text = await res.text();
    let json = null;
    try { json = JSON.parse(text); } catch { /* not JSON */ }
    if (!res.ok) throw new Error(`${method} ${route}: ${res.status} ${text.slice(0, 300)}`);
    return json;
  }

  async startJob(request) { return (await this.call('POST', '/api/jobs', request)).job; }
  async job(id) { return (await this.call('GET', `/api/jobs/${id}`)).job; }

  // Polls until the job's state is one of `states` (names as in the API, JOB_STATE_...).
  async waitJob(id, states, timeout_ms) {
    const deadline = Date.now() + timeout_ms;
    let job = await this.job(id);
    while (!states.includes(job.state) && Date.now() < deadline) {
      await sleep(kPoll_ms);
      job = await this.job(id);
    }
    return job;
  }
}

export const kFinalStates = ['JOB_STATE_SUCCEEDED', 'JOB_STATE_FAILED', 'JOB_STATE_CANCELLED', 'JOB_STATE_INTERRUPTED'];

// `wheelset job get ID --server ADDRESS --out-dir DIR`'s study.csv, as bytes.
export function cliStudyCsv(cli, address, jobId, dir) {
  execFileSync(cli, ['job', 'get', jobId, '--server', address, '--out-dir', dir], {timeout: kCommand_ms, stdio: 'pipe'});
  return fs.readFileSync(path.join(dir, 'study.csv'));
}

// Every console error and page error of `page`, except while `expectErrors` runs (a path that
// provokes API errors on purpose: Chromium logs each 4xx response as a console error).
export function watchPage(page, label) {
  const seen = [];
  let expected = 0;
  page.on('console', (msg) => {
    if (msg.type() === 'error' && !expected) seen.push(`${label}: console error: ${msg.text()}`);
  });
  page.on('pageerror', (err) => { if (!expected) seen.push(`${label}: page error: ${err.message}`); });
  return {
    errors: seen,
    async expectErrors(fn) {
      expected += 1;
      try {
        return await fn();
      } finally {
        await sleep(kConsoleGrace_ms);
        expected -= 1;
      }
    },
  };
}

// The visible error box's text, or '' when it is hidden.
export async function errorBoxText(page) {
  const box = page.locator('[data-testid="error"]');
  return (await box.isVisible()) ? (await box.innerText()).trim() : '';
}
