// The solver's explanations in a student's notation. Pure functions over the text the solver
// returns (it stays the authority; nothing here decides): algebraic numbers written as radicals
// when they are quadratic (`root(x^2 - 6, (2, 3))` and `sqrt(24)` are `2*sqrt(6)`) or else as
// "the root of P(s) in (lo, hi)" in the variable the sentence names, with decimals beside; the
// editor's numbering (segments, waypoints, obstacles from 1; the solver counts from 0); one time
// base per message; long formulas split out so the page can fold them; parameter sets without
// repeated or implied conditions. Every rewrite is exact. Tested with node --test.
import { ONE, ZERO, add, cmp, div, isZero, lcm, mul, neg, parseRat, rat, sub, toDecimal, toText } from './rational.js';

const NUM = '-?\\d+(?:/\\d+)?';

/** sqrt of a non-negative integer n as [k, m] with n = k^2 m (square factors below 2000 taken out). */
export function squarePart(n) {
  let k = 1n, m = n;
  for (let p = 2n; p < 2000n && p * p <= m; p++) {
    while (m % (p * p) === 0n) { m /= p * p; k *= p; }
  }
  return [k, m];
}

/** "u + v*sqrt(m)" written as a student would: 2*sqrt(6), sqrt(105)/2, (3 + sqrt(5))/2, 1 - sqrt(2). */
export function radicalText(u, v, m) {
  if (m === 1n) return toText(add(u, v));
  if (isZero(v) || m === 0n) return toText(u);
  const d = lcm(u.d, v.d);
  const U = (u.n * d) / u.d, V = (v.n * d) / v.d;
  const mag = V < 0n ? -V : V;
  const surd = `${mag === 1n ? '' : `${mag}*`}sqrt(${m})`;
  if (U === 0n) return `${V < 0n ? '-' : ''}${surd}${d === 1n ? '' : `/${d}`}`;
  const body = `${U} ${V < 0n ? '-' : '+'} ${surd}`;
  return d === 1n ? body : `(${body})/${d}`;
}

/** u + v*sqrt(q) for a rational q >= 0, simplified: {u, v, m} with m a square-free-ish integer. */
function sqrtOf(q, u = ZERO, v = ONE) {
  const [k, m] = squarePart(q.n * q.d);
  return { u, v: mul(v, rat(k, q.d)), m };
}

/** The coefficients (Rats, lowest degree first) of a univariate polynomial text in `name`, or null. */
export function parseUnivariate(text, name = 'x') {
  const s = String(text).replace(/\s+/g, '');
  const re = new RegExp(`([+-]?)(\\d+(?:/\\d+)?)?(\\*?${name}(?:\\^(\\d+))?)?`, 'y');
  const cs = [];
  let at = 0;
  while (at < s.length) {
    re.lastIndex = at;
    const m = re.exec(s);
    if (!m || re.lastIndex === at || (!m[2] && !m[3])) return null;
    if (m[3] && m[3].startsWith('*') && !m[2]) return null;
    at = re.lastIndex;
    const deg = m[3] ? Number(m[4] ?? 1) : 0;
    if (deg > 64) return null;
    const c = mul(parseRat(m[2] ?? '1'), rat(m[1] === '-' ? -1 : 1));
    while (cs.length <= deg) cs.push(ZERO);
    cs[deg] = add(cs[deg], c);
  }
  while (cs.length && isZero(cs[cs.length - 1])) cs.pop();
  return cs.length ? cs : null;
}

/** Whether u + v*sqrt(m) > q, exactly (m >= 0). */
function above(u, v, m, q) {
  const w = sub(u, q); // u - q + v sqrt(m) > 0 ?
  const vs = mul(mul(v, v), rat(m)); // (v sqrt(m))^2
  const sv = cmp(v, ZERO), sw = cmp(w, ZERO);
  if (sv >= 0 && sw >= 0) return sv > 0 && m > 0n ? true : sw > 0;
  if (sv <= 0 && sw <= 0) return false;
  return sv > 0 ? cmp(vs, mul(w, w)) > 0 : cmp(mul(w, w), vs) > 0;
}

/**
 * The root of a quadratic (coefficients [c, b, a]) in the interval (lo, hi) as a radical text,
 * decided exactly; null if neither root is in it.
 */
export function quadraticRoot([c, b, a], lo, hi) {
  if (cmp(a, ZERO) < 0) [a, b, c] = [neg(a), neg(b), neg(c)];
  const D = sub(mul(b, b), mul(rat(4), mul(a, c)));
  if (cmp(D, ZERO) < 0) return null;
  const two = mul(rat(2), a);
  const base = div(neg(b), two);
  for (const sign of [1, -1]) {
    const r = sqrtOf(D, base, div(rat(sign), two));
    const inside = (q, strictAbove) => (strictAbove ? above(r.u, r.v, r.m, q) : !above(r.u, r.v, r.m, q));
    if (inside(lo, true) && inside(hi, false)) return radicalText(r.u, r.v, r.m);
  }
  return null;
}

/** r rounded down (sign 1) or, given -r, up (sign -1) to `digits` decimals, trailing zeros trimmed. */
function decimalDown(r, sign = 1, digits = 12) {
  const s = 10n ** BigInt(digits);
  const q = r.n * s, fl = q / r.d - (q % r.d !== 0n && q < 0n ? 1n : 0n); // floor(r * 10^digits)
  return toDecimal(mul(rat(fl * BigInt(sign)), rat(1n, s)), digits);
}

/** The root in (lo, hi) as a 6-digit float by bisection (the decimal beside an exact number; display only). */
function floatRoot(cs, lo, hi) {
  const f = (t) => (cs ?? []).reduceRight((v, c) => v * t + Number(c.n) / Number(c.d), 0);
  let a = Number(lo.n) / Number(lo.d), b = Number(hi.n) / Number(hi.d);
  const fa = f(a);
  for (let k = 0; k < 80 && cs; k++) { const m = (a + b) / 2; if ((f(m) < 0) === (fa < 0)) a = m; else b = m; }
  return String(Number(((a + b) / 2).toPrecision(6)));
}

/**
 * An exact number as the solver writes it ("sqrt(24)", "sqrt(105/4)", "sqrt(8)/2",
 * "root(x^2 - 6, (2, 3))"), as a radical when it is one: "2*sqrt(6)". Anything else unchanged.
 */
export function studentNumber(text) {
  const s = String(text ?? '').trim();
  let m = new RegExp(`^(?:(${NUM})\\*)?sqrt\\((${NUM})\\)(?:/(\\d+))?$`).exec(s);
  if (m) {
    const q = parseRat(m[2]);
    if (!q || q.n < 0n) return s;
    const r = sqrtOf(q, ZERO, div(parseRat(m[1] ?? '1'), parseRat(m[3] ?? '1')));
    return radicalText(r.u, r.v, r.m);
  }
  m = new RegExp(`^root\\((.*), \\((${NUM}), (${NUM})\\)\\)$`).exec(s);
  if (m) {
    const cs = parseUnivariate(m[1]);
    if (cs && cs.length === 3) return quadraticRoot(cs, parseRat(m[2]), parseRat(m[3])) ?? s;
    if (cs && cs.length === 2) return toText(neg(div(cs[0], cs[1])));
  }
  return s;
}

/** "root(P, (lo, hi))" in a sentence: a radical with its decimal, or the root of P in `name` with its interval. */
function rootWords(poly, lo, hi, name) {
  const l = parseRat(lo), h = parseRat(hi);
  const exact = studentNumber(`root(${poly}, (${lo}, ${hi}))`);
  const approx = `≈ ${floatRoot(parseUnivariate(poly), l, h)}`;
  if (!exact.startsWith('root(')) return `${exact} ${approx}`;
  const p = name === 'x' ? poly : poly.replace(/\bx\b/g, name);
  // The interval widened outwards to 12 decimals (so it still holds the root).
  return `the root of ${p} = 0 with ${name} in (${decimalDown(l)}, ${decimalDown(neg(h), -1)}), ${name} ${approx}`;
}

/**
 * A solver message in the editor's terms, as parts: [{text}, {formula}] (a formula longer than
 * `fold` characters after an obstacle's name, for the page to fold behind "show formula").
 */
export function studentMessage(text, { fold = 48 } = {}) {
  let s = String(text ?? '');
  // The solver counts from 0; the editor (and the plots' read-out) from 1.
  s = s.replace(/\b(segment|obstacle|waypoint) (\d+)\b/gi, (_, w, i) => `${w} ${Number(i) + 1}`)
    .replace(/\b(obstacle|waypoint|segment)s\[(\d+)\](?:\.(\w+))?/g, (_, w, i, field) => `${w} ${Number(i) + 1}${field ? `'s ${field}` : ''}`);
  s = s.replace(new RegExp(`(?:(${NUM})\\*)?sqrt\\((${NUM})\\)(?:/(\\d+))?`, 'g'), (m) => `${studentNumber(m)} ≈ ${approxRadical(m)}`);
  // Algebraic numbers: the polynomial in the variable the sentence names (s = t/T, not x).
  // (The solver's own decimal after it, "(~0.0976...)", is dropped: the rewrite carries one.)
  s = s.replace(new RegExp(`(s = t/T = |T = |t = )?root\\(([^()]*), \\((${NUM}), (${NUM})\\)\\)(?: \\(~[-\\d.]+\\))?`, 'g'),
    (_, lead, poly, lo, hi) => `${lead ?? ''}${rootWords(poly, lo, hi, lead === 's = t/T = ' ? 's' : lead === 'T = ' ? 'T' : lead === 't = ' ? 't' : 'x')}`);
  s = s.replace(/\((~[-\d.]+(?:, ~[-\d.]+)*)\)/g, (_, inner) => {
    const xs = inner.split(', ').map((x) => String(Number(Number(x.slice(1)).toPrecision(5))));
    return xs.length === 1 ? `(≈ ${xs[0]})` : `≈ (${xs.join(', ')})`;
  });
  // The solver points at its reply's field; the page shows it as a panel.
  s = s.replace(/\bsee parameter_region\b/g, 'see the parameter region panel');
  // Long formulas after an obstacle's name: their own part.
  const parts = [];
  const re = /("[^"]*") \(/g;
  let last = 0, m;
  while ((m = re.exec(s))) {
    let depth = 1, j = re.lastIndex;
    for (; j < s.length && depth; j++) depth += s[j] === '(' ? 1 : s[j] === ')' ? -1 : 0;
    const inner = s.slice(re.lastIndex, j - 1);
    if (depth || inner.length <= fold) continue;
    parts.push({ text: s.slice(last, m.index + m[1].length + 1) }, { formula: inner });
    last = j;
    re.lastIndex = j;
  }
  parts.push({ text: s.slice(last) });
  return parts.filter((p) => p.formula || p.text);
}

/** A float for "c*sqrt(q)/d" (the decimal beside a radical; display only). */
function approxRadical(text) {
  const m = new RegExp(`^(?:(${NUM})\\*)?sqrt\\((${NUM})\\)(?:/(\\d+))?$`).exec(text);
  const f = (x) => { const r = parseRat(x); return Number(r.n) / Number(r.d); };
  return m ? String(Number(((f(m[1] ?? '1') * Math.sqrt(f(m[2]))) / f(m[3] ?? '1')).toPrecision(6))) : '';
}

/** The whole message as one string (for lists that show text only). */
export const studentText = (text, options) => studentMessage(text, options).map((p) => p.text ?? `(${p.formula})`).join('');

/**
 * A parameter set (a conjunction as the solver writes it) without repeated or implied
 * conditions, one condition per entry: identical atoms once, and of bounds on one power of T
 * (c*T^k - e >= 0 with c > 0: T^k >= e/c) only the strongest. A formula with `or`, `not` or
 * implications is returned whole (its atoms are not all needed). Returns the list of conditions.
 */
export function parameterConditions(formula) {
  const f = String(formula ?? '').trim();
  if (/\b(or|not)\b|==>|<==>/.test(f)) return [f];
  // Parentheses only around groups of conjuncts ("(A and B) and (C and D)"), none inside an atom.
  const pieces = f.split(/\s+and\s+/).map((a) => a.replace(/^\(+/, '').replace(/\)+$/, '').trim());
  if (pieces.some((a) => /[()]/.test(a) || !a)) return [f];
  const atoms = pieces.map((a) => a.replace(/\s+/g, ' '));
  const seen = new Set(), out = [], bounds = new Map();
  const bound = new RegExp(`^(?:(\\d+(?:/\\d+)?)\\*)?T(?:\\^(\\d+))? ([+-]) (\\d+(?:/\\d+)?) (>=|>) 0$`);
  for (const a of atoms) {
    const m = bound.exec(a);
    if (m) {
      const e = div(mul(parseRat(m[4]), rat(m[3] === '-' ? 1 : -1)), parseRat(m[1] ?? '1'));
      const k = m[2] ?? '1';
      const strict = m[5] === '>';
      const b = bounds.get(k);
      if (!b) { bounds.set(k, { e, strict, at: out.length }); out.push(null); } else if (cmp(e, b.e) > 0 || (cmp(e, b.e) === 0 && strict)) Object.assign(b, { e, strict });
      continue;
    }
    if (!seen.has(a)) { seen.add(a); out.push(a); }
  }
  for (const [k, { e, strict, at }] of bounds) out[at] = `T${k === '1' ? '' : `^${k}`} ${strict ? '>' : '>='} ${toText(e)}`;
  return out;
}

