// The scene in the URL fragment (share links, embedding) and the defensive copy of any problem
// that comes from outside (a file, a fragment, a fetched scene): only JSON data survives, keys
// that could reach Object.prototype are dropped, sizes are bounded. The solver validates the
// content itself; this only guarantees the page handles plain, bounded data.
//   #scene=<base64url of the problem JSON>[&embed=1][&hide=0,2][&solve=1]

export const MAX_FRAGMENT = 200_000;
export const MAX_DEPTH = 40;
export const MAX_ITEMS = 20_000;
const BAD_KEYS = new Set(['__proto__', 'constructor', 'prototype']);

/** A plain-data copy of `value` (objects, arrays, strings, finite numbers, booleans, null); throws RangeError when too big or too deep. */
export function safeCopy(value, depth = 0, budget = { items: MAX_ITEMS }) {
  if (depth > MAX_DEPTH) throw new RangeError('the data is nested too deeply');
  if (--budget.items < 0) throw new RangeError('the data has too many items');
  if (value === null || typeof value === 'boolean' || typeof value === 'string') return value;
  if (typeof value === 'number') return Number.isFinite(value) ? value : null;
  if (Array.isArray(value)) return value.map((v) => safeCopy(v, depth + 1, budget));
  if (typeof value === 'object') {
    const out = {};
    for (const key of Object.keys(value)) {
      if (BAD_KEYS.has(key)) continue;
      out[key] = safeCopy(value[key], depth + 1, budget);
    }
    return out;
  }
  return null;
}

/**
 * The first key repeated inside one object of `text` (valid JSON): {path, key, line, column}, or
 * null. JSON.parse keeps the last of two equal keys, so `"obstacles"` given twice would silently
 * drop the first list; the solver refuses such text (motion::json::parse_strict, issue 9), and
 * this finds the same key at the same place: `path` as the solver names it
 * (`waypoints[1].position`), and the line and column where serde_json stops reading the second
 * occurrence (the last character before its ':'), columns counted in UTF-8 bytes as it counts them. Keys are compared decoded
 * (`"a"` and `"\u0061"` are one key).
 */
export function repeatedKey(text) {
  // One frame per open container: an object's keys seen so far, or an array's next index.
  const stack = [];
  let line = 1;
  let lineStart = 0;
  const column = (i) => new TextEncoder().encode(text.slice(lineStart, i)).length + 1;
  const here = () => {
    const top = stack[stack.length - 1];
    if (!top) return '';
    if (top.keys) return top.pending;
    return `${top.path}[${top.index}]`;
  };
  // A value starts inside an array: it takes the next index (the frame counts values).
  const startValue = () => {
    const top = stack[stack.length - 1];
    if (top && !top.keys) top.index += 1;
  };
  for (let i = 0; i < text.length; i++) {
    const c = text[i];
    if (c === '\n') { line += 1; lineStart = i + 1; continue; }
    if (c === '{' || c === '[') {
      startValue();
      const path = here();
      stack.push(c === '{' ? { path, keys: new Set(), pending: null, expectKey: true } : { path, index: -1 });
      // here() of a value inside this array reads index after startValue() bumped it.
      continue;
    }
    if (c === '}' || c === ']') { stack.pop(); continue; }
    if (c === ',') { const top = stack[stack.length - 1]; if (top?.keys) top.expectKey = true; continue; }
    if (c === '"') {
      let j = i + 1;
      while (text[j] !== '"') j += text[j] === '\\' ? 2 : 1;
      const top = stack[stack.length - 1];
      if (top?.keys && top.expectKey) {
        const key = JSON.parse(text.slice(i, j + 1));
        top.expectKey = false;
        top.pending = top.path ? `${top.path}.${key}` : key;
        if (top.keys.has(key)) {
          // serde_json places the error where it stopped reading: after the whitespace that
          // follows the key, just before its ':' (possibly on a later line).
          let k = j + 1;
          for (; /\s/.test(text[k]); k++) if (text[k] === '\n') { line += 1; lineStart = k + 1; }
          return { path: top.pending, key, line, column: column(k) - 1 };
        }
        top.keys.add(key);
      } else {
        startValue();
      }
      i = j;
      continue;
    }
    // A number, true, false or null starts a value; whitespace and ':' do nothing.
    if (/[-0-9tfn]/.test(c)) {
      startValue();
      while (i + 1 < text.length && /[-+.eE0-9a-z]/.test(text[i + 1])) i += 1;
    }
  }
  return null;
}

/** The solver's words for a repeated key (api `invalid_input`, field `path`), message and hint. */
export function repeatedKeyError(r) {
  return {
    message: `${r.path}: appears twice in the same object (the second time at line ${r.line}, column ${r.column})`,
    hint: `keep one "${r.key}": a repeated key is refused because only the last would count`,
  };
}

/** Parses problem text from a file or a fragment: {problem} or {error} (never throws). */
export function parseProblemText(text) {
  if (typeof text !== 'string') return { error: 'the problem is not text' };
  if (text.length > 5_000_000) return { error: 'the file is larger than 5 MB' };
  let v;
  try {
    v = JSON.parse(text);
  } catch (e) {
    return { error: `the file is not JSON: ${e.message}` };
  }
  // JSON.parse kept the last of any repeated key: refuse the text, as the solver does.
  const twice = repeatedKey(text);
  if (twice) {
    const e = repeatedKeyError(twice);
    return { error: `${e.message} (hint: ${e.hint})` };
  }
  if (v === null || typeof v !== 'object' || Array.isArray(v)) return { error: 'the problem must be a JSON object' };
  try {
    return { problem: safeCopy(v) };
  } catch (e) {
    return { error: e.message };
  }
}

function toBase64Url(text) {
  const bytes = new TextEncoder().encode(text);
  let bin = '';
  for (let i = 0; i < bytes.length; i += 0x8000) bin += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(bin).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64Url(text) {
  if (!/^[A-Za-z0-9_-]*$/.test(text)) throw new Error('the scene is not base64url');
  const b64 = text.replace(/-/g, '+').replace(/_/g, '/') + '='.repeat((4 - (text.length % 4)) % 4);
  const bin = atob(b64);
  const bytes = Uint8Array.from(bin, (c) => c.charCodeAt(0));
  return new TextDecoder('utf-8', { fatal: true }).decode(bytes);
}

/** The fragment (with its '#') for a scene. */
export function encodeFragment(problem, { embed = false, hide = [], solve = false } = {}) {
  let s = `#scene=${toBase64Url(JSON.stringify(problem))}`;
  if (embed) s += '&embed=1';
  if (solve) s += '&solve=1';
  const h = hide.filter((i) => Number.isSafeInteger(i) && i >= 0);
  if (h.length) s += `&hide=${h.join(',')}`;
  return s;
}

/** Reads a fragment: {problem: object|null, embed, solve, hide: [int], error?: string}. Never throws. */
export function decodeFragment(hash) {
  const out = { problem: null, embed: false, solve: false, hide: [] };
  if (typeof hash !== 'string' || hash.length <= 1) return out;
  if (hash.length > MAX_FRAGMENT) return { ...out, error: `the link is longer than ${MAX_FRAGMENT} characters` };
  const params = new URLSearchParams(hash.replace(/^#/, ''));
  out.embed = params.get('embed') === '1';
  out.solve = params.get('solve') === '1';
  const hide = params.get('hide');
  if (hide) out.hide = hide.split(',').map(Number).filter((i) => Number.isSafeInteger(i) && i >= 0 && i < 10000).slice(0, 1000);
  const scene = params.get('scene');
  if (scene === null) return out;
  let text;
  try {
    text = fromBase64Url(scene);
  } catch {
    return { ...out, error: 'the link does not hold a readable scene' };
  }
  const parsed = parseProblemText(text);
  if (parsed.error) return { ...out, error: `the link's scene: ${parsed.error}` };
  return { ...out, problem: parsed.problem };
}
