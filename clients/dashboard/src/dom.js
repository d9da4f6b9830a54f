// A tiny element builder: h('td', {class: 'num', testid: 'job-state'}, 'running').
// Props: class, testid (data-testid), title, text, html is never supported (no innerHTML of data),
// on: {event: handler}, data: {key: value} (data-* attributes), any other key as an attribute
// (false/null/undefined leave it out, true sets it empty).
export function h(tag, props = {}, ...children) {
  const el = document.createElement(tag);
  for (const [key, value] of Object.entries(props || {})) {
    if (value === undefined || value === null || value === false) continue;
    if (key === 'class') el.className = value;
    else if (key === 'testid') el.dataset.testid = value;
    else if (key === 'text') el.textContent = value;
    else if (key === 'on') for (const [ev, fn] of Object.entries(value)) el.addEventListener(ev, fn);
    else if (key === 'data') for (const [k, v] of Object.entries(value)) el.dataset[k] = v;
    else if (key === 'value') el.value = value;
    else if (key === 'checked' || key === 'disabled' || key === 'selected' || key === 'multiple') el[key] = Boolean(value);
    else el.setAttribute(key, value === true ? '' : String(value));
  }
  append(el, children);
  return el;
}

function append(el, children) {
  for (const child of children.flat(Infinity)) {
    if (child === undefined || child === null || child === false) continue;
    el.append(child instanceof Node ? child : document.createTextNode(String(child)));
  }
}

// A header cell that sorts: clickable, and focusable with Enter / Space (keyboard users).
export function sortable(th, onSort) {
  th.tabIndex = 0;
  th.addEventListener('click', onSort);
  th.addEventListener('keydown', (e) => {
    if (e.key === 'Enter' || e.key === ' ') {
      e.preventDefault();
      onSort();
    }
  });
  return th;
}

export function clear(el) {
  while (el.firstChild) el.removeChild(el.firstChild);
  return el;
}

// Replaces an element's children.
export function fill(el, ...children) {
  clear(el);
  append(el, children);
  return el;
}

// A collapsible block of pretty JSON.
export function jsonBlock(value, {summary = 'JSON', open = true, testid} = {}) {
  const text = typeof value === 'string' ? prettyJsonText(value) : JSON.stringify(value, jsonReplacer, 2);
  return h('details', {class: 'json', open, testid}, h('summary', {}, summary), h('pre', {}, text));
}

function prettyJsonText(text) {
  try {
    return JSON.stringify(JSON.parse(text), null, 2);
  } catch {
    return text;
  }
}

// JSON.stringify writes NaN and Infinity as null: keep them readable.
function jsonReplacer(_key, value) {
  return typeof value === 'number' && !Number.isFinite(value) ? String(value) : value;
}
