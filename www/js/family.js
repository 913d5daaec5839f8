// Curved segment families on the page (issue 12): a plan reply's `parameter_region` read and
// checked, the parameter plane's window mapped to pixels, a click turned into the simplest
// rationals within its pixel, the re-plan request that chooses that family member
// (`family_parameters`), and the certificate of a curved segment in words (the witness
// inputs, or the time set S that rules the family out, with those times for the plots).
// Floats only map pixels; every value sent is an exact rational and every verdict the solver's.
// No DOM: node --test tests/js/ covers all of it (against tests/js/fixtures/).
import { ONE, ZERO, add, cmp, div, isZero, mul, neg, parseRat, rat, sub, toNumber, toText } from './rational.js';
import { compileRegion } from './region.js';

const NAME = /^[A-Za-z_][A-Za-z0-9_]*$/;
const RATIONAL = /^[+-]?\d+(?:\/\d+)?$/;

/**
 * A segment's `parameter_region` (the interface of README "Planning") checked and read:
 * {region} with exact Rats for `window` and `witness`, or {problem: words naming the field}.
 * `where` prefixes the field names ("segments[0].parameter_region").
 */
export function readRegion(pr, where = 'parameter_region') {
  const bad = (field, what) => ({ problem: `${where}.${field}: ${what}` });
  if (!pr || typeof pr !== 'object' || Array.isArray(pr)) return { problem: `${where}: not an object` };
  const vars = pr.variables;
  if (!Array.isArray(vars) || vars.length < 1 || vars.length > 2) return bad('variables', `${Array.isArray(vars) ? `${vars.length} names` : 'missing'}; the page draws 1 or 2`);
  for (const [i, v] of vars.entries()) if (typeof v !== 'string' || !NAME.test(v)) return bad(`variables[${i}]`, `${JSON.stringify(v)} is not a variable name`);
  if (new Set(vars).size !== vars.length) return bad('variables', 'a name appears twice');
  const exact = pr.exact === true;
  if (pr.exact !== true && pr.exact !== false) return bad('exact', 'missing (true or false)');
  // null: not computed (the reason says why); the window, witness and directions still stand.
  if (pr.formula !== null && pr.formula !== undefined && typeof pr.formula !== 'string') return bad('formula', 'is neither a formula nor null');
  const window = [];
  if (!Array.isArray(pr.window) || pr.window.length !== vars.length) return bad('window', `needs one [low, high] per variable (${vars.length})`);
  for (const [i, w] of pr.window.entries()) {
    const lo = ratOf(w?.[0]), hi = ratOf(w?.[1]);
    if (!Array.isArray(w) || w.length !== 2 || !lo || !hi) return bad(`window[${i}]`, `${JSON.stringify(w)} is not two exact numbers`);
    if (cmp(lo, hi) >= 0) return bad(`window[${i}]`, `the low end ${toText(lo)} is not below the high end ${toText(hi)}`);
    window.push([lo, hi]);
  }
  let witness = null;
  if (pr.witness !== null && pr.witness !== undefined) {
    if (!Array.isArray(pr.witness) || pr.witness.length !== vars.length) return bad('witness', `needs ${vars.length} value(s) or null`);
    witness = [];
    for (const [i, w] of pr.witness.entries()) {
      const r = ratOf(w);
      if (!r) return bad(`witness[${i}]`, `${JSON.stringify(w)} is not an exact rational`);
      witness.push(r);
    }
  }
  const axesOf = (v, field) => (Array.isArray(v) && v.every((axis) => Array.isArray(axis) && axis.every((c) => ratOf(c))) ? v.map((axis) => axis.map(ratOf)) : field);
  const particular = pr.particular === undefined || pr.particular === null ? null : axesOf(pr.particular, 'particular');
  if (particular === 'particular') return bad('particular', 'is not a list of exact coefficients per axis');
  let directions = null;
  if (pr.direction_inputs !== undefined && pr.direction_inputs !== null) {
    if (!Array.isArray(pr.direction_inputs) || pr.direction_inputs.length !== vars.length) return bad('direction_inputs', `needs one input per variable (${vars.length})`);
    directions = [];
    for (const [i, d] of pr.direction_inputs.entries()) {
      const axes = axesOf(d, null);
      if (!axes) return bad(`direction_inputs[${i}]`, 'is not a list of exact coefficients per axis');
      directions.push(axes);
    }
  }
  const text = (v) => (typeof v === 'string' ? v : '');
  return {
    region: {
      variables: [...vars], formula: exact && typeof pr.formula === 'string' ? pr.formula : null, exact, witness, window, particular, directions,
      directionsText: text(pr.directions), timesAre: text(pr.times_are), method: text(pr.method), reason: text(pr.reason),
    },
  };
}

/** An exact rational from the solver's text (or a safe integer), else null. */
function ratOf(v) {
  if (typeof v === 'number') return Number.isSafeInteger(v) ? rat(v) : null;
  return typeof v === 'string' && RATIONAL.test(v.trim()) ? parseRat(v.trim()) : null;
}

/**
 * The segments of a plan reply that carry a parameter region: [{segment, region} | {segment,
 * problem}] (a region the page cannot read is named, never drawn half).
 */
export function familySegments(reply) {
  const out = [];
  (Array.isArray(reply?.segments) ? reply.segments : []).forEach((s, i) => {
    if (!s || s.parameter_region === null || s.parameter_region === undefined) return;
    const r = readRegion(s.parameter_region, `segments[${i}].parameter_region`);
    out.push({ segment: i, decision: s.decision ?? null, reason: typeof s.reason === 'string' ? s.reason : '', ...r });
  });
  return out;
}

// ----- the window on the canvas -----------------------------------------------------------------

export const MARGINS = Object.freeze({ left: 52, right: 14, top: 14, bottom: 40 });
/** The drawing box of the window on a canvas W x H CSS pixels: 2 variables fill it, 1 is a strip. */
export function plotBox(W, H, dims) {
  const w = Math.max(10, W - MARGINS.left - MARGINS.right);
  const h = dims === 1 ? 28 : Math.max(10, H - MARGINS.top - MARGINS.bottom);
  const top = dims === 1 ? Math.round((H - h) / 2) - 6 : MARGINS.top;
  return { left: MARGINS.left, top, w, h };
}

const f = (r) => toNumber(r);
/** The pixel (CSS, floats) of parameter values `v` (floats or Rats); 1 variable: the strip's middle height. */
export function toPixel(box, region, v) {
  const num = (x) => (typeof x === 'number' ? x : f(x));
  const [[a0, a1]] = region.window;
  const x = box.left + ((num(v[0]) - f(a0)) / (f(a1) - f(a0))) * box.w;
  if (region.variables.length === 1) return [x, box.top + box.h / 2];
  const [b0, b1] = region.window[1];
  return [x, box.top + ((f(b1) - num(v[1])) / (f(b1) - f(b0))) * box.h];
}

/** Whether the CSS pixel (px, py) is inside the window's box. */
export const insideBox = (box, px, py) => px >= box.left && px <= box.left + box.w && py >= box.top && py <= box.top + box.h;

/** CSS pixels beyond the ends of a one-variable line that still pick its end member. */
export const LINE_SLACK = 6;

/**
 * The pixel a pointer at (px, py) points at in the window, or null when it is outside. Two
 * variables: the box itself. One variable: the strip is a thin band across a taller canvas, so
 * any height counts (a click above or below the band chooses the member under it), and a few
 * pixels past either end pick that end; the pixel is on the line's middle.
 */
export function pointedPixel(box, dims, px, py) {
  if (dims !== 1) return insideBox(box, px, py) ? [px, py] : null;
  if (px < box.left - LINE_SLACK || px > box.left + box.w + LINE_SLACK) return null;
  return [Math.min(Math.max(px, box.left + 0.5), box.left + box.w - 0.5), box.top + box.h / 2];
}

/** The float parameter values at the CSS pixel (px, py) (drawing and the pointer's read-out). */
export function toValues(box, region, px, py) {
  const [[a0, a1]] = region.window;
  const out = [f(a0) + ((px - box.left) / box.w) * (f(a1) - f(a0))];
  if (region.variables.length === 2) {
    const [b0, b1] = region.window[1];
    out.push(f(b1) - ((py - box.top) / box.h) * (f(b1) - f(b0)));
  }
  return out;
}

/** floor of a Rat, as a BigInt. */
const floor = (r) => (r.n >= 0n ? r.n / r.d : -((-r.n + r.d - 1n) / r.d));

/** The simplest rational (smallest denominator, then smallest magnitude) in the closed interval [lo, hi]. */
export function simplestBetween(lo, hi) {
  if (cmp(lo, hi) > 0) [lo, hi] = [hi, lo];
  if (cmp(lo, ZERO) <= 0 && cmp(hi, ZERO) >= 0) return ZERO;
  if (cmp(hi, ZERO) < 0) return neg(simplestBetween(neg(hi), neg(lo)));
  const c = -floor(neg(lo)); // ceil(lo)
  if (cmp(rat(c), hi) <= 0) return rat(c);
  const fl = rat(c - 1n); // lo and hi lie strictly inside (fl, fl + 1)
  return add(fl, div(ONE, simplestBetween(div(ONE, sub(hi, fl)), div(ONE, sub(lo, fl)))));
}

/** The exact value of a window's axis at the float fraction `u` of its width (u rounded to 1/2^24). */
function valueAt([lo, hi], u) {
  const q = rat(BigInt(Math.round(Math.min(Math.max(u, 0), 1) * 2 ** 24)), 1n << 24n);
  return add(lo, mul(q, sub(hi, lo)));
}

/**
 * The parameter values a click at the CSS pixel (px, py) stands for: per variable the simplest
 * rational within that pixel (the half-pixel either side, clamped to the window), exact.
 */
export function pixelValues(box, region, px, py) {
  const pick = (w, u0, u1) => simplestBetween(valueAt(w, u0), valueAt(w, u1));
  const out = [pick(region.window[0], (px - 0.5 - box.left) / box.w, (px + 0.5 - box.left) / box.w)];
  // The vertical axis grows upwards: the pixel's top edge is the higher value.
  if (region.variables.length === 2) out.push(pick(region.window[1], (box.top + box.h - (py + 0.5)) / box.h, (box.top + box.h - (py - 0.5)) / box.h));
  return out;
}

/** "(p, q) = (3/2, -7)" or "p = 4". */
export function choiceWords(variables, values) {
  const vs = values.map((v) => (typeof v === 'string' ? v : toText(v)));
  return variables.length === 1 ? `${variables[0]} = ${vs[0]}` : `(${variables.join(', ')}) = (${vs.join(', ')})`;
}

/** The problem with `family_parameters` choosing `values` (Rats or texts) for `segment`; the scene itself untouched. */
export function familyRequest(problem, choice) {
  const p = structuredClone(problem);
  if (choice) p.family_parameters = [{ segment: choice.segment, values: choice.values.map((v) => (typeof v === 'string' ? v : toText(v))) }];
  return p;
}

/** The member's input per axis (exact texts, lowest degree first): particular + sum v_i * D_i; null without the directions. */
export function memberInput(region, values) {
  if (!region.particular || !region.directions) return null;
  return region.particular.map((axis, a) => {
    const n = Math.max(axis.length, ...region.directions.map((d) => d[a]?.length ?? 0));
    return Array.from({ length: n }, (_, k) => {
      let c = axis[k] ?? ZERO;
      region.directions.forEach((d, i) => { c = add(c, mul(values[i], d[a]?.[k] ?? ZERO)); });
      return toText(c);
    });
  });
}

/** A polynomial (coefficients as texts or Rats, lowest degree first) in `t`, as a student writes it: "71/2 - 141 t + 105 t^2". */
export function polyText(coeffs, t = 't') {
  const terms = [];
  (coeffs ?? []).forEach((c, k) => {
    const r = typeof c === 'string' ? parseRat(c) : c;
    if (!r || isZero(r)) return;
    const mag = toText(r.n < 0n ? neg(r) : r);
    const power = k === 0 ? '' : k === 1 ? t : `${t}^${k}`;
    const body = k === 0 ? mag : mag === '1' ? power : `${mag} ${power}`;
    terms.push({ neg: r.n < 0n, body });
  });
  if (!terms.length) return '0';
  return terms.map((x, i) => (i === 0 ? `${x.neg ? '-' : ''}${x.body}` : `${x.neg ? '-' : '+'} ${x.body}`)).join(' ');
}

/** What variable `i` of a region moves, in words: "p adds p·(1 - 6 t + 6 t^2) to the input of x". */
export function variableMeaning(region, i, axisNames = ['x', 'y', 'z']) {
  const v = region.variables[i];
  const d = region.directions?.[i];
  if (!d) return `${v}: a free coefficient of the family`;
  const parts = d.map((axis, a) => (axis.some((c) => !isZero(c)) ? `${v}·(${polyText(axis)}) to the input of ${axisNames[a] ?? `axis ${a}`}` : null)).filter(Boolean);
  return parts.length ? `${v} adds ${parts.join(' and ')}` : `${v}: moves no input (a direction of zeros)`;
}

// ----- the certificate of a curved segment in words ---------------------------------------------

/**
 * The certificate of segment `s` (a plan reply's segment) in words, or null when no curved
 * decision ran: {kind: 'witness' | 'times' | 'open' | 'member', text, times: [text]} (segment
 * numbered from 1 as the editor numbers it; `axisNames` per axis; `chosen` the values the
 * request's family_parameters gave this segment, if any).
 */
export function curvedCertificate(s, index, axisNames = ['x', 'y', 'z'], chosen = null) {
  const c = s?.curved;
  const inputsOf = (input) => input.map((axis, a) => `u_${axisNames[a] ?? a}(t) = ${polyText(axis)}`).join(', ');
  // A member chosen in the parameter region (family_parameters): certified like any witness, no search ran.
  if (chosen && s?.decision === 'feasible' && Array.isArray(s.input)) {
    const vars = Array.isArray(s.parameter_region?.variables) ? s.parameter_region.variables : null;
    return { kind: 'member', times: [], text: `Segment ${index + 1}: the chosen member${vars && vars.length === chosen.length ? ` ${choiceWords(vars, chosen)}` : ''} of the family gives a certified path (checked exactly for all times). Its input: ${inputsOf(s.input)}.` };
  }
  if (!c || typeof c !== 'object') return null;
  const n = Number(c.candidates_tried ?? 0);
  const tried = `${n} candidate${n === 1 ? '' : 's'} of the numerical search certified exactly`;
  const times = Array.isArray(c.times) ? c.times.map(String) : [];
  const scale = String(c.times_are ?? '').startsWith('fractions') ? 'fractions s = t/T of the segment' : 'local times t of the segment';
  const seg = `Segment ${index + 1}`;
  if (s.decision === 'feasible' && Array.isArray(c.witness_input)) {
    return { kind: 'witness', times, text: `${seg}: a certified curved path was found (${tried}, then checked exactly for all times). Witness input: ${inputsOf(c.witness_input)}.` };
  }
  // The whole-segment certificate: the sentence over every time of the segment, decided false
  // (no finite time set closed); its times are only what the refinement reached, not marked.
  const whole = c.whole_segment;
  if (s.decision === 'infeasible' && whole && typeof whole === 'object' && typeof whole.sentence === 'string') {
    const what = /every path of this family (.*?) at some time of the segment/.exec(String(s.reason ?? ''))?.[1] ?? 'meets an obstacle or leaves the workspace';
    const any = /whatever its duration/.test(String(s.reason ?? '')) ? ', whatever its duration' : '';
    if (whole.sentence === 'false') return { kind: 'whole', times: [], sentence: whole.sentence, text: `${seg}: no path of this family exists: no input of this degree joins the two states for any duration (the boundary equations have no solution, by exact linear algebra); ${tried} before.` };
    return { kind: 'whole', times: [], sentence: whole.sentence, text: `${seg}: no path of this family exists${any}. Certificate: the sentence over every time of the segment (not a finite time set), decided exactly${typeof whole.method === 'string' && whole.method ? ` by ${whole.method}` : ''}: every path of the family ${what} at some time of the segment; ${tried} before.` };
  }
  if (s.decision === 'infeasible' && times.length) {
    // The solver's own words for what the times rule out ("meets obstacle \"disk\" or leaves the workspace").
    const what = /every path of this family (.*?) at some time in/.exec(String(s.reason ?? ''))?.[1] ?? 'meets an obstacle or leaves the workspace';
    return { kind: 'times', times, text: `${seg}: no path of this family exists. Certificate: the time set S = {${times.join(', ')}} (${scale}, marked on the plots): every path of the family ${what} at some time in S, decided exactly${c.refinement_method ? ` by ${c.refinement_method}` : ''} after ${c.refinement_rounds ?? 0} refinement round(s); ${tried} before.` };
  }
  if (s.decision === 'unknown' && (times.length || n)) return { kind: 'open', times, text: `${seg}: not decided: ${tried} and none passed${times.length ? `; the time set so far, {${times.join(', ')}} (${scale}), does not rule the family out` : ''}.` };
  return null;
}

/**
 * The certificate's times (of segments decided infeasible) as marks for the plots: [{segment, t: float global time | null,
 * fraction: float | null, text}] — a time is placed on the trajectory's time axis when its
 * segment has one (`view` from format.trajectoryView), else kept as a fraction of the segment
 * (or a local time with the fixed duration `durations[i]` of the sent problem).
 */
export function timeMarks(reply, view, durations = null) {
  const out = [];
  (Array.isArray(reply?.segments) ? reply.segments : []).forEach((s, i) => {
    const c = s?.curved;
    // Only a ruled-out family's times are a certificate (a feasible or undecided segment's are not).
    if (s?.decision !== 'infeasible' || !c || c.whole_segment || !Array.isArray(c.times) || !c.times.length) return;
    const fraction = String(c.times_are ?? '').startsWith('fractions');
    const seg = view?.segments?.[i] ?? null;
    const fixed = Array.isArray(durations) ? parseRat(String(durations[i] ?? '')) : null;
    for (const text of c.times.map(String)) {
      const r = parseRat(text);
      if (!r) continue;
      const x = toNumber(r);
      const t = seg ? seg.t0 + (fraction ? x * seg.T : x) : null;
      const span = fraction ? 1 : fixed ? toNumber(fixed) : null;
      out.push({ segment: i, t, fraction: seg ? null : span ? x / span : null, text: fraction ? `s = ${text}` : `t = ${text}` });
    }
  });
  return out;
}

/**
 * The position polynomials (per axis, exact Rats, lowest degree first) of a family member from
 * its input `input` (per axis, texts or Rats) and the segment's start state `start` ({position,
 * velocity?, higher?}: exact texts) for a chain of `integrators`: x(t) = sum_{j<k} x^(j)(0)
 * t^j/j! + sum_i a_i i!/(i+k)! t^(i+k). In the family's own time (s = t/T for a scaled one).
 * Null when a number is not exact. The page draws it as a preview while pointing at the region.
 */
export function memberPosition(input, start, integrators = 2) {
  const k = integrators;
  const state = [start?.position, start?.velocity, ...(Array.isArray(start?.higher) ? start.higher : [])];
  const fact = (n) => { let r = 1n; for (let i = 2n; i <= BigInt(n); i++) r *= i; return r; };
  const out = [];
  for (const [a, axis] of (input ?? []).entries()) {
    const cs = Array.from({ length: axis.length + k }, () => ZERO);
    for (let j = 0; j < k; j++) {
      const v = state[j]?.[a];
      const r = v === undefined || v === null ? ZERO : ratOf(String(v)) ?? parseRat(String(v));
      if (!r) return null;
      cs[j] = div(r, rat(fact(j)));
    }
    for (const [i, c] of axis.entries()) {
      const r = typeof c === 'string' ? ratOf(c) : c;
      if (!r) return null;
      cs[i + k] = add(cs[i + k], mul(r, rat(fact(i), fact(i + k))));
    }
    out.push(cs);
  }
  return out;
}

/**
 * An APPROXIMATE membership test for a family whose exact set was not computed: a float
 * function of the parameter values (floats) that checks the member's path at `samples` times
 * against the obstacles and the workspace (with the page's region evaluator) and, for a fixed
 * duration, the velocity and acceleration bounds. For orientation only (the panel labels it so):
 * sampled times miss short contacts and floats miss tangencies; the solver decides every click
 * exactly. `scene`: {start, integrators, variables, obstacles: [region text], workspace: text |
 * null, T: the segment's duration (1 for a scaled family), bounds: {vel, acc} per axis [lo, hi]
 * floats or null (only used when `fixed`)}. Null when the region has no directions or a region
 * text cannot be read.
 */
export function approximateTest(region, scene, { samples = 48, fixed = false } = {}) {
  if (!region.particular || !region.directions) return null;
  const k = scene.integrators ?? 2;
  const base = memberPosition(region.particular, scene.start, k);
  const zero = { position: scene.start?.position?.map(() => '0') ?? [] };
  const dirs = region.directions.map((d) => memberPosition(d, zero, k));
  if (!base || dirs.some((d) => !d)) return null;
  const fl = (axes) => axes.map((axis) => axis.map(toNumber));
  const P = fl(base), Q = dirs.map(fl);
  const vars = scene.variables ?? ['x', 'y', 'z'];
  const tests = [];
  for (const text of scene.obstacles ?? []) {
    const c = compileRegion(String(text), vars);
    if (c.error) return null;
    tests.push(c.test);
  }
  const ws = scene.workspace && String(scene.workspace).trim() ? compileRegion(String(scene.workspace), vars) : null;
  if (ws?.error) return null;
  const T = scene.T > 0 ? scene.T : 1;
  const env = {};
  const at = (cs, t, d) => { let v = 0; for (let i = cs.length - 1; i >= d; i--) { let f = 1; for (let j = 0; j < d; j++) f *= i - j; v = v * t + cs[i] * f; } return v; };
  return (values) => {
    const cs = P.map((axis, a) => axis.map((c, i) => Q.reduce((acc, q, j) => acc + values[j] * (q[a]?.[i] ?? 0), c)));
    for (let n = 0; n <= samples; n++) {
      const t = (T * n) / samples;
      cs.forEach((axis, a) => { env[vars[a]] = at(axis, t, 0); });
      if (tests.some((test) => test(env))) return false;
      if (ws && !ws.test(env)) return false;
      if (fixed) for (const [key, d] of [['vel', 1], ['acc', 2]]) {
        const b = scene.bounds?.[key];
        if (b) for (let a = 0; a < cs.length; a++) if (b[a]) { const v = at(cs[a], t, d); if (v < b[a][0] || v > b[a][1]) return false; }
      }
    }
    return true;
  };
}
