// A forced response (time domain): the values with their units, the operating point and the
// resolved case.
import {fill, h, jsonBlock} from '../dom.js';
import {fmtNumber, unitOf} from '../format.js';

export function renderForcedResult(el, r) {
  const names = Object.keys(r.values || {}).sort();
  fill(el,
    h('dl', {class: 'summary'},
      h('dt', {}, 'Static friction μs'), h('dd', {}, fmtNumber(r.static_friction)),
      h('dt', {}, 'Running speed'), h('dd', {}, fmtNumber(r.speed_m_s, 'm/s'))),
    h('div', {class: 'table-wrap'},
      h('table', {class: 'data compact', testid: 'forced-table'},
        h('thead', {}, h('tr', {}, ['Output', 'Value', 'Unit'].map((c) => h('th', {scope: 'col'}, c)))),
        h('tbody', {}, names.map((n) => h('tr', {},
          h('th', {scope: 'row'}, n), h('td', {class: 'num'}, fmtNumber(r.values[n])), h('td', {}, unitOf(n) || '—')))))),
    r.case_json ? jsonBlock(r.case_json, {summary: 'The case as evaluated', open: false}) : null);
}
