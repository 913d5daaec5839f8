// Formatting of the solver's exact numbers for people: fractions, decimals, algebraic numbers,
// and the trajectory exports (JSON, CSV). Pure functions, tested with node --test.
import { ZERO, add, cmp, mul, parseRat, rat, sub, toDecimal, toText } from './rational.js';

/**
 * Splits an exact number as the solver writes it into parts for display:
 * "51/16" -> {kind: 'fraction', sign: '', num: '51', den: '16'}; "3" -> integer;
 * "sqrt(6)" or "root(...)" -> {kind: 'algebraic', text}. Never throws.
 */
export function fractionParts(text) {
  const s = String(text ?? '').trim();
  const m = /^([+-]?)(\d+)\/(\d+)$/.exec(s);
  if (m) return { kind: 'fraction', sign: m[1] === '-' ? '−' : '', num: m[2], den: m[3] };
  if (/^[+-]?\d+$/.test(s)) return { kind: 'integer', text: s.replace(/^-/, '−') };
  if (/^[+-]?\d+\.\d+$/.test(s)) return { kind: 'decimal', text: s.replace(/^-/, '−') };
  return { kind: 'algebraic', text: s };
}

/** The decimal value of an exact rational string, or of the solver's own approximation. */
export function decimalOf(exact, approx = null, digits = 6) {
  const r = parseRat(String(exact ?? ''));
  if (r) return toDecimal(r, digits);
  if (approx !== null && approx !== undefined) {
    const a = parseRat(String(approx).replace(/^~/, ''));
    return a ? `≈ ${toDecimal(a, digits)}` : String(approx);
  }
  return '';
}

/** Shortens a long algebraic number "root(P, (lo, hi))" for display: keeps P, elides the interval. */
export function shortAlgebraic(text, max = 60) {
  const s = String(text ?? '');
  if (s.length <= max) return s;
  const m = /^root\((.*), \((.*)\)\)$/.exec(s);
  if (m && m[1].length < max) return `root(${m[1]}, (…))`;
  return `${s.slice(0, max - 1)}…`;
}

/** A float for an exact rational string (drawing only); NaN when it is not one. */
export function approxNumber(text) {
  const s = String(text ?? '').replace(/^~/, '');
  const r = parseRat(s);
  if (r) return Number(r.n) / Number(r.d);
  const x = Number(s);
  return Number.isFinite(x) ? x : NaN;
}

/** Evaluates a polynomial with float coefficients (lowest degree first) at t (Horner). */
export function evalPoly(coeffs, t) {
  let v = 0;
  for (let i = coeffs.length - 1; i >= 0; i--) v = v * t + coeffs[i];
  return v;
}

/** The derivative's coefficients (lowest degree first). */
export function derivative(coeffs) {
  return coeffs.slice(1).map((c, i) => c * (i + 1));
}

/**
 * A plotting view of a trajectory (plan's `segments`, or a verify problem's trajectory): per
 * segment the global start time, the duration and float coefficients of position, velocity and
 * acceleration per axis. Segments without a duration or position are skipped (null entry).
 */
export function trajectoryView(segments) {
  const out = [];
  let t0 = 0;
  for (const s of segments ?? []) {
    const T = approxNumber(s?.duration);
    if (!Array.isArray(s?.position) || !(T > 0)) { out.push(null); continue; }
    const pos = s.position.map((axis) => axis.map(approxNumber));
    const vel = pos.map(derivative);
    const acc = vel.map(derivative);
    out.push({ index: out.length, t0, T, pos, vel, acc });
    t0 += T;
  }
  return { segments: out, total: t0 };
}

/** The state at global time t: {segment, pos, vel, acc} (clamped to the trajectory). */
export function stateAt(view, t) {
  const live = view.segments.filter(Boolean);
  if (live.length === 0) return null;
  let seg = live[live.length - 1];
  for (const s of live) if (t <= s.t0 + s.T) { seg = s; break; }
  const local = Math.min(Math.max(t - seg.t0, 0), seg.T);
  const at = (axes) => axes.map((c) => evalPoly(c, local));
  return { segment: seg.index, t: seg.t0 + local, pos: at(seg.pos), vel: at(seg.vel), acc: at(seg.acc) };
}

/** The trajectory as CSV: t, then position, velocity and acceleration per axis, `samples` rows per segment. */
export function trajectoryCsv(segments, variables = ['x', 'y', 'z'], samples = 50) {
  const view = trajectoryView(segments);
  const live = view.segments.filter(Boolean);
  const dim = live.length ? live[0].pos.length : 0;
  const names = variables.slice(0, dim);
  const head = ['segment', 't', ...names, ...names.map((v) => `v${v}`), ...names.map((v) => `a${v}`)];
  const rows = [head.join(',')];
  const fmt = (x) => (Math.abs(x) < 1e-15 ? '0' : String(Number(x.toPrecision(15))));
  for (const s of live) {
    for (let k = 0; k <= samples; k++) {
      if (k === 0 && s !== live[0]) continue;
      const local = (s.T * k) / samples;
      const vals = [...s.pos, ...s.vel, ...s.acc].map((c) => fmt(evalPoly(c, local)));
      rows.push([s.index, fmt(s.t0 + local), ...vals].join(','));
    }
  }
  return `${rows.join('\n')}\n`;
}

/** The exact trajectory as JSON text (the shape verify accepts under "trajectory"). */
export function trajectoryJson(segments) {
  const segs = (segments ?? []).filter((s) => s && s.duration && Array.isArray(s.position)).map((s) => ({
    duration: s.duration, pattern: s.pattern, input: s.input, position: s.position,
    ...(s.velocity ? { velocity: s.velocity } : {}),
  }));
  return `${JSON.stringify({ segments: segs }, null, 2)}\n`;
}

/** Shortens the long isolating intervals of algebraic numbers in a text: root(P, (a, b)) -> root(P, (…)). */
export function tidyNumbers(text) {
  return String(text ?? '').replace(/\((-?\d+(?:\/\d+)?), (-?\d+(?:\/\d+)?)\)\)/g, (m, a, b) => (a.length + b.length > 24 ? '(…))' : m));
}

/** The reason of a verdict in words, without the machine prefix ("infeasible: ..."). */
export function verdictWords(reply) {
  if (!reply || typeof reply !== 'object') return { verdict: 'unknown', words: '' };
  const verdict = reply.feasible === true ? 'feasible' : reply.feasible === false ? 'infeasible' : 'unknown';
  const reason = String(reply.reason ?? '');
  // The banner already says the verdict: drop it from the front, and from after "segment N: "
  // ("Segment 0: unknown: the boundary velocities ..." read the word twice).
  // The numbers stay as the solver wrote them: the page rewrites them for people (explain.js).
  const words = reason.replace(/^(feasible|infeasible|unknown):\s*/, '').replace(/^(segment \d+(?: \([^)]*\))?:\s*)(?:feasible|infeasible|unknown):\s*/i, '$1');
  return { verdict, words: words.charAt(0).toUpperCase() + words.slice(1) };
}

/** The derivative of a polynomial with exact rational coefficients (lowest degree first). */
export const derivativeExact = (cs) => cs.slice(1).map((c, i) => mul(c, rat(i + 1)));
/** Evaluates a polynomial with exact rational coefficients at the rational t (Horner). */
export function evalExact(cs, t) {
  let v = ZERO;
  for (let i = cs.length - 1; i >= 0; i--) v = add(mul(v, t), cs[i]);
  return v;
}

/**
 * The exact state at the rational global time `t` of a trajectory whose durations and
 * coefficients are exact rationals (plan's `segments`): {segment, t0, local, pos, vel, acc} with
 * Rats (t clamped to the trajectory), or null when some number is not a rational (then only
 * the float read-out is honest).
 */
export function exactStateAt(segments, t) {
  let t0 = ZERO;
  const list = segments ?? [];
  for (let i = 0; i < list.length; i++) {
    const s = list[i];
    const T = parseRat(String(s?.duration ?? ''));
    if (!T || !Array.isArray(s.position)) return null;
    if (cmp(t, add(t0, T)) <= 0 || i === list.length - 1) {
      const pos = s.position.map((axis) => axis.map((c) => parseRat(String(c))));
      if (pos.some((axis) => axis.some((c) => !c))) return null;
      let local = sub(t, t0);
      if (cmp(local, ZERO) < 0) local = ZERO;
      if (cmp(local, T) > 0) local = T;
      const vel = pos.map(derivativeExact), acc = vel.map(derivativeExact);
      const at = (axes) => axes.map((cs) => evalExact(cs, local));
      return { segment: i, t0, local, pos: at(pos), vel: at(vel), acc: at(acc) };
    }
    t0 = add(t0, T);
  }
  return null;
}

/** The hovered time as an exact decimal: t rounded to 1/10^k, the finest step still about a pixel on a plot of `total`. */
export function hoverTime(t, total, pixels = 500) {
  const k = Math.max(0, Math.min(6, Math.ceil(Math.log10(pixels / Math.max(total, 1e-9)))));
  const den = 10n ** BigInt(k);
  const r = rat(BigInt(Math.round(Math.min(Math.max(t, 0), total) * Number(den))), den);
  return r;
}

/** "51/16 ≈ 3.1875" (an exact value and its decimal; the decimal alone when it is exact). */
export function exactAndDecimal(r, digits = 4) {
  const text = toText(r), dec = toDecimal(r, digits);
  if (r.d === 1n || dec === text) return text;
  const exactDec = toDecimal(r, 12);
  return parseRat(exactDec) && cmp(parseRat(exactDec), r) === 0 ? `${text} = ${exactDec}` : `${text} ≈ ${dec}`;
}
