// The dashboard's page-free modules under Node's test runner (ctest dashboard.front_end): units
// read off output names, number formatting, the JSON reviver for protobuf's int64 strings and
// non-finite doubles, the Server-Sent-Events frame parser on chunks split anywhere, the study
// table's filter syntax, query strings, and the plots' decimation and options. The browser test
// (tests/browser) covers the pages themselves.
import {test} from 'node:test';
import assert from 'node:assert/strict';

import {fmtDuration, fmtNumber, isFinal, prettyUnit, stateName, unitOf, withUnit} from '../../clients/dashboard/src/format.js';
import {parseJson, withQuery} from '../../clients/dashboard/src/api.js';
import {readFrames} from '../../clients/dashboard/src/sse.js';
import {parseFilter} from '../../clients/dashboard/src/tables.js';
import {decimate, parallelOption, scatterOption} from '../../clients/dashboard/src/plots.js';

test('units come from the longest SI suffix of a name, and from _per_ ratios', () => {
  assert.equal(unitOf('guidance_stiffness_n_m'), 'N/m');   // _n_m before _m and _n
  assert.equal(unitOf('speed_m_s'), 'm/s');                // _m_s before _s
  assert.equal(unitOf('traction_force_rms_n'), 'N');
  assert.equal(unitOf('coupling_torque_nm'), 'N·m');
  assert.equal(unitOf('crown_position_m'), 'm');
  assert.equal(unitOf('torsion_frequency_hz'), 'Hz');
  assert.equal(unitOf('coupling_damping_degree'), '');     // a ratio has no unit
  assert.equal(unitOf('receptance.amplitude_m_per_n'), 'm/N');
  assert.equal(unitOf('wheel1_amplitude_rad_per_nm'), 'rad/(N·m)');
  assert.equal(withUnit('speed_m_s'), 'speed_m_s (m/s)');
  assert.equal(withUnit('stationary_creepage'), 'stationary_creepage');
  assert.equal(prettyUnit('N*m'), 'N·m');
  assert.equal(prettyUnit('m/s^2'), 'm/s²');
  assert.equal(prettyUnit('1'), '');
});

test('numbers keep five significant digits, exponents outside [1e-3, 1e6), and show NaN and infinity', () => {
  assert.equal(fmtNumber(668.3612), '668.36');
  assert.equal(fmtNumber(0.0121437), '0.012144');
  assert.equal(fmtNumber(2.5e7), '2.5e7');
  assert.equal(fmtNumber(0.00012345678), '1.2346e-4');
  assert.equal(fmtNumber(42), '42');
  assert.equal(fmtNumber(0), '0');
  assert.equal(fmtNumber(NaN), 'NaN');
  assert.equal(fmtNumber(-Infinity), '−∞');
  assert.equal(fmtNumber(null), '—');
  assert.equal(fmtNumber(1.5, 'N'), '1.5 N');
  assert.equal(fmtDuration(4200), '4.2 s');
  assert.equal(fmtDuration(125000), '2 min 5 s');
  assert.equal(fmtDuration(-1), '—');
  assert.equal(stateName('JOB_STATE_RUNNING'), 'running');
  assert.ok(isFinal('JOB_STATE_CANCELLED') && !isFinal('JOB_STATE_QUEUED'));
});

test("protobuf's JSON: the int64 fields the page counts with become numbers, non-finite doubles come back", () => {
  const v = parseJson('{"last_sequence": "2303", "job_id": "123", "options": "400", "best_objective": "NaN",' +
                      ' "bound": "-Infinity", "offset": "0", "nested": {"created_unix_ms": "1797545460543"}}');
  assert.equal(v.last_sequence, 2303);
  assert.equal(v.offset, 0);
  assert.equal(v.nested.created_unix_ms, 1797545460543);
  assert.equal(v.job_id, '123');   // an id stays a string, digits or not
  assert.equal(v.options, '400');  // not a counted field
  assert.ok(Number.isNaN(v.best_objective));
  assert.equal(v.bound, -Infinity);
});

test('query strings leave out empty values and repeat list values', () => {
  assert.equal(withQuery('/api/jobs', {state: 'running', page_size: 50, page_token: ''}), '/api/jobs?state=running&page_size=50');
  assert.equal(withQuery('/t', {filter: ['a:1:2', 'b::3']}), '/t?filter=a%3A1%3A2&filter=b%3A%3A3');
  assert.equal(withQuery('/t', {}), '/t');
});

// A body whose chunks are the given strings (as a network may split a stream anywhere).
function bodyOf(chunks) {
  const enc = new TextEncoder();
  return new ReadableStream({
    start(controller) {
      for (const c of chunks) controller.enqueue(enc.encode(c));
      controller.close();
    },
  });
}

async function framesOf(chunks) {
  const frames = [];
  await readFrames(bodyOf(chunks), (f) => frames.push(f));
  return frames;
}

test('event-stream frames: ids, events and data however the stream is split, heartbeats skipped', async () => {
  const stream = ': heartbeat\n\nid: 7\nevent: job\ndata: {"sequence": "7"}\n\n' +
                 'id: 8\r\nevent: job\r\ndata: line one\r\ndata: line two\r\n\r\n' +
                 'event: end\ndata:\n\n';
  const expected = [
    {id: '7', event: 'job', data: '{"sequence": "7"}'},
    {id: '8', event: 'job', data: 'line one\nline two'},
    {id: null, event: 'end', data: ''},
  ];
  assert.deepEqual(await framesOf([stream]), expected);
  // Every split point, CRLF pairs and multi-byte characters cut in two included.
  for (let k = 1; k < stream.length; ++k)
    assert.deepEqual(await framesOf([stream.slice(0, k), stream.slice(k)]), expected, `split at ${k}`);
  assert.deepEqual(await framesOf(['data: Δ', 'ζ\n\n']), [{id: null, event: 'message', data: 'Δζ'}]);
  // A frame without its blank line (the stream dropped) is not dispatched.
  assert.deepEqual(await framesOf(['id: 9\nevent: job\ndata: {}\n']), []);
});

test('study filters: "lo:hi", either side open, one number for exactly it, anything else refused', () => {
  assert.equal(parseFilter('speed_m_s', '5:20'), 'speed_m_s:5:20');
  assert.equal(parseFilter('speed_m_s', ' :20 '), 'speed_m_s::20');
  assert.equal(parseFilter('speed_m_s', '1e7:'), 'speed_m_s:1e7:');
  assert.equal(parseFilter('speed_m_s', '12.5'), 'speed_m_s:12.5:12.5');
  assert.equal(parseFilter('speed_m_s', '  '), null);
  assert.throws(() => parseFilter('speed_m_s', '1:2:3'), /lo:hi/);
  assert.throws(() => parseFilter('speed_m_s', 'fast:2'), /"fast" is not a number/);
});

test('decimation keeps the first and last rows and at most the asked-for number, evenly strided', () => {
  const n = 10001;
  const x = Array.from({length: n}, (_, i) => i);
  const {columns, stride} = decimate([x, x.map((v) => 2 * v)], 2000);
  assert.equal(columns[0].length, 2000);
  assert.equal(columns[0][0], 0);
  assert.equal(columns[0][1999], n - 1);
  assert.ok(Math.abs(stride - (n - 1) / 1999) < 1e-12);
  for (let k = 1; k < 2000; ++k) assert.ok(Math.abs(columns[0][k] - columns[0][k - 1] - stride) <= 1, `gap at ${k}`);
  assert.deepEqual(columns[1], columns[0].map((v) => 2 * v));  // rows stay rows
  const small = decimate([[1, 2, 3]], 2000);
  assert.deepEqual(small, {columns: [[1, 2, 3]], stride: 1});
});

test('parallel coordinates colour by the last axis over its finite range; scatters go large above a threshold', () => {
  const rows = [[1, 10], [2, NaN], [3, 30], [4, 20]];
  const p = parallelOption({axes: [{name: 'a'}, {name: 'b'}], rows});
  assert.equal(p.parallelAxis.length, 2);
  assert.equal(p.visualMap.min, 10);
  assert.equal(p.visualMap.max, 30);
  assert.equal(p.visualMap.dimension, 1);
  assert.equal(parallelOption({axes: [{name: 'a'}], rows: [[1], [1]]}).visualMap, undefined);  // no range, no colour scale
  const s = scatterOption({xLabel: 'x', yLabel: 'y', points: [[1, 2]]});
  assert.equal(s.series[0].type, 'scatter');
  assert.ok(s.series[0].large && s.series[0].largeThreshold > 1);  // one point is drawn as a symbol
});
