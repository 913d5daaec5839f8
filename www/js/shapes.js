// Obstacle tools: disk, axis box, ellipse, half-plane and simple polygon, each written as an
// exact semialgebraic formula in x and y from exact rational points (rational.js). The formula
// is what the solver decides with; the shape is only how the user made it.
import { ONE, ZERO, add, cmp, eq, gcd, isZero, lcm, mul, neg, rat, sub, toText } from './rational.js';

/** "x - 2", "x + 1/2", "x" (the inside of a square). */
function shifted(v, c) {
  if (isZero(c)) return v;
  return c.n < 0n ? `${v} + ${toText(neg(c))}` : `${v} - ${toText(c)}`;
}
const sq = (v, c) => (isZero(c) ? `${v}^2` : `(${shifted(v, c)})^2`);
const coef = (c, body) => (eq(c, ONE) ? body : `${toText(c)}*${body}`);
const rel = (closed, op) => (closed ? `${op}=` : op);

/** A disk {(x, y) : (x - cx)^2 + (y - cy)^2 <= r^2} (open: <). */
export function diskFormula(center, r, closed = true) {
  if (cmp(r, ZERO) <= 0) throw new RangeError('the radius must be positive');
  return diskFormulaSq(center, mul(r, r), closed);
}

/** The same disk from its squared radius `r2` (a disk whose radius is not rational keeps it exactly). */
export function diskFormulaSq(center, r2, closed = true) {
  if (cmp(r2, ZERO) <= 0) throw new RangeError('the radius must be positive');
  return `${sq('x', center[0])} + ${sq('y', center[1])} ${rel(closed, '<')} ${toText(r2)}`;
}

/** An axis-aligned box [x0, x1] x [y0, y1] (corners in any order). */
export function boxFormula(a, b, closed = true) {
  const [x0, x1] = cmp(a[0], b[0]) <= 0 ? [a[0], b[0]] : [b[0], a[0]];
  const [y0, y1] = cmp(a[1], b[1]) <= 0 ? [a[1], b[1]] : [b[1], a[1]];
  if (eq(x0, x1) || eq(y0, y1)) throw new RangeError('the box has no area');
  const r = rel(closed, '<');
  return `${toText(x0)} ${r} x ${r} ${toText(x1)} and ${toText(y0)} ${r} y ${r} ${toText(y1)}`;
}

/** An axis-aligned ellipse with semi-axes rx, ry: ry^2 (x-cx)^2 + rx^2 (y-cy)^2 <= rx^2 ry^2. */
export function ellipseFormula(center, rx, ry, closed = true) {
  if (cmp(rx, ZERO) <= 0 || cmp(ry, ZERO) <= 0) throw new RangeError('the semi-axes must be positive');
  return ellipseFormulaSq(center, mul(rx, rx), mul(ry, ry), closed);
}

/** The same ellipse from its squared semi-axes (rx2 along x, ry2 along y). */
export function ellipseFormulaSq(center, rx2, ry2, closed = true) {
  if (cmp(rx2, ZERO) <= 0 || cmp(ry2, ZERO) <= 0) throw new RangeError('the semi-axes must be positive');
  const a = ry2, b = rx2;
  return `${coef(a, sq('x', center[0]))} + ${coef(b, sq('y', center[1]))} ${rel(closed, '<')} ${toText(mul(a, b))}`;
}

/**
 * The line through p and q as integer coefficients [A, B, C] of A x + B y + C, positive on the
 * left of p -> q (cross(q - p, z - p) > 0), scaled to coprime integers.
 */
export function lineThrough(p, q) {
  const dx = sub(q[0], p[0]), dy = sub(q[1], p[1]);
  if (isZero(dx) && isZero(dy)) throw new RangeError('the two points are equal');
  // cross = dx (y - py) - dy (x - px) = -dy x + dx y + (dy px - dx py)
  const A = neg(dy), B = dx, C = sub(mul(dy, p[0]), mul(dx, p[1]));
  const den = [A, B, C].reduce((m, c) => lcm(m, c.d), 1n);
  const ints = [A, B, C].map((c) => (c.n * den) / c.d);
  const g = ints.reduce((m, c) => gcd(m, c), 0n) || 1n;
  return ints.map((c) => c / g);
}

/** "3*x - 2*y + 5" for integer coefficients. */
export function linearText([A, B, C]) {
  const parts = [];
  const put = (c, v) => {
    if (c === 0n) return;
    const mag = c < 0n ? -c : c;
    const body = v ? (mag === 1n ? v : `${mag}*${v}`) : `${mag}`;
    if (parts.length === 0) parts.push(c < 0n ? `-${body}` : body);
    else parts.push(c < 0n ? `- ${body}` : `+ ${body}`);
  };
  put(A, 'x'); put(B, 'y'); put(C, '');
  return parts.length ? parts.join(' ') : '0';
}

/** The half-plane on the left of the directed line p -> q (its boundary included when closed). */
export function halfPlaneFormula(p, q, closed = true) {
  return `${linearText(lineThrough(p, q))} ${rel(closed, '>')} 0`;
}

const cross = (o, a, b) => sub(mul(sub(a[0], o[0]), sub(b[1], o[1])), mul(sub(a[1], o[1]), sub(b[0], o[0])));
const sgn = (r) => (r.n < 0n ? -1 : r.n > 0n ? 1 : 0);

/** Twice the signed area (positive for counter-clockwise). */
export function signedArea2(pts) {
  let s = ZERO;
  for (let i = 0; i < pts.length; i++) {
    const a = pts[i], b = pts[(i + 1) % pts.length];
    s = add(s, sub(mul(a[0], b[1]), mul(b[0], a[1])));
  }
  return s;
}

function onSegment(p, q, r) {
  // r is collinear with p, q: is it within their bounding box?
  const within = (i) => cmp(r[i], (cmp(p[i], q[i]) <= 0 ? p : q)[i]) >= 0 && cmp(r[i], (cmp(p[i], q[i]) <= 0 ? q : p)[i]) <= 0;
  return within(0) && within(1);
}

function segmentsIntersect(p1, p2, p3, p4) {
  const d1 = sgn(cross(p3, p4, p1)), d2 = sgn(cross(p3, p4, p2));
  const d3 = sgn(cross(p1, p2, p3)), d4 = sgn(cross(p1, p2, p4));
  if (d1 * d2 < 0 && d3 * d4 < 0) return true;
  return (d1 === 0 && onSegment(p3, p4, p1)) || (d2 === 0 && onSegment(p3, p4, p2)) ||
    (d3 === 0 && onSegment(p1, p2, p3)) || (d4 === 0 && onSegment(p1, p2, p4));
}

/** Why `pts` is not a simple polygon (null when it is one): too few points, repeated points, crossing edges, zero area. */
export function polygonProblem(pts) {
  const n = pts.length;
  if (n < 3) return 'a polygon needs at least 3 corners';
  for (let i = 0; i < n; i++) for (let j = i + 1; j < n; j++) if (eq(pts[i][0], pts[j][0]) && eq(pts[i][1], pts[j][1])) return `corners ${i + 1} and ${j + 1} are the same point`;
  for (let i = 0; i < n; i++) {
    for (let j = i + 1; j < n; j++) {
      const adjacent = j === i + 1 || (i === 0 && j === n - 1);
      if (adjacent) continue;
      if (segmentsIntersect(pts[i], pts[(i + 1) % n], pts[j], pts[(j + 1) % n])) return `edges ${i + 1} and ${j + 1} cross: the polygon is not simple`;
    }
  }
  for (let i = 0; i < n; i++) {
    // Adjacent edges folding back onto each other.
    const a = pts[(i + n - 1) % n], b = pts[i], c = pts[(i + 1) % n];
    if (sgn(cross(a, b, c)) === 0 && !onSegment(a, c, b)) return `edges ${i} and ${i + 1} overlap`;
  }
  if (isZero(signedArea2(pts))) return 'the polygon has no area';
  return null;
}

const isConvexCcw = (pts) => pts.every((b, i) => sgn(cross(pts[(i + pts.length - 1) % pts.length], b, pts[(i + 1) % pts.length])) >= 0);

/** Ear clipping of a simple counter-clockwise polygon, exactly: a list of triangles (index triples). */
export function triangulate(pts) {
  const idx = pts.map((_, i) => i);
  const tris = [];
  let guard = 0;
  while (idx.length > 3 && guard++ < 10000) {
    let clipped = false;
    for (let k = 0; k < idx.length; k++) {
      const ia = idx[(k + idx.length - 1) % idx.length], ib = idx[k], ic = idx[(k + 1) % idx.length];
      const a = pts[ia], b = pts[ib], c = pts[ic];
      const turn = sgn(cross(a, b, c));
      if (turn < 0) continue; // reflex
      if (turn === 0) { idx.splice(k, 1); clipped = true; break; } // a straight corner: drop it
      const inside = idx.some((j) => {
        if (j === ia || j === ib || j === ic) return false;
        const p = pts[j];
        return sgn(cross(a, b, p)) >= 0 && sgn(cross(b, c, p)) >= 0 && sgn(cross(c, a, p)) >= 0;
      });
      if (inside) continue;
      tris.push([ia, ib, ic]);
      idx.splice(k, 1);
      clipped = true;
      break;
    }
    if (!clipped) throw new Error('invariant: a simple polygon always has an ear');
  }
  if (idx.length === 3 && sgn(cross(pts[idx[0]], pts[idx[1]], pts[idx[2]])) !== 0) tris.push([idx[0], idx[1], idx[2]]);
  return tris;
}

/**
 * A simple polygon (corners in order, either orientation) as a formula. A convex polygon is one
 * conjunction of half-planes; any other is the union of the triangles of an exact ear-clipping.
 * Closed: the union of closed pieces is exactly the closed polygon. Open: that union minus the
 * polygon's edges (each edge: on its line and between its ends), which is exactly the interior.
 */
export function polygonFormula(points, closed = true) {
  const problem = polygonProblem(points);
  if (problem) throw new RangeError(problem);
  let pts = points.map((p) => [p[0], p[1]]);
  if (sgn(signedArea2(pts)) < 0) pts = pts.reverse();
  // Straight corners add nothing.
  pts = pts.filter((b, i) => sgn(cross(pts[(i + pts.length - 1) % pts.length], b, pts[(i + 1) % pts.length])) !== 0);
  const half = (p, q, strict) => `${linearText(lineThrough(p, q))} ${strict ? '>' : '>='} 0`;
  if (isConvexCcw(pts)) return pts.map((p, i) => half(p, pts[(i + 1) % pts.length], !closed)).join(' and ');
  const tris = triangulate(pts).map(([a, b, c]) => `(${half(pts[a], pts[b], false)} and ${half(pts[b], pts[c], false)} and ${half(pts[c], pts[a], false)})`);
  const union = tris.join(' or ');
  if (closed) return union;
  const edges = pts.map((p, i) => {
    const q = pts[(i + 1) % pts.length];
    const dx = sub(q[0], p[0]), dy = sub(q[1], p[1]);
    // along: positive on q's side of the line through p perpendicular to pq; back: on p's side of the one through q.
    const along = lineThrough(p, [add(p[0], dy), sub(p[1], dx)]);
    const back = lineThrough(q, [sub(q[0], dy), add(q[1], dx)]);
    return `(${linearText(lineThrough(p, q))} = 0 and ${linearText(along)} >= 0 and ${linearText(back)} >= 0)`;
  });
  return `(${union}) and not (${edges.join(' or ')})`;
}

export { rat };

/**
 * Where "Add a formula" puts its starter disk: the point of the `step` grid nearest `near` (the
 * view's centre, floats) that is at least `clearance` from every point of `points` (the start,
 * the waypoints, the goal, floats), as [Rat, Rat]; a disk on the start made the scene invalid
 * the moment it was added. Searches rings of grid points outwards; `near` itself if none is free.
 */
export function freeSpot(points, near, clearance, step = rat(1, 2), rings = 40) {
  const s = Number(step.n) / Number(step.d);
  const base = [Math.round(near[0] / s), Math.round(near[1] / s)];
  const ok = (x, y) => points.every(([px, py]) => !(Number.isFinite(px) && Number.isFinite(py)) || Math.hypot(px - x, py - y) >= clearance);
  for (let r = 0; r <= rings; r++) {
    // The ring at Chebyshev distance r, nearest (Euclidean) first.
    const ring = [];
    for (let i = -r; i <= r; i++) for (let j = -r; j <= r; j++) if (Math.max(Math.abs(i), Math.abs(j)) === r) ring.push([i, j]);
    ring.sort((a, b) => Math.hypot(...a) - Math.hypot(...b) || a[0] - b[0] || a[1] - b[1]);
    for (const [i, j] of ring) {
      const gx = base[0] + i, gy = base[1] + j;
      if (ok(gx * s, gy * s)) return [mul(rat(gx), step), mul(rat(gy), step)];
    }
  }
  return [mul(rat(base[0]), step), mul(rat(base[1]), step)];
}
