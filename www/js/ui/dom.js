// The page's few DOM helpers. User text reaches the DOM only as text: `el` sets `text` through
// textContent and everything else as attributes or properties; nothing is parsed as HTML.
import { formatApiError } from '../protocol.js';

export const $ = (id) => document.getElementById(id);

const ATTRIBUTES = new Set(['role', 'for', 'title', 'type', 'value', 'placeholder']);

/** The attribute name of an `el` property written in camel case: `ariaLabel` -> `aria-label`. */
export const attributeName = (key) => key.replace(/[A-Z]/g, (c) => `-${c.toLowerCase()}`);

/** An element: `text` is its textContent, `class` its class, `on…` listeners, `aria…` / `data…` and a few names attributes, the rest properties. */
export function el(tag, props = {}, ...children) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(props)) {
    if (k === 'text') e.textContent = v;
    else if (k === 'class') e.className = v;
    else if (k.startsWith('on')) e.addEventListener(k.slice(2), v);
    else if (k.startsWith('aria') || k.startsWith('data') || ATTRIBUTES.has(k)) e.setAttribute(attributeName(k), v);
    else e[k] = v;
  }
  for (const c of children) if (c !== null && c !== undefined) e.append(c);
  return e;
}

/**
 * The parts of a source line with an error's columns marked (1-based, code points, end
 * exclusive): {before, marked, after} (null without a column) and the message.
 */
export function sourceErrorParts(source, error) {
  const lines = String(source).split(/\r\n|\r|\n/);
  let mark = null;
  if (Number.isInteger(error.column)) {
    const chars = Array.from(lines[(error.line ?? 1) - 1] ?? '');
    const start = Math.min(error.column, chars.length + 1) - 1;
    const end = Math.max(start + 1, Math.min((error.end_column ?? error.column + 1) - 1, chars.length + 1));
    mark = { before: chars.slice(0, start).join(''), marked: chars.slice(start, end).join('') || ' ', after: chars.slice(end).join('') };
  }
  return { mark, message: formatApiError(error) };
}

/** Shows `error` (an ApiError) under its source in `box`, the offending text marked; null hides the box. */
export function showSourceError(box, source, error) {
  if (!error) { box.hidden = true; box.replaceChildren(); return; }
  const { mark, message } = sourceErrorParts(source, error);
  box.replaceChildren();
  if (mark) box.append(mark.before, el('mark', { text: mark.marked }), mark.after);
  box.append(el('span', { class: 'msg', text: message }));
  box.hidden = false;
}

/** A caret block (`pre`) under a source line: the line, then the marker. */
export function showCaret(pre, c) {
  if (!c) return;
  pre.replaceChildren(document.createTextNode(`${c.line}\n`), el('span', { class: 'marker', text: c.marker }));
  pre.hidden = false;
}

/** A list of messages in words (`span.msg`) in `box`, hidden when empty; `problems` is a Map. */
export function showProblems(box, problems) {
  box.replaceChildren(...[...problems.values()].map((t) => el('span', { class: 'msg', text: t })));
  box.hidden = problems.size === 0;
}

export function download(name, text, type = 'application/json') {
  const url = URL.createObjectURL(new Blob([text], { type }));
  const a = el('a', { href: url, download: name });
  document.body.append(a);
  a.click();
  a.remove();
  setTimeout(() => URL.revokeObjectURL(url), 1000);
}

/**
 * Copies `text`; with a `button`, flashes the outcome on it and, with `what`, says it in the
 * live region `announce()` returns (the button's aria-label hides its new text from screen readers).
 */
export async function copyText(text, button = null, what = '', announce = () => null) {
  let ok = false;
  try {
    await navigator.clipboard.writeText(text);
    ok = true;
  } catch {
    const t = el('textarea', { value: text });
    t.value = text;
    document.body.append(t);
    t.select();
    try { ok = document.execCommand('copy'); } catch { ok = false; }
    t.remove();
  }
  if (button) {
    const old = button.textContent;
    button.textContent = ok ? 'copied' : 'copy failed';
    setTimeout(() => { button.textContent = old; }, 1200);
    const live = what ? announce() : null;
    if (live) live.textContent = ok ? `copied ${what}` : `could not copy ${what}`;
  }
  return ok;
}

/** The live region of the visible tab (copy outcomes are said there). */
export const visibleStatus = () => ($('panel-qe').hidden ? $('status') : $('qe-status'));

/** A "copy" button for `what` (its accessible name: "copy the coefficients of segment 0", not a row of identical "copy"s). */
export function copyButton(label, text, what = '') {
  const b = el('button', { type: 'button', class: 'icon', text: label, ariaLabel: what ? `copy ${what}` : 'copy' });
  b.addEventListener('click', () => copyText(typeof text === 'function' ? text() : text, b, what, visibleStatus));
  return b;
}
