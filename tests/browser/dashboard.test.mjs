// The dashboard in a real browser (issue 20): Debian's chromium driven by playwright-core against
// wheelset-server --http with a fresh store. Run by ctest as browser.dashboard (node --test), the
// paths in the environment (harness.mjs, paths()).
//
// The scenario: an optimisation started from the start page (after a form error shown next to its
// field; lines 0.5 Hz apart, no time-domain re-check), its events and history plot growing live and
// its result table; a finished study's table, filter and plots, its CSV downloaded and
// byte-compared with `wheelset job get --out-dir`; a long study started through the API and
// cancelled from the jobs page, the state turning cancelled without a reload; two jobs compared (a
// `differs` cell); the load time of a 10 000-row study's page (navigation start to its table rows
// and both plots drawn), printed; a store with users: the token box on the 401, a viewer's jobs
// page without action buttons. Any console error, page error or visible error box on a normal
// path fails the test. Screenshots: start.png, optimisation.png, study.png, jobs.png, compare.png
// in WHEELSET_SCREENSHOT_DIR.
import {after, before, test} from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';

import {cliStudyCsv, errorBoxText, kFinalStates, launchBrowser, paths, playwright, startServer, watchPage} from './harness.mjs';

const P = paths();
const {chromium} = playwright(P.nodeDir);

const kUi_ms = 20000;          // an element appears after an API answer (2 shared cores, a study computing beside)
const kJob_ms = 90000;         // a quick job finishes while the 10 000-row study computes on the other worker
const kBigStudy_ms = 150000;   // the 10 000-row study: about 9 s alone on one core, longer beside the rest
const kLive_ms = 20000;        // a state change reaches the page (its stream, else the jobs page's 2 s poll)
const kSample_ms = 20;         // how often the live view is sampled while the optimisation runs
const kViewport = {width: 1400, height: 1000};
const kNoReload = 'wheelsetNoReloadMarker';  // a window property that a reload would drop
// The optimisation's Ipopt iterations: the quick case's 3 take about 0.2 s (lines 0.5 Hz apart),
// too few samples of the page while they arrive; 12 take about a second. (The job waits in the
// queue until its page watches: see the blocker below.)
const kOptimisationIterations = 12;

// The 10 000-row study of the spec: 100 x 100 levels, one linearised output.
const kBigStudy = {study: {variables: [{name: 'guidance_stiffness_n_m', lower: 1e7, upper: 4e7, levels: 100},
                                       {name: 'coupling_damping_degree', lower: 0.05, upper: 0.5, levels: 100}],
                           outputs: ['traction_force_rms_n']}};
const kBigRows = 10000;
// Far longer than the test (cancelled from the jobs page).
const kLongStudy = {study: {variables: [{name: 'guidance_stiffness_n_m', lower: 1e7, upper: 4e7, levels: 20000}],
                            outputs: ['traction_force_rms_n']}};
// 8 speeds x 3 dampings = 24 rows in a moment; speeds above 22 m/s fail (the motor's synchronous
// speed): failed rows in the table and the CSV. (The speed operating point needs a base speed; every
// row sets its own.)
const kCsvStudy = {study: {base_case: {operating_point: 'OPERATING_POINT_SPEED', speed_m_s: 20},
                           variables: [{name: 'speed_m_s', lower: 5, upper: 40, levels: 8},
                                       {name: 'coupling_damping_degree', lower: 0.05, upper: 0.3, levels: 3}],
                           outputs: ['traction_force_rms_n', 'stationary_creepage']}};
const kCsvRows = 24;

let server;
let browser;
let context;
let bigStudyId;
const watchers = [];
const ids = {};

async function newPage(label) {
  const page = await context.newPage();
  const w = watchPage(page, label);
  watchers.push(w);
  page.on('dialog', (d) => d.accept());  // a confirm() before a cancel, if the page asks
  return {page, w};
}

async function noErrorBox(page, where) {
  const text = await errorBoxText(page);
  assert.equal(text, '', `${where}: the error box is shown on a normal path: ${text}`);
}

async function shot(page, name) {
  fs.mkdirSync(P.screenshots, {recursive: true});
  await page.screenshot({path: path.join(P.screenshots, name), fullPage: true});
}

// The end of a normal path: no error box, the screenshot, the page closed.
async function leave(page, where, png) {
  await noErrorBox(page, where);
  if (png) await shot(page, png);
  await page.close();
}

// Waits until the study's count reads "`text` rows" (e.g. "24 of 24").
async function studyCount(page, text) {
  await page.waitForFunction(([sel, t]) => document.querySelector(sel)?.textContent.includes(`${t} rows`),
                             [testid('study-count'), text], {timeout: kUi_ms});
}

const testid = (id) => `[data-testid="${id}"]`;

// In the page: performance.now() (ms since the navigation started) once the study table has rows
// and ECharts has finished rendering its scatter and parallel coordinates with data (painted,
// nothing progressive or animated left: plots.js's data-drawn); false before.
function studyRendered() {
  const rows = document.querySelectorAll('[data-testid="study-table"] tbody tr').length;
  const drawn = (id) => {
    const box = document.querySelector(`[data-testid="${id}"]`);
    return Number(box?.dataset.points) > 0 && box.dataset.drawn === box.dataset.points;
  };
  return rows > 0 && drawn('scatter-plot') && drawn('parallel-plot') ? performance.now() : false;
}

before(async () => {
  server = await startServer(P.server, P.site, ['--workers', '2', '--threads', '1']);
  // The 10 000-row study first: it computes while the rest runs.
  bigStudyId = (await server.api.startJob(kBigStudy)).job_id;
  browser = await launchBrowser({chromium, executablePath: P.chromium});
  context = await browser.newContext({acceptDownloads: true, viewport: kViewport});
});

after(async () => {
  await context?.close();
  await browser?.close();
  const code = await server?.stop();
  const errors = watchers.flatMap((w) => w.errors);
  if (!errors.length && code === 0) fs.rmSync(server.work, {recursive: true, force: true});
  else console.log(`dashboard: the server's log and store are kept in ${server?.work} (exit ${code})`);
});

test('start page: a form error next to its field, then an optimisation started', async () => {
  const {page, w} = await newPage('start');
  await page.goto(`${server.base}/#/start`);
  await page.locator(testid('start-page')).waitFor({timeout: kUi_ms});
  await page.locator(testid('field-guidance_stiffness_n_m')).waitFor({timeout: kUi_ms});
  await noErrorBox(page, 'the start page');
  await shot(page, 'start.png');
  await page.locator(testid('start-kind')).selectOption('optimisation');

  // A bad value: the server's 400 names reference_case_changes.guidance_stiffness_n_m.
  const ky = page.locator(testid('field-guidance_stiffness_n_m'));
  await w.expectErrors(async () => {
    await ky.fill('-1');
    await page.locator(testid('start-submit')).click();
    await page.locator(testid('field-error')).first().waitFor({timeout: kUi_ms});
  });
  const fieldErrors = page.locator(testid('field-error'));
  assert.equal(await fieldErrors.count(), 1, 'one field error');
  const message = await fieldErrors.innerText();
  assert.match(message, /guidance_stiffness_n_m/, `the field error names the field: ${message}`);
  assert.match(await ky.getAttribute('class'), /\binvalid\b/, 'the input is marked invalid');
  const nextToIt = await page.evaluate(() => {
    const input = document.querySelector('[data-testid="field-guidance_stiffness_n_m"]');
    const note = document.querySelector('[data-testid="field-error"]');
    return Boolean(input && note && input.parentElement.contains(note));
  });
  assert.ok(nextToIt, 'the message sits next to its input (the same container)');
  assert.match(await errorBoxText(page), /guidance_stiffness_n_m/, 'the error box shows it too');
  assert.match(page.url(), /#\/start$/, 'the page stays on the form');

  // The quick optimisation. Its page must watch before it iterates (on a loaded machine the page
  // takes longer to subscribe than the iterations take): both workers busy (the 10 000-row study
  // and this blocker), it waits in the queue until the blocker is cancelled.
  const blocker = (await server.api.startJob(kLongStudy)).job_id;
  await server.api.waitJob(blocker, ['JOB_STATE_RUNNING', ...kFinalStates], kJob_ms);
  await ky.fill('');
  await page.locator(testid('field-line_spacing_hz')).fill('0.5');
  await page.locator(testid('field-max_iterations')).fill(String(kOptimisationIterations));
  await page.locator(testid('field-time_recheck')).selectOption('false');
  await page.locator(testid('start-submit')).click();
  await page.waitForURL(/#\/job\/job-[0-9a-f]+$/, {timeout: kUi_ms});
  ids.optimisation = decodeURIComponent(page.url().split('#/job/')[1]);
  const job = await server.api.job(ids.optimisation);
  assert.equal(job.kind, 'JOB_KIND_OPTIMISATION');
  assert.equal(job.request.optimisation.max_iterations, kOptimisationIterations);
  assert.equal(job.request.optimisation.time_recheck, false);
  assert.equal(job.request.optimisation.reference_case_changes.line_spacing_hz, 0.5);
  assert.equal(job.request.optimisation.reference_case_changes.guidance_stiffness_n_m, undefined, 'the cleared field is not sent');

  // Live: the events list and the history plot's points grow while it runs, without a reload.
  await page.evaluate((k) => { window[k] = true; }, kNoReload);
  await page.waitForFunction((sel) => /queued|running|succeeded/.test(document.querySelector(sel)?.textContent || ''),
                             `${testid('job-page')} ${testid('job-state')}`, {timeout: kUi_ms});
  await server.api.call('POST', `/api/jobs/${blocker}/cancel`, {});
  const seen = {events: new Set(), points: new Set(), states: new Set()};
  const deadline = Date.now() + kJob_ms;
  for (;;) {
    const s = await page.evaluate(() => ({
      events: document.querySelectorAll('[data-testid="job-event"]').length,
      points: Number(document.querySelector('[data-testid="history-plot"]')?.dataset.points ?? -1),
      state: document.querySelector('[data-testid="job-page"] [data-testid="job-state"]')?.textContent.trim() || '',
    }));
    seen.events.add(s.events);
    seen.points.add(s.points);
    seen.states.add(s.state);
    if (/succeeded|failed|cancelled|interrupted/.test(s.state) || Date.now() > deadline) break;
    await page.waitForTimeout(kSample_ms);
  }
  const final = [...seen.states].pop();
  assert.match(final, /succeeded/, `the optimisation succeeds on the page (states seen: ${[...seen.states]})`);
  console.log(`dashboard: the optimisation's page saw ${[...seen.events]} events and ${[...seen.points]} plot points`);
  const growing = (set) => [...set].filter((n) => n > 0).length;
  assert.ok(growing(seen.events) >= 2, `events arrive live: counts seen ${[...seen.events]}`);
  assert.ok(growing(seen.points) >= 2, `the history plot grows live: points seen ${[...seen.points]} (events ${[...seen.events]})`);
  assert.ok(await page.evaluate((k) => window[k] === true, kNoReload), 'no reload');

  // The result: the optimum table with the reference problem's variables, the plot's points.
  const table = page.locator(testid('optimum-table'));
  await table.waitFor({timeout: kUi_ms});
  const text = await table.innerText();
  for (const v of ['guidance_stiffness_n_m', 'coupling_damping_degree', 'crown_position_m'])
    assert.match(text, new RegExp(v), `the optimum table lists ${v}`);
  const done = await server.api.job(ids.optimisation);
  const events = await page.locator(testid('job-event')).count();
  assert.equal(events, Number(done.last_sequence), 'every event in the list (fewer than 200)');
  assert.ok((await page.locator(`${testid('history-plot')} canvas`).count()) > 0, 'the history plot is drawn');
  await leave(page, 'the optimisation page', 'optimisation.png');
});

test('a finished study: table, filter, plots, and its CSV downloaded as the CLI writes it', async () => {
  const job = await server.api.startJob(kCsvStudy);
  ids.study = job.job_id;
  const done = await server.api.waitJob(ids.study, kFinalStates, kJob_ms);
  assert.equal(done.state, 'JOB_STATE_SUCCEEDED');
  const {page} = await newPage('study');
  await page.goto(`${server.base}/#/job/${ids.study}`);
  await page.locator(`${testid('study-table')} tbody tr`).first().waitFor({timeout: kUi_ms});
  await studyCount(page, `${kCsvRows} of ${kCsvRows}`);
  assert.equal(await page.locator(`${testid('study-table')} tbody tr`).count(), kCsvRows, 'every row on the first page');
  await page.waitForFunction(studyRendered, null, {timeout: kUi_ms});  // the scatter and parallel plots of the sample

  // The CSV: the download (Playwright's download event) against `wheelset job get --out-dir`.
  const [download] = await Promise.all([page.waitForEvent('download', {timeout: kUi_ms}),
                                        page.locator(testid('csv-download')).click()]);
  assert.equal(download.suggestedFilename(), `${ids.study}-study.csv`);
  const downloaded = fs.readFileSync(await download.path());
  const cli = cliStudyCsv(P.cli, server.grpcAddress, ids.study, path.join(server.work, 'job_get'));
  assert.ok(downloaded.equals(cli), `the downloaded CSV is the CLI's byte for byte (${downloaded.length} / ${cli.length} bytes)`);
  // The page shows the study's warnings as the CSV's "# warning:" lines say them (this study asks
  // for a linearised output without stability_margin_per_s: the note to request it).
  const csvWarnings = cli.toString().split('\n').filter((l) => l.startsWith('# warning: ')).map((l) => l.slice(11));
  assert.ok(csvWarnings.length > 0 && /stability_margin_per_s/.test(csvWarnings[0]), 'the CSV has the note');
  const shown = await page.locator(`${testid('study-warnings')} li`).allInnerTexts();
  assert.deepEqual(shown, csvWarnings, 'the page shows the CSV\'s warnings');

  // A filter on speed 10..20 m/s: the rows the CSV has there (inclusive bounds).
  const lines = cli.toString().split('\n').filter((l) => l && !l.startsWith('#'));
  const header = lines[0].split(',');
  const speed = header.indexOf('speed_m_s');
  const expected = lines.slice(1).filter((l) => { const v = Number(l.split(',')[speed]); return v >= 10 && v <= 20; }).length;
  await page.locator(testid('filter-speed_m_s')).fill('10:20');
  await studyCount(page, `${expected} of ${kCsvRows}`);
  assert.equal(await page.locator(`${testid('study-table')} tbody tr`).count(), expected, 'the filtered rows');
  await page.locator(testid('filter-speed_m_s')).fill('');
  await studyCount(page, `${kCsvRows} of ${kCsvRows}`);
  await leave(page, 'the study page', 'study.png');
});

test('a long study cancelled from the jobs page: cancelled live, without a reload', async () => {
  const job = await server.api.startJob(kLongStudy);
  ids.long = job.job_id;
  await server.api.waitJob(ids.long, ['JOB_STATE_RUNNING', ...kFinalStates], kJob_ms);
  const {page} = await newPage('jobs');
  await page.goto(`${server.base}/#/jobs`);
  const row = page.locator(`${testid('job-row')}[data-job-id="${ids.long}"]`);
  await row.waitFor({timeout: kUi_ms});
  assert.match(await row.locator(testid('job-state')).innerText(), /running|queued/);
  await page.evaluate((k) => { window[k] = true; }, kNoReload);
  await row.locator(testid('cancel-button')).click();
  await page.waitForFunction((sel) => /cancelled/.test(document.querySelector(sel)?.textContent || ''),
                             `${testid('job-row')}[data-job-id="${ids.long}"] ${testid('job-state')}`, {timeout: kLive_ms});
  assert.ok(await page.evaluate((k) => window[k] === true, kNoReload), 'no reload');
  assert.equal((await server.api.job(ids.long)).state, 'JOB_STATE_CANCELLED');
  for (const id of [ids.optimisation, ids.study, bigStudyId])
    await page.locator(`${testid('job-row')}[data-job-id="${id}"]`).waitFor({timeout: kUi_ms});
  await noErrorBox(page, 'the jobs page');
  await shot(page, 'jobs.png');

  // Two jobs compared: the finished study and the cancelled one (state and variables differ).
  for (const id of [ids.study, ids.long])
    await page.locator(`${testid('job-row')}[data-job-id="${id}"] ${testid('compare-check')}`).check();
  await page.locator(testid('compare-button')).click();
  await page.waitForURL(/#\/compare\//, {timeout: kUi_ms});
  const compare = page.locator(testid('compare-table'));
  await compare.waitFor({timeout: kUi_ms});
  const text = await compare.innerText();
  assert.ok(text.includes(ids.study) && text.includes(ids.long), 'a column per job');
  assert.ok((await compare.locator('.differs').count()) > 0, 'differing cells are marked');
  assert.match(await compare.locator('.differs').first().innerText(), /\S/);
  await leave(page, 'the compare page', 'compare.png');
});

test('a 10 000-row study: its page loads (table and plots)', async () => {
  const done = await server.api.waitJob(bigStudyId, kFinalStates, kBigStudy_ms);
  assert.equal(done.state, 'JOB_STATE_SUCCEEDED', `the 10 000-row study: ${done.state} ${done.error_message || ''}`);
  const {page} = await newPage('big study');
  await page.goto(`${server.base}/#/job/${bigStudyId}`, {waitUntil: 'commit'});
  const loaded = await page.waitForFunction(studyRendered, null, {timeout: kBigStudy_ms, polling: 'raf'});
  const ms = await loaded.jsonValue();
  console.log(`dashboard: ${kBigRows}-row study page loaded in ${Math.round(ms)} ms`);
  // Where the time went: each request's start and end since the navigation started.
  const requests = await page.evaluate(() => performance.getEntriesByType('resource')
    .filter((e) => e.name.includes('/api/') || e.name.includes('echarts'))
    .map((e) => `${new URL(e.name).pathname.replace(/^\/api\/jobs\/[^/]+/, '…')} ${Math.round(e.startTime)}–${Math.round(e.responseEnd)} ms`));
  console.log(`dashboard: its requests: ${requests.join(', ')}; load average ${os.loadavg()[0].toFixed(1)} on ` +
              `${os.cpus().length} cores`);
  assert.match(await page.locator(testid('study-count')).innerText(), new RegExp(`of ${kBigRows} rows`));
  await leave(page, 'the 10 000-row study page');
});

test('a store with users: the token box, then a viewer sees the jobs without actions', async () => {
  const guarded = await startServer(P.server, P.site, [], [['ada', 'admin'], ['vera', 'viewer']]);
  try {
    const job = await guarded.api.startJob(kCsvStudy);  // as ada
    await guarded.api.waitJob(job.job_id, kFinalStates, kJob_ms);
    const {page, w} = await newPage('token');
    // Without a token every call is a 401 (Chromium logs each): the token box.
    await w.expectErrors(async () => {
      await page.goto(`${guarded.base}/#/jobs`);
      await page.locator(testid('token-input')).waitFor({timeout: kUi_ms});
    });
    await page.locator(testid('token-input')).fill(guarded.tokens.vera);
    await page.locator(testid('token-save')).click();
    const row = page.locator(`${testid('job-row')}[data-job-id="${job.job_id}"]`);
    await row.waitFor({timeout: kUi_ms});
    await page.waitForFunction((sel) => /vera/.test(document.querySelector(sel)?.textContent || ''), testid('caller'),
                               {timeout: kUi_ms});
    assert.match(await page.locator(testid('caller')).innerText(), /viewer/, 'the header shows the caller and role');
    assert.equal(await page.locator(testid('token-input')).isVisible(), false, 'the token box is gone');
    for (const button of ['cancel-button', 'rerun-button', 'delete-button'])
      assert.equal(await row.locator(testid(button)).count(), 0, `a viewer gets no ${button}`);
    assert.equal(await page.evaluate(() => sessionStorage.length > 0), true, 'the token is kept in sessionStorage');
    // The owner filter asks the server: vera started nothing, ada the study.
    await page.locator(testid('owner-filter')).fill('vera');
    await row.waitFor({state: 'detached', timeout: kUi_ms});
    await page.locator(testid('owner-filter')).fill('ada');
    await row.waitFor({timeout: kUi_ms});
    await leave(page, 'the jobs page as a viewer');
  } finally {
    await guarded.stop();
    fs.rmSync(guarded.work, {recursive: true, force: true});
  }
});

test('no console error, page error or error box on the normal paths', () => {
  const errors = watchers.flatMap((w) => w.errors);
  assert.deepEqual(errors, []);
});
