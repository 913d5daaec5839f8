// Parameters as sliders: any rational of the scene (a coordinate of a point, a velocity or
// acceleration bound, a shape's centre, radius, corner or semi-axis, or a number written in a
// free formula) named by a descriptor that reads and writes it exactly in the problem. A slider
// moves it along the snap grid (min + k * step, exact); the formula of an obstacle is made again
// (shape-edit.js) or has that one number replaced. No DOM: tested with node --test.
import { add, cmp, div, mul, parseRat, rat, toText } from './rational.js';
import { tokenize } from './region.js';
import { recognizeShape, shapeFormula } from './shape-edit.js';

const SHAPE_PARAMS = {
  disk: [['cx', 'centre x'], ['cy', 'centre y'], ['r', 'radius']],
  box: [['x0', 'left'], ['x1', 'right'], ['y0', 'bottom'], ['y1', 'top']],
  ellipse: [['cx', 'centre x'], ['cy', 'centre y'], ['rx', 'x semi-axis'], ['ry', 'y semi-axis']],
};
/** Parameters that must stay positive (a slider's range starts at one step). */
const POSITIVE = new Set(['r', 'rx', 'ry', 'literal']);

/** The square root of a rational when it is one, else null. */
function ratSqrt(q) {
  const root = (n) => { if (n < 0n) return null; let x = BigInt(Math.floor(Math.sqrt(Number(n)))); while (x * x > n) x--; while ((x + 1n) * (x + 1n) <= n) x++; return x * x === n ? x : null; };
  const a = root(q.n), b = root(q.d);
  return a !== null && b !== null ? rat(a, b) : null;
}

/**
 * The number literals of a formula that a slider may change: [{from, to, text}] (code point
 * spans); `a/b` is one literal; exponents are left out (they must stay natural numbers).
 */
export function formulaLiterals(text) {
  let toks;
  try { toks = tokenize(text); } catch { return []; }
  const chars = Array.from(text);
  const lineStart = [0];
  chars.forEach((c, i) => { if (c === '\n') lineStart.push(i + 1); });
  const at = (t, end) => lineStart[t.line - 1] + (end ? t.end : t.column) - 1;
  const out = [];
  for (let k = 0; k < toks.length; k++) {
    const t = toks[k];
    if (t.kind !== 'num' || toks[k - 1]?.kind === '^') continue;
    const frac = toks[k + 1]?.kind === '/' && toks[k + 2]?.kind === 'num' && toks[k - 1]?.kind !== '/' && toks[k + 3]?.kind !== '^' && toks[k + 3]?.kind !== '/';
    const last = frac ? toks[k + 2] : t;
    const paren = toks[k - 1]?.kind === '(' && toks[frac ? k + 3 : k + 1]?.kind === ')' && frac;
    out.push({ from: at(paren ? toks[k - 1] : t), to: at(paren ? toks[k + 3] : last, true), text: chars.slice(at(t), at(last, true)).join('') });
    if (frac) k += 2;
  }
  return out;
}

/** Every parameter of the problem a slider can take: [{desc, label}] (`names`: the position variables). */
export function bindables(problem, names) {
  const out = [];
  const pts = [problem.start, ...(problem.waypoints ?? []), problem.goal];
  pts.forEach((p, i) => names.forEach((v, a) => {
    const label = i === 0 ? 'start' : i === pts.length - 1 ? 'goal' : `waypoint ${i}`;
    out.push({ desc: { kind: 'point', index: i, axis: a }, label: `${label} ${v}` });
  }));
  for (const [key, what] of [['velocity_bounds', 'velocity'], ['acceleration_bounds', 'acceleration']]) {
    (problem[key] ?? []).forEach((b, a) => { if (Array.isArray(b)) b.forEach((_, side) => out.push({ desc: { kind: 'bound', key, axis: a, side }, label: `${what} ${side ? 'upper' : 'lower'} bound on ${names[a]}` })); });
  }
  (problem.obstacles ?? []).forEach((o, i) => {
    const name = `obstacle ${i + 1} "${o?.name ?? ''}"`;
    const shape = names.length === 2 ? recognizeShape(o?.region, names) : null;
    if (shape && SHAPE_PARAMS[shape.kind]) {
      for (const [p, words] of SHAPE_PARAMS[shape.kind]) if (readParam(problem, { kind: 'shape', obstacle: i, param: p }, names)) out.push({ desc: { kind: 'shape', obstacle: i, param: p }, label: `${name} ${words}` });
    } else {
      formulaLiterals(String(o?.region ?? '')).forEach((lit, k) => out.push({ desc: { kind: 'literal', obstacle: i, index: k }, label: `${name}: number ${k + 1} (${lit.text})` }));
    }
  });
  return out;
}

/** A descriptor as a key (the slider's identity). */
export const paramKey = (d) => JSON.stringify(d);

/** The exact value a descriptor names, or null (gone, not a rational, not a shape any more). */
export function readParam(problem, d, names = ['x', 'y']) {
  switch (d.kind) {
    case 'point': return parseRat(String([problem.start, ...(problem.waypoints ?? []), problem.goal][d.index]?.position?.[d.axis] ?? ''));
    case 'bound': return parseRat(String(problem[d.key]?.[d.axis]?.[d.side] ?? ''));
    case 'shape': {
      const s = recognizeShape(problem.obstacles?.[d.obstacle]?.region, names);
      if (!s) return null;
      const get = {
        cx: () => s.center[0], cy: () => s.center[1], r: () => ratSqrt(s.r2), rx: () => ratSqrt(s.rx2), ry: () => ratSqrt(s.ry2),
        x0: () => s.a[0], x1: () => s.b[0], y0: () => s.a[1], y1: () => s.b[1],
      }[d.param];
      // Only the parameters of the shape it is now (the formula may have been edited since).
      return (SHAPE_PARAMS[s.kind] ?? []).some(([p]) => p === d.param) ? get() ?? null : null;
    }
    case 'literal': {
      const lit = formulaLiterals(String(problem.obstacles?.[d.obstacle]?.region ?? ''))[d.index];
      return lit ? parseRat(lit.text) : null;
    }
    default: return null;
  }
}

/** Writes `value` (a Rat) where the descriptor points, exactly; throws a RangeError when it cannot (a degenerate shape). */
export function writeParam(problem, d, value, names = ['x', 'y']) {
  const text = toText(value);
  switch (d.kind) {
    case 'point': {
      const p = [problem.start, ...(problem.waypoints ?? []), problem.goal][d.index];
      p.position = [...p.position];
      p.position[d.axis] = text;
      return;
    }
    case 'bound': {
      problem[d.key] = problem[d.key].map((b) => (Array.isArray(b) ? [...b] : b));
      problem[d.key][d.axis][d.side] = text;
      return;
    }
    case 'shape': {
      const o = problem.obstacles[d.obstacle];
      const s = recognizeShape(o.region, names);
      if (!s || !(SHAPE_PARAMS[s.kind] ?? []).some(([p]) => p === d.param)) throw new RangeError('the obstacle is no longer that shape');
      const sq = mul(value, value);
      const set = {
        cx: () => { s.center = [value, s.center[1]]; }, cy: () => { s.center = [s.center[0], value]; },
        r: () => { s.r2 = sq; }, rx: () => { s.rx2 = sq; }, ry: () => { s.ry2 = sq; },
        x0: () => { s.a = [value, s.a[1]]; }, x1: () => { s.b = [value, s.b[1]]; }, y0: () => { s.a = [s.a[0], value]; }, y1: () => { s.b = [s.b[0], value]; },
      }[d.param];
      set();
      o.region = shapeFormula(s, names);
      return;
    }
    case 'literal': {
      const o = problem.obstacles[d.obstacle];
      const lit = formulaLiterals(o.region)[d.index];
      if (!lit) throw new RangeError('the formula no longer has that number');
      if (cmp(value, rat(0)) < 0) throw new RangeError('a number in a formula stays positive here');
      const chars = Array.from(o.region);
      chars.splice(lit.from, lit.to - lit.from, value.d === 1n ? text : `(${text})`);
      o.region = chars.join('');
      return;
    }
    default: throw new RangeError(`no parameter ${d.kind}`);
  }
}

/**
 * A slider's range around `value` on the grid `step`: {min, max, steps, at} with value about
 * min + at * step; min is one step for parameters that must stay positive.
 */
export function sliderRange(value, step, kind) {
  const k = (r) => { const q = div(r, step); return BigInt(Math.round(Number(q.n) / Number(q.d))); };
  const span = Math.max(8, Math.abs(Number(k(value))));
  let lo = k(value) - BigInt(span), hi = k(value) + BigInt(span);
  if (POSITIVE.has(kind) && lo < 1n) lo = 1n;
  if (hi <= lo) hi = lo + 8n;
  const min = mul(rat(lo), step);
  return { min, max: mul(rat(hi), step), steps: Number(hi - lo), at: Math.min(Math.max(Number(k(value) - lo), 0), Number(hi - lo)) };
}

/** The value at slider position `k` (an integer): min + k * step, exact. */
export const sliderValue = (range, step, k) => add(range.min, mul(rat(k), step));

