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
