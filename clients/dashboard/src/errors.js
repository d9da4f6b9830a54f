// The visible error box (data-testid="error"): every API or page error lands here, never only
// in the console. Aborted requests (leaving a page) are not errors.
const kMaxShownErrors = 8;  // older ones drop off: the box stays readable

export function isAbort(err) {
  return Boolean(err) && (err.name === 'AbortError' || err.code === 'ABORTED');
}

export function describeError(err) {
  if (!err) return 'Unknown error';
  if (typeof err === 'string') return err;
  const parts = [];
  if (err.code) parts.push(err.code);
  if (err.status) parts.push(`HTTP ${err.status}`);
  const head = parts.length ? `${parts.join(' · ')}: ` : '';
  const field = err.field ? ` (field: ${err.field})` : '';
  return `${head}${err.message || String(err)}${field}`;
}

export function showError(err, context = '') {
  if (isAbort(err)) return;
  const box = document.getElementById('error-box');
  const list = document.getElementById('error-list');
  const text = (context ? `${context}: ` : '') + describeError(err);
  // The same message again (a poll failing every 2 s) is counted, not repeated.
  for (const li of list.children) {
    if (li.dataset.text === text) {
      const n = Number(li.dataset.count || 1) + 1;
      li.dataset.count = String(n);
      li.textContent = `${text} (×${n})`;
      box.hidden = false;
      return;
    }
  }
  const li = document.createElement('li');
  li.dataset.text = text;
  li.textContent = text;
  list.append(li);
  while (list.children.length > kMaxShownErrors) list.removeChild(list.firstChild);
  box.hidden = false;
}

export function clearErrors() {
  const list = document.getElementById('error-list');
  while (list.firstChild) list.removeChild(list.firstChild);
  document.getElementById('error-box').hidden = true;
}

export function installErrorBox() {
  document.getElementById('error-close').addEventListener('click', clearErrors);
  // A promise nobody caught or an exception in a handler: shown in the box (and not left as a
  // console error).
  window.addEventListener('unhandledrejection', (e) => {
    e.preventDefault();
    showError(e.reason, 'Unexpected error');
  });
  window.addEventListener('error', (e) => {
    if (e.error) {
      e.preventDefault();
      showError(e.error, 'Unexpected error');
    }
  });
}
