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

const INPUT_NAMES = ['velocity', 'acceleration', 'jerk', 'snap'];

/**
 * The family settings in words for a student (the Settings panel shows them under the fields):
 * what the input is, what the input degree and the initial acceleration mean, how many free
 * coefficients a segment keeps after its boundary conditions (the solver's own count:
 * motion::segment::unknown_mask and the end-state equations), and what `continuity` asks.
 * Pure; the problem's defaults are the solver's (2 integrators, input degree 2, a(0) = 0).
 */
export function familyExplanation(problem) {
  const p = problem ?? {};
  const k = Number.isInteger(p.integrators) ? p.integrators : 2;
  const d = Number.isInteger(p.input_degree) ? p.input_degree : 2;
  const zero = (p.initial_acceleration ?? 'zero') === 'zero';
  const dim = Number.isInteger(p.dimension) ? p.dimension : Array.isArray(p.start?.position) ? p.start.position.length : 2;
  const input = INPUT_NAMES[k - 1] ?? `derivative ${k}`;
  const terms = Array.from({ length: Math.min(d, 3) + 1 }, (_, j) => (j === 0 ? 'a0' : j === 1 ? 'a1 t' : `a${j} t^${j}`));
  const poly = d === 0 ? 'u(t) = a0 (a constant)' : `u(t) = ${terms.join(' + ')}${d > 3 ? ` + … + a${d} t^${d}` : ''}`;
  const out = [`The robot's input u is its ${input} (${k} integrator${k === 1 ? '' : 's'}). Input degree ${d}: on each segment and axis ${poly}, so a position coordinate is a polynomial of degree ${d + k} in time.`];
  // Which coefficient a(0) = 0 fixes (as the solver's unknown_mask): u(0) for 2 integrators, u'(0) for 1.
  const masked = zero && ((k === 2) || (k === 1 && d >= 1)) ? 1 : 0;
  if (k === 2) out.push(zero ? 'Initial acceleration zero: every segment starts with u(0) = a0 = 0 (the paper\'s class).' : 'Initial acceleration free: a0 is an unknown too, so a segment may start with any acceleration.');
  else if (k === 1) out.push(zero ? 'Initial acceleration zero: the velocity\'s slope at each segment\'s start is 0 (a1 = 0).' : 'Initial acceleration free: the velocity\'s slope at a segment\'s start is an unknown too.');
  else out.push(`Initial acceleration: with ${k} integrators the acceleration at each point is a state, given in the points list (a); this setting changes nothing here.`);
  const free = d + 1 - masked - k;
  if (free < 0) out.push(`A segment has ${d + 1 - masked} unknown coefficient${d + 1 - masked === 1 ? '' : 's'} per axis but ${k} end condition${k === 1 ? '' : 's'} (position${k > 1 ? ', velocity' : ''}${k > 2 ? ', …' : ''}) to meet: usually none fits; raise the input degree.`);
  else if (free === 0) out.push(`Per segment and axis the ${k} end condition${k === 1 ? '' : 's'} fix every coefficient: one path per duration (the straight line when the segment starts and ends at rest).`);
  else out.push(`Per segment and axis ${free} coefficient${free === 1 ? ' is' : 's are'} left free after the ${k} end condition${k === 1 ? '' : 's'} (${free * dim} in all): a family of curved paths, searched by the planner; with at most two free parameters it can also report the exact feasible set, drawn in the "Parameter region" panel.`);
  // The solver's continuity (motion::model::Continuity): a waypoint derivative left out is 0, or a shared unknown.
  const c = p.continuity;
  if (c === 'velocity') out.push(k < 2 ? 'Continuity velocity needs a velocity state: use 2 or more integrators.' : 'Continuity velocity: a waypoint\'s velocity left empty ("free" in the points list) is an unknown shared by the two segments meeting there: the planner chooses it, the same on both sides, so the velocity is continuous; a velocity you type is kept.');
  else if (c === 'acceleration') {
    // Two integrators (motion::model::Problem::shares_input): the acceleration is the input, shared at every waypoint.
    if (k < 2) out.push('Continuity acceleration needs a velocity and an acceleration: use 2 or more integrators (with 1 the input is the velocity).');
    else if (k === 2) {
      const n = Array.isArray(p.waypoints) ? p.waypoints.length : 0;
      const need = n === 0 ? 0 : n >= 2 ? 3 : zero ? 3 : 2;
      out.push(`Continuity acceleration with 2 integrators: the acceleration is the input u, so at every waypoint the input where one segment ends equals the input where the next starts (an unknown shared by both, the planner chooses it${zero ? '; with initial acceleration zero it is 0' : ''}), and a waypoint's velocity left empty ("free") is shared too.${need > d ? ` This needs input degree ${need} or more (each segment meets its end position and velocity and the input at its waypoint ends): raise the input degree.` : ''}`);
    } else out.push('Continuity acceleration: a waypoint\'s velocity or acceleration left empty ("free") is an unknown shared by the two segments meeting there (the planner chooses it), so both are continuous; values you type are kept.');
  }
  else out.push(`Continuity ${c === 'position' ? 'position' : '(default: position)'}: every waypoint's state is the one the points list gives (a velocity left empty is 0, at rest), so each segment is planned on its own.`);
  return out;
}
