// Editing obstacles on the canvas, exactly: a region formula is read back as the shape the tools
// make (disk, box, ellipse, half-plane, polygon) when it is exactly one (the shape's formula,
// made again by shapes.js, must give the same text, so nothing is ever guessed), with handles to
// move and resize it; every new position is a rational on the snap grid and the formula is made
// again exactly. A formula that is no such shape can still be moved: `translateRegion` replaces
// each variable v by (v - d) in its tokens (folding `(x - c)` into `(x - (c + d))`), which is
// exactly the region translated by d. No DOM: tested with node --test.
import { ZERO, add, div, isZero, mul, neg, parseRat, rat, sub, toNumber, toText } from './rational.js';
import { boxFormula, diskFormulaSq, ellipseFormulaSq, halfPlaneFormula, lineThrough, polygonFormula } from './shapes.js';
import { compileRegion, tokenize } from './region.js';

const N = '(\\d+(?:\\.\\d+)?(?:/\\d+)?)';
const NS = '(-?\\d+(?:\\.\\d+)?(?:/\\d+)?)';
const esc = (v) => v.replace(/[^A-Za-z0-9_]/g, '');
const sqRe = (v) => `(?:${esc(v)}\\^2|\\(${esc(v)}([+-])${N}\\)\\^2)`;
const centre = (sign, num) => (num === undefined ? ZERO : sign === '-' ? parseRat(num) : neg(parseRat(num)));
const squash = (text) => String(text).replace(/\s+/g, '');
/** `text` in the variables `vars` as the shape tools write it (x, y). */
const toXY = (text, vars) => (vars[0] === 'x' && vars[1] === 'y' ? text : text.replace(new RegExp(`\\b${esc(vars[0])}\\b`, 'g'), '\u0000').replace(new RegExp(`\\b${esc(vars[1])}\\b`, 'g'), 'y').replace(/\u0000/g, 'x'));
const fromXY = (text, vars) => (vars[0] === 'x' && vars[1] === 'y' ? text : text.replace(/\bx\b/g, '\u0000').replace(/\by\b/g, vars[1]).replace(/\u0000/g, vars[0]));

/** The integer coefficients [A, B, C] of a linear text "3*x - 2*y + 5" (no spaces), or null. */
export function parseLinear(s) {
  const out = [0n, 0n, 0n];
  const re = /([+-]?)(?:(\d+)\*)?([xy])|([+-]?)(\d+)/gy;
  let m, at = 0;
  while (at < s.length && (m = re.exec(s))) {
    if (m.index !== at) return null;
    at = re.lastIndex;
    if (m[3]) out[m[3] === 'x' ? 0 : 1] += (m[1] === '-' ? -1n : 1n) * BigInt(m[2] ?? 1);
    else out[2] += (m[4] === '-' ? -1n : 1n) * BigInt(m[5]);
  }
  return at === s.length && s.length > 0 ? out : null;
}

/** Where the lines l1 = 0 and l2 = 0 meet ([Rat, Rat]), or null when they are parallel. */
export function meet([a1, b1, c1], [a2, b2, c2]) {
  const det = a1 * b2 - a2 * b1;
  if (det === 0n) return null;
  return [rat(b1 * c2 - b2 * c1, det), rat(c1 * a2 - c2 * a1, det)];
}

const key = (p) => `${toText(p[0])},${toText(p[1])}`;

/** The corners of a union of CCW triangles (each three lines) in order along its boundary, or null. */
function boundaryOf(triangles) {
  const edges = new Map();
  const pts = new Map();
  for (const [l1, l2, l3] of triangles) {
    const a = meet(l3, l1), b = meet(l1, l2), c = meet(l2, l3);
    if (!a || !b || !c) return null;
    for (const p of [a, b, c]) pts.set(key(p), p);
    for (const [p, q] of [[a, b], [b, c], [c, a]]) edges.set(`${key(p)}>${key(q)}`, [key(p), key(q)]);
  }
  const next = new Map();
  for (const [p, q] of edges.values()) if (!edges.has(`${q}>${p}`)) { if (next.has(p)) return null; next.set(p, q); }
  if (next.size < 3) return null;
  const first = next.keys().next().value;
  const out = [];
  for (let p = first; out.length <= next.size; p = next.get(p)) {
    out.push(pts.get(p));
    if (next.get(p) === first) break;
  }
  return out.length === next.size ? out : null;
}

function polygonFrom(corners, closed, target) {
  if (!corners) return null;
  for (let r = 0; r < corners.length && r < 64; r++) {
    const pts = [...corners.slice(r), ...corners.slice(0, r)];
    try { if (squash(polygonFormula(pts, closed)) === target) return { kind: 'polygon', points: pts, closed }; } catch { return null; }
  }
  return null;
}

/**
 * The shape a region formula exactly is, or null: {kind: 'disk', center, r2, closed},
 * {kind: 'box', a, b, closed}, {kind: 'ellipse', center, rx2, ry2, closed}, {kind: 'halfplane',
 * p, q, closed} (p -> q along its line, the obstacle on the left; p the foot of `near`), or
 * {kind: 'polygon', points, closed}; points are [Rat, Rat]. `vars` are the scene's first two
 * position variables; regions in any other variable are no shape.
 */
export function recognizeShape(region, vars = ['x', 'y'], near = [ZERO, ZERO]) {
  if (typeof region !== 'string' || region.length > 20000) return null;
  const s = squash(toXY(region, vars));
  if (/[^xy0-9+\-*/^().<=>andort]/.test(s)) return null;
  const same = (shape, text) => (squash(text) === s ? shape : null);
  const tryShape = (f) => { try { return f(); } catch { return null; } };
  let m = new RegExp(`^${sqRe('x')}\\+${sqRe('y')}(<=?)${N}$`).exec(s);
  if (m) {
    const shape = { kind: 'disk', center: [centre(m[1], m[2]), centre(m[3], m[4])], r2: parseRat(m[6]), closed: m[5] === '<=' };
    const hit = tryShape(() => same(shape, diskFormulaSq(shape.center, shape.r2, shape.closed)));
    if (hit) return hit;
  }
  m = new RegExp(`^(?:${N}\\*)?${sqRe('x')}\\+(?:${N}\\*)?${sqRe('y')}(<=?)${N}$`).exec(s);
  if (m) {
    const A = parseRat(m[1] ?? '1'), B = parseRat(m[4] ?? '1'), C = parseRat(m[8]);
    const shape = { kind: 'ellipse', center: [centre(m[2], m[3]), centre(m[5], m[6])], rx2: div(C, A), ry2: div(C, B), closed: m[7] === '<=' };
    const hit = tryShape(() => same(shape, ellipseFormulaSq(shape.center, shape.rx2, shape.ry2, shape.closed)));
    if (hit) return hit;
  }
  m = new RegExp(`^${NS}(<=?)x(<=?)${NS}and${NS}(<=?)y(<=?)${NS}$`).exec(s);
  if (m && m[2] === m[3] && m[2] === m[6] && m[2] === m[7]) {
    const shape = { kind: 'box', a: [parseRat(m[1]), parseRat(m[5])], b: [parseRat(m[4]), parseRat(m[8])], closed: m[2] === '<=' };
    const hit = tryShape(() => same(shape, boxFormula(shape.a, shape.b, shape.closed)));
    if (hit) return hit;
  }
  const atoms = s.split('and');
  const lin = atoms.map((a) => /^(.*?)(>=?)0$/.exec(a)).map((x) => (x ? [parseLinear(x[1]), x[2]] : null));
  if (lin.every((x) => x && x[0]) && lin.every((x) => x[1] === lin[0][1])) {
    const closed = lin[0][1] === '>=';
    const lines = lin.map((x) => x[0]);
    if (lines.length === 1) {
      const [A, B, C] = lines[0];
      if (A === 0n && B === 0n) return null;
      const a = rat(A), b = rat(B);
      const t = div(add(add(mul(a, near[0]), mul(b, near[1])), rat(C)), add(mul(a, a), mul(b, b)));
      const p = [sub(near[0], mul(t, a)), sub(near[1], mul(t, b))];
      // q two units or so along the line (the left of p -> q is the obstacle's side).
      const absA = A < 0n ? -A : A, absB = B < 0n ? -B : B;
      const k = rat(2n, absA > absB ? absA : absB);
      const q = [add(p[0], mul(k, b)), sub(p[1], mul(k, a))];
      return tryShape(() => same({ kind: 'halfplane', p, q, closed }, halfPlaneFormula(p, q, closed)));
    }
    if (lines.length >= 3) {
      // Edge i runs from corner i to corner i + 1: corner i is where edges i - 1 and i meet.
      const corners = lines.map((l, i) => meet(lines[(i + lines.length - 1) % lines.length], l));
      return polygonFrom(corners.every(Boolean) ? corners : null, closed, s);
    }
  }
  // A non-convex polygon: a union of triangles (closed), or that union minus its edges (open).
  const open = /^\((.*)\)andnot\(.*\)$/.exec(s);
  const union = open ? open[1] : s;
  const tris = union.split(')or(').map((t) => t.replace(/^\(/, '').replace(/\)$/, '').split('and').map((a) => /^(.*)>=0$/.exec(a)).map((x) => x && parseLinear(x[1])));
  if (tris.length >= 2 && tris.every((t) => t.length === 3 && t.every(Boolean))) return polygonFrom(boundaryOf(tris), !open, s);
  return null;
}

/** The formula of a shape, in the scene's variables. */
export function shapeFormula(shape, vars = ['x', 'y']) {
  const f = {
    disk: () => diskFormulaSq(shape.center, shape.r2, shape.closed),
    ellipse: () => ellipseFormulaSq(shape.center, shape.rx2, shape.ry2, shape.closed),
    box: () => boxFormula(shape.a, shape.b, shape.closed),
    halfplane: () => halfPlaneFormula(shape.p, shape.q, shape.closed),
    polygon: () => polygonFormula(shape.points, shape.closed),
  }[shape.kind];
  return fromXY(f(), vars);
}

const plus = (p, d) => [add(p[0], d[0]), add(p[1], d[1])];

/** The shape moved by d ([Rat, Rat]). */
export function translateShape(shape, d) {
  switch (shape.kind) {
    case 'disk': case 'ellipse': return { ...shape, center: plus(shape.center, d) };
    case 'box': return { ...shape, a: plus(shape.a, d), b: plus(shape.b, d) };
    case 'halfplane': return { ...shape, p: plus(shape.p, d), q: plus(shape.q, d) };
    case 'polygon': return { ...shape, points: shape.points.map((p) => plus(p, d)) };
    default: return shape;
  }
}

/** A square root as a float, for where a handle is drawn (drawing only). */
const root = (r) => Math.sqrt(toNumber(r));

/** The handles of a shape: [{id, at: [float, float], label}] (drawing and picking only). */
export function shapeHandles(shape) {
  const f = (p) => [toNumber(p[0]), toNumber(p[1])];
  switch (shape.kind) {
    case 'disk': { const c = f(shape.center); return [{ id: 'center', at: c, label: 'centre' }, { id: 'radius', at: [c[0] + root(shape.r2), c[1]], label: 'radius' }]; }
    case 'ellipse': { const c = f(shape.center); return [{ id: 'center', at: c, label: 'centre' }, { id: 'rx', at: [c[0] + root(shape.rx2), c[1]], label: 'x semi-axis' }, { id: 'ry', at: [c[0], c[1] + root(shape.ry2)], label: 'y semi-axis' }]; }
    case 'box': return [[0, 0], [1, 0], [1, 1], [0, 1]].map(([i, j]) => ({ id: `corner${i}${j}`, at: [toNumber([shape.a, shape.b][i][0]), toNumber([shape.a, shape.b][j][1])], label: 'corner' }));
    case 'halfplane': return [{ id: 'p', at: f(shape.p), label: 'line end' }, { id: 'q', at: f(shape.q), label: 'line end' }];
    case 'polygon': return shape.points.map((p, i) => ({ id: `v${i}`, at: f(p), label: `corner ${i + 1}` }));
    default: return [];
  }
}

/** A length on the `step` grid, at least one step: the nearest multiple of `step` to |x| (float). */
const snapLength = (x, step) => mul(rat(Math.max(1, Math.round(Math.abs(x) / toNumber(step)))), step);

/**
 * The shape with handle `id` moved to `q` ([Rat, Rat], already snapped); lengths are rounded to
 * the grid `step`. Throws a RangeError when the result is degenerate (the caller keeps the last
 * good shape).
 */
export function dragHandle(shape, id, q, step = rat(1, 4)) {
  const fromC = (a) => toNumber(sub(q[a], shape.center[a]));
  switch (shape.kind) {
    case 'disk':
      if (id === 'center') return { ...shape, center: q };
      { const r = snapLength(Math.hypot(fromC(0), fromC(1)), step); return { ...shape, r2: mul(r, r) }; }
    case 'ellipse':
      if (id === 'center') return { ...shape, center: q };
      if (id === 'rx') { const r = snapLength(fromC(0), step); return { ...shape, rx2: mul(r, r) }; }
      { const r = snapLength(fromC(1), step); return { ...shape, ry2: mul(r, r) }; }
    case 'box': {
      const [i, j] = [Number(id[6]), Number(id[7])];
      const corners = [[...shape.a], [...shape.b]];
      corners[i][0] = q[0]; corners[j][1] = q[1];
      boxFormula(corners[0], corners[1]);
      return { ...shape, a: corners[0], b: corners[1] };
    }
    case 'halfplane': {
      const next = { ...shape, [id]: q };
      lineThrough(next.p, next.q);
      return next;
    }
    case 'polygon': {
      const points = shape.points.map((p, i) => (`v${i}` === id ? q : p));
      polygonFormula(points, shape.closed);
      return { ...shape, points };
    }
    default: return shape;
  }
}

/** "x - 2", "x + 1/2", "x": v shifted by c (v - c). */
function shiftedVar(v, c) {
  if (isZero(c)) return v;
  return c.n < 0n ? `${v} + ${toText(neg(c))}` : `${v} - ${toText(c)}`;
}

/**
 * The region `text` translated by d ([Rat, ...] per variable of `vars`): every variable v
 * becomes (v - d_v), and a `(v - c)` / `(v + c)` already there becomes (v - (c + d_v)). Returns
 * the new text, or throws the parse error of a formula that does not read.
 */
export function translateRegion(text, vars, d) {
  const checked = compileRegion(text, vars);
  if (checked.error) throw Object.assign(new Error(checked.error.message), { api: checked.error });
  const chars = Array.from(text);
  const lineStart = [0];
  chars.forEach((c, i) => { if (c === '\n') lineStart.push(i + 1); });
  const at = (line, col) => lineStart[line - 1] + col - 1;
  const toks = tokenize(text);
  const edits = []; // [from, to, text] in code points
  for (let k = 0; k < toks.length; k++) {
    const t = toks[k];
    const a = t.kind === 'name' ? vars.indexOf(t.text) : -1;
    if (a < 0 || !d[a] || isZero(d[a])) continue;
    const [op, n1, slash, n2, close] = [toks[k + 1], toks[k + 2], toks[k + 3], toks[k + 4], toks[k + 5]];
    const folds = toks[k - 1]?.kind === '(' && (op?.kind === '+' || op?.kind === '-') && n1?.kind === 'num';
    const den = folds && slash?.kind === '/' && n2?.kind === 'num' && close?.kind === ')';
    if (folds && (den || slash?.kind === ')')) {
      const c = parseRat(den ? `${n1.text}/${n2.text}` : n1.text);
      // (v - c) or (v + c) is v - e with e = c or -c; translated it is v - (e + d).
      const e = op.kind === '-' ? c : neg(c);
      const last = den ? n2 : n1;
      edits.push([at(t.line, t.column), at(last.line, last.end), shiftedVar(t.text, add(e, d[a]))]);
      k += den ? 4 : 2;
    } else {
      edits.push([at(t.line, t.column), at(t.line, t.end), `(${shiftedVar(t.text, d[a])})`]);
    }
  }
  for (const [from, to, rep] of edits.reverse()) chars.splice(from, to - from, rep);
  return chars.join('');
}

