// The study table, paged on the server (/table: 100 rows a page): click a header to sort
// (ascending, descending, off), a filter row of inputs filter-<column> taking "lo:hi" (either
// side may be empty, one number alone means exactly it), failed rows included, excluded or only.
// Never fetches more than a page; the latest query wins (older requests are aborted).
import {api} from './api.js';
import {fill, h, sortable} from './dom.js';
import {showError} from './errors.js';
import {fmtNumber, prettyUnit, unitOf} from './format.js';

const kPageRows = 100;         // rows per page (the spec's paging unit)
const kFilterDelay_ms = 350;   // typing in a filter waits this long before asking the server

// "lo:hi" → "col:lo:hi"; "" → null (no filter); a bad value → throws.
export function parseFilter(column, text) {
  const t = text.trim();
  if (!t) return null;
  const parts = t.includes(':') ? t.split(':') : [t, t];
  if (parts.length !== 2) throw new Error('use lo:hi');
  for (const p of parts) if (p.trim() !== '' && !Number.isFinite(Number(p))) throw new Error(`"${p}" is not a number`);
  return `${column}:${parts[0].trim()}:${parts[1].trim()}`;
}

export class StudyTable {
  // onQuery(query) whenever the filters change (the plots follow them); onColumns(columns) once.
  constructor(el, jobId, {signal, onQuery, onColumns}) {
    this.el = el;
    this.jobId = jobId;
    this.signal = signal;
    this.onQuery = onQuery;
    this.onColumns = onColumns;
    this.offset = 0;
    this.sort = null;        // {column, order}
    this.filters = {};       // column → "col:lo:hi"
    this.failed = 'include';
    this.columns = null;
    this.inflight = null;
    this.timer = 0;

    this.count = h('p', {class: 'study-count', testid: 'study-count'}, 'loading…');
    this.range = h('span', {class: 'muted'});
    this.prev = h('button', {type: 'button', class: 'btn', testid: 'study-prev-page', disabled: true}, '‹ Previous 100');
    this.next = h('button', {type: 'button', class: 'btn', testid: 'study-next-page', disabled: true}, 'Next 100 ›');
    this.failedSel = h('select', {testid: 'failed-filter', 'aria-label': 'failed rows'},
      h('option', {value: 'include'}, 'all rows'), h('option', {value: 'exclude'}, 'ok rows only'), h('option', {value: 'only'}, 'failed rows only'));
    this.thead = h('thead');
    this.tbody = h('tbody');
    this.table = h('table', {class: 'data study', testid: 'study-table'}, this.thead, this.tbody);
    fill(el,
      h('div', {class: 'toolbar'}, this.count, h('div', {class: 'spacer'}), h('label', {}, 'Rows ', this.failedSel)),
      h('div', {class: 'table-wrap study-wrap'}, this.table),
      h('div', {class: 'pager'}, this.prev, this.range, this.next));
    this.prev.addEventListener('click', () => { this.offset = Math.max(0, this.offset - kPageRows); this.load(); });
    this.next.addEventListener('click', () => { this.offset += kPageRows; this.load(); });
    this.failedSel.addEventListener('change', () => { this.failed = this.failedSel.value; this.changed(); });
    signal.addEventListener('abort', () => clearTimeout(this.timer), {once: true});
  }

  // The query without paging (for /table/sample too).
  query() {
    return {
      sort: this.sort?.column, order: this.sort?.order,
      filter: Object.values(this.filters), failed: this.failed,
    };
  }

  changed() {
    this.offset = 0;
    this.onQuery?.(this.query());
    this.load();
  }

  async load() {
    this.inflight?.abort();
    const ctrl = new AbortController();
    this.inflight = ctrl;
    const stop = () => ctrl.abort();
    this.signal.addEventListener('abort', stop, {once: true});
    this.table.classList.add('loading');
    try {
      const t = await api.table(this.jobId, {...this.query(), offset: this.offset, limit: kPageRows}, {signal: ctrl.signal});
      if (!this.columns) this.buildHead(t.columns);
      this.showRows(t);
    } catch (e) {
      if (!ctrl.signal.aborted) showError(e, 'study table');
    } finally {
      this.signal.removeEventListener('abort', stop);
      if (this.inflight === ctrl) { this.inflight = null; this.table.classList.remove('loading'); }
    }
  }

  buildHead(columns) {
    this.columns = columns;
    const names = h('tr', {}, h('th', {scope: 'col', class: 'rownum'}, '#'), columns.map((c) => {
      const unit = c.unit ? prettyUnit(c.unit) : unitOf(c.name);
      const th = h('th', {scope: 'col', class: `sortable role-${c.role}`, data: {column: c.name}, title: `${c.role}: click to sort`},
                   c.name, unit ? h('span', {class: 'unit'}, ` ${unit}`) : null);
      sortable(th, () => this.toggleSort(c.name));
      return th;
    }));
    const filters = h('tr', {class: 'filters'}, h('th', {}), columns.map((c) => {
      if (c.role === 'error') return h('th', {class: 'muted small'}, 'see Rows');
      const input = h('input', {type: 'text', class: 'filter', testid: `filter-${c.name}`, placeholder: 'lo:hi',
                                'aria-label': `filter ${c.name} (lo:hi)`, size: 8});
      input.addEventListener('input', () => this.filterChanged(c.name, input));
      return h('th', {}, input);
    }));
    fill(this.thead, names, filters);
    this.onColumns?.(columns);
  }

  filterChanged(column, input) {
    let f;
    try {
      f = parseFilter(column, input.value);
      input.classList.remove('invalid');
      input.title = '';
    } catch (e) {
      input.classList.add('invalid');
      input.title = e.message;
      return;
    }
    if (f) this.filters[column] = f; else delete this.filters[column];
    clearTimeout(this.timer);
    this.timer = setTimeout(() => this.changed(), kFilterDelay_ms);
  }

  toggleSort(column) {
    if (!this.sort || this.sort.column !== column) this.sort = {column, order: 'asc'};
    else if (this.sort.order === 'asc') this.sort = {column, order: 'desc'};
    else this.sort = null;
    for (const th of this.thead.querySelectorAll('th[data-column]')) {
      th.classList.toggle('sorted-asc', this.sort?.column === th.dataset.column && this.sort.order === 'asc');
      th.classList.toggle('sorted-desc', this.sort?.column === th.dataset.column && this.sort.order === 'desc');
    }
    this.offset = 0;
    this.load();
  }

  showRows(t) {
    const errIdx = t.columns.findIndex((c) => c.role === 'error');
    fill(this.tbody, (t.rows || []).map((row, i) => h('tr', {class: errIdx >= 0 && row[errIdx] ? 'failed' : ''},
      h('td', {class: 'rownum muted'}, String(t.offset + i + 1)),
      row.map((v, j) => (j === errIdx
        ? h('td', {class: 'err', title: v || ''}, v ? String(v).slice(0, 80) : '')
        : h('td', {class: 'num'}, fmtNumber(v)))))));
    const matched = t.matched_rows;
    const total = t.total_rows;
    this.count.textContent = `${matched} of ${total} rows`;
    const first = matched ? t.offset + 1 : 0;
    const last = t.offset + (t.rows || []).length;
    this.range.textContent = matched ? `rows ${first}–${last}` : 'no rows match';
    this.prev.disabled = t.offset <= 0;
    this.next.disabled = last >= matched;
  }
}
