// The settings fields' text as problem-file values, with a message in words for anything that
// cannot be used (the page shows it next to the fields instead of silently ignoring the entry).
// Pure functions, tested with node --test.
import { parseRat, toText } from './rational.js';

/**
 * "3, 5/2, , 4" for `segments` segments: {durations: [text|null] (null: free), problems: [text]}.
 * A bad entry leaves its segment free and is named; so are entries beyond the last segment.
 */
export function parseDurations(text, segments) {
  const parts = String(text ?? '').split(',').map((s) => s.trim());
  const problems = [];
  const durations = Array.from({ length: segments }, (_, i) => {
    const p = parts[i] ?? '';
    if (!p) return null;
    const r = parseRat(p);
    if (!r) {
      problems.push(`duration of segment ${i}: "${p}" is not an exact number (like 3, 2.5 or 5/2); that segment is left free`);
      return null;
    }
    return toText(r);
  });
  const extra = parts.slice(segments).filter(Boolean).length;
  if (extra) problems.push(`${extra} duration${extra === 1 ? '' : 's'} more than the ${segments} segment${segments === 1 ? '' : 's'}: ignored`);
  return { durations, problems };
}

/** The work budget field: {budget: positive integer | null (default)} or {budget: null, problem}. */
export function parseBudget(text) {
  const s = String(text ?? '').trim().replace(/[_\s]/g, '');
  if (!s) return { budget: null };
  const b = Number(s);
  if (/^\d+$/.test(s) && Number.isSafeInteger(b) && b > 0) return { budget: b };
  return { budget: null, problem: `work budget: "${String(text).trim()}" is not a positive whole number of steps; the default is used` };
}

/**
 * One axis's bound fields: {bound: [lo, hi] | null, problem?}. Both empty: no bound. One empty or
 * not a number: a problem, and the axis is not applied (the caller keeps its previous bounds).
 */
export function parseBound(lo, hi, what) {
  const l = String(lo ?? '').trim(), h = String(hi ?? '').trim();
  if (!l && !h) return { bound: null };
  const rl = parseRat(l), rh = parseRat(h);
  if (rl && rh) return { bound: [toText(rl), toText(rh)] };
  const bad = [!rl ? (l ? `lower "${l}" is not an exact number` : 'the lower bound is missing') : null,
    !rh ? (h ? `upper "${h}" is not an exact number` : 'the upper bound is missing') : null].filter(Boolean).join(', ');
  return { bound: null, problem: `${what}: ${bad}; give both, like -1 and 3/2 (not applied until then)`, badLo: !rl, badHi: !rh };
}

/**
 * Fixed durations after the points changed, so the list keeps one entry per segment (it used to
 * keep its old length and the solver refused the scene: "has 3 entries, but there are 4
 * segments"). `edit`: {split: s} (a point inserted inside segment s: both halves free),
 * {merge: s} (the point between segments s and s + 1 removed: the joined segment free),
 * {free: [s, ...]} (those segments changed ends: free). Anything but an array is returned as is.
 */
export function durationsAfterEdit(durations, edit) {
  if (!Array.isArray(durations)) return durations;
  const d = [...durations];
  if (Number.isInteger(edit?.split)) d.splice(edit.split, 1, null, null);
  else if (Number.isInteger(edit?.merge)) d.splice(edit.merge, 2, null);
  else if (Array.isArray(edit?.free)) for (const s of edit.free) if (s >= 0 && s < d.length) d[s] = null;
  return d;
}

/** The durations field's text for a list: "3, , 5/2". */
export const durationsText = (durations) => durations.map((x) => (x === null || x === undefined ? '' : String(x))).join(', ');
