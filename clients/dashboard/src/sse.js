// Server-Sent Events over fetch + ReadableStream (EventSource cannot send the Authorization
// header): parses id/event/data frames, reconnects with Last-Event-ID after a dropped stream,
// stops on `event: end` (the job is final) or `event: error`.
import {authHeaders, errorFromResponse, parseJson} from './api.js';

const kRetryFirst_ms = 500;     // first reconnect soon: a dropped stream is usually a restart
const kRetryMax_ms = 10000;     // then back off to this
const kMaxSilentRetries = 5;    // busy (429) / unavailable (503) answers in a row retried before showing one

// Calls onFrame({id, event, data}) per dispatched frame; resolves when the stream ends.
export async function readFrames(body, onFrame) {
  const reader = body.getReader();
  const decoder = new TextDecoder();
  let buffer = '';
  let frame = {id: null, event: '', data: []};
  const dispatch = () => {
    if (frame.data.length || frame.event) onFrame({id: frame.id, event: frame.event || 'message', data: frame.data.join('\n')});
    frame = {id: null, event: '', data: []};
  };
  for (;;) {
    const {value, done} = await reader.read();
    if (done) break;
    buffer += decoder.decode(value, {stream: true});
    let nl;
    while ((nl = buffer.search(/\r\n|\r|\n/)) >= 0) {
      // A CR that ends the chunk may be the first half of a CRLF: wait for the next chunk.
      if (nl === buffer.length - 1 && buffer[nl] === '\r') break;
      const line = buffer.slice(0, nl);
      buffer = buffer.slice(nl + (buffer.startsWith('\r\n', nl) ? 2 : 1));
      if (line === '') { dispatch(); continue; }
      if (line.startsWith(':')) continue;  // comment: the heartbeat
      const colon = line.indexOf(':');
      const field = colon < 0 ? line : line.slice(0, colon);
      let v = colon < 0 ? '' : line.slice(colon + 1);
      if (v.startsWith(' ')) v = v.slice(1);
      if (field === 'data') frame.data.push(v);
      else if (field === 'event') frame.event = v;
      else if (field === 'id') frame.id = v;
    }
  }
}

const sleep = (ms, signal) => new Promise((resolve) => {
  const t = setTimeout(resolve, ms);
  signal?.addEventListener('abort', () => { clearTimeout(t); resolve(); }, {once: true});
});

// Follows a job's events from after `after`: onEvent(jobEvent) per event, onEnd() after the
// final one, onError(err) when the stream cannot go on. Stops when `signal` aborts.
// Returns {close(), lastSequence()}.
export function watchJob(jobId, {after = 0, signal, onEvent, onEnd, onError} = {}) {
  const ctrl = new AbortController();
  if (signal) signal.addEventListener('abort', () => ctrl.abort(), {once: true});
  let last = after;
  let delay = kRetryFirst_ms;
  let busyRetries = 0;

  async function once() {
    const headers = {Accept: 'text/event-stream', ...authHeaders()};
    if (last > 0) headers['Last-Event-ID'] = String(last);  // a reconnect resumes here
    const res = await fetch(`/api/jobs/${encodeURIComponent(jobId)}/events?after=${after}`,
                            {headers, signal: ctrl.signal, cache: 'no-store'});
    if (!res.ok) {
      const err = errorFromResponse(res, await res.text());
      if ((res.status === 429 || res.status === 503) && ++busyRetries <= kMaxSilentRetries) return 'retry';
      throw err;
    }
    let outcome = 'retry';
    await readFrames(res.body, ({id, event, data}) => {
      if (outcome !== 'retry') return;
      if (event === 'job') {
        const ev = parseJson(data);
        const sequence = id !== null && /^\d+$/.test(id) ? Number(id) : ev.sequence || 0;
        if (sequence && sequence <= last) return;  // already had it (a resumed stream repeating one)
        if (sequence) last = sequence;
        delay = kRetryFirst_ms;
        busyRetries = 0;
        onEvent?.(ev);
      } else if (event === 'end') {
        outcome = 'end';
      } else if (event === 'error') {
        const body = parseJson(data || '{}');
        const e = body.error || {};
        // UNAVAILABLE: the server is going away ("reconnect"): resume after the last event.
        if (e.code === 'UNAVAILABLE' && ++busyRetries <= kMaxSilentRetries) return;
        outcome = 'error';
        onError?.(Object.assign(new Error(e.message || 'event stream error'),
                                {code: e.code || 'UNKNOWN', status: e.http_status || 0, field: e.field || ''}));
      }
    });
    return outcome;
  }

  (async () => {
    while (!ctrl.signal.aborted) {
      let outcome;
      try {
        outcome = await once();
      } catch (e) {
        if (ctrl.signal.aborted || e.name === 'AbortError') return;
        if (e.name === 'TypeError') outcome = 'retry';  // the network dropped: reconnect
        else { onError?.(e); return; }
      }
      if (outcome === 'end') { onEnd?.(); return; }
      if (outcome === 'error') return;
      await sleep(delay, ctrl.signal);
      delay = Math.min(2 * delay, kRetryMax_ms);
    }
  })();

  return {close: () => ctrl.abort(), lastSequence: () => last};
}
