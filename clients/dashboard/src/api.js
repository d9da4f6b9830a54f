// The JSON API of wheelset-server (--http): fetch with the caller's Bearer token, JSON errors
// thrown as ApiError {code, status, message, field}, protobuf's int64 strings as numbers.
const kTokenKey = 'wheelset.token';

// protobuf's JSON mapping writes int64 fields as strings; these are the ones the page reads as
// numbers (times, sequences, counts, sizes). Other strings stay strings (e.g. options "400").
const kInt64Fields = new Set([
  'created_unix_ms', 'started_unix_ms', 'finished_unix_ms', 'last_sequence', 'result_bytes',
  'sequence', 'unix_ms', 'evaluations_done', 'evaluations_total', 'events_deleted', 'total_bytes',
  'offset', 'total_rows', 'matched_rows', 'stride',
]);
// Doubles that are not finite come as these strings (e.g. best_objective before a feasible point).
const kNonFinite = {NaN: NaN, Infinity: Infinity, '-Infinity': -Infinity};

export class ApiError extends Error {
  constructor({code = 'UNKNOWN', http_status = 0, message = '', field = ''} = {}) {
    super(message || code);
    this.name = 'ApiError';
    this.code = code;
    this.status = http_status;
    this.field = field || '';
  }
}

export function getToken() {
  return sessionStorage.getItem(kTokenKey) || '';
}

let awaitingToken = false;  // a 401 came back: polls wait for a (new) token

export function setToken(token) {
  if (token) sessionStorage.setItem(kTokenKey, token);
  else sessionStorage.removeItem(kTokenKey);
  awaitingToken = false;
}

export function isAwaitingToken() {
  return awaitingToken;
}

export function authHeaders() {
  const token = getToken();
  return token ? {Authorization: `Bearer ${token}`} : {};
}

const unauthenticatedListeners = new Set();
export function onUnauthenticated(fn) {
  unauthenticatedListeners.add(fn);
}

function reviver(key, value) {
  if (typeof value !== 'string') return value;
  if (kInt64Fields.has(key) && /^-?\d+$/.test(value)) return Number(value);
  if (Object.prototype.hasOwnProperty.call(kNonFinite, value)) return kNonFinite[value];
  return value;
}

export function parseJson(text) {
  return JSON.parse(text, reviver);
}

// The error of a non-2xx answer: the server's {"error": {...}} when it sent one.
export function errorFromResponse(res, text) {
  let err = null;
  try {
    const body = JSON.parse(text);
    if (body && body.error) err = new ApiError({http_status: res.status, ...body.error});
  } catch {
    // not JSON: a proxy or a missing route; the text says what
  }
  if (!err) {
    const message = (text || '').trim().slice(0, 500) || res.statusText || 'request failed';
    err = new ApiError({code: `HTTP_${res.status}`, http_status: res.status, message});
  }
  if (res.status === 401) {
    awaitingToken = true;
    for (const fn of unauthenticatedListeners) fn(err);
  }
  return err;
}

// "/api/jobs" + {state: 'running', filter: ['a:1:2', 'b::3']} → "/api/jobs?state=running&filter=..."
export function withQuery(path, params = {}) {
  const q = new URLSearchParams();
  for (const [key, value] of Object.entries(params)) {
    if (value === undefined || value === null || value === '') continue;
    for (const v of Array.isArray(value) ? value : [value]) q.append(key, String(v));
  }
  const s = q.toString();
  return s ? `${path}?${s}` : path;
}

async function send(path, {method = 'GET', body, signal, accept = 'application/json'} = {}) {
  const headers = {Accept: accept, ...authHeaders()};
  const init = {method, headers, signal, cache: 'no-store'};
  if (method !== 'GET') {
    // POST and DELETE must carry this type (the server refuses others: CSRF).
    headers['Content-Type'] = 'application/json';
    init.body = JSON.stringify(body ?? {});
  }
  try {
    return await fetch(path, init);
  } catch (e) {
    if (e.name === 'AbortError') throw e;
    throw new ApiError({code: 'UNAVAILABLE', message: `the server did not answer ${method} ${path.split('?')[0]} (${e.message})`});
  }
}

export async function request(path, options = {}) {
  const res = await send(path, options);
  const text = await res.text();
  if (!res.ok) throw errorFromResponse(res, text);
  return text ? parseJson(text) : {};
}

const enc = encodeURIComponent;

export const api = {
  health: (o) => request('/api/health', o),
  modelInfo: (o) => request('/api/model-info', o),
  listJobs: ({state, kind, owner, page_size, page_token, with_payload} = {}, o) =>
    request(withQuery('/api/jobs', {state, kind, owner, page_size, page_token, with_payload}), o),
  getJob: (id, o) => request(`/api/jobs/${enc(id)}`, o),
  startJob: (jobRequest, o) => request('/api/jobs', {...o, method: 'POST', body: jobRequest}),
  cancelJob: (id, o) => request(`/api/jobs/${enc(id)}/cancel`, {...o, method: 'POST'}),
  rerunJob: (id, o) => request(`/api/jobs/${enc(id)}/rerun`, {...o, method: 'POST'}),
  deleteJob: (id, o) => request(`/api/jobs/${enc(id)}`, {...o, method: 'DELETE'}),
  result: (id, o) => request(`/api/jobs/${enc(id)}/result`, o),
  // query: {offset, limit, sort, order, filter: [...], failed}
  table: (id, query, o) => request(withQuery(`/api/jobs/${enc(id)}/table`, query), o),
  sample: (id, query, o) => request(withQuery(`/api/jobs/${enc(id)}/table/sample`, query), o),
  // The study's CSV as a Blob (fetched with the Authorization header: no token in a URL).
  async studyCsv(id, o = {}) {
    const res = await send(`/api/jobs/${enc(id)}/study.csv`, {...o, accept: 'text/csv'});
    if (!res.ok) throw errorFromResponse(res, await res.text());
    return res.blob();
  },
};
