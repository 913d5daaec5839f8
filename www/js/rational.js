// Exact rationals over BigInt, for the page's own bookkeeping: waypoint positions, snapping,
// obstacle formulas built from clicks. Decisions never use these; they only make sure that what
// the page sends to the solver is exactly what the user sees ("51/16", never 3.1875000001).
// A Rat is a frozen {n, d} with d > 0 and gcd(n, d) = 1.

const abs = (a) => (a < 0n ? -a : a);
function gcd(a, b) {
  a = abs(a); b = abs(b);
  while (b) [a, b] = [b, a % b];
  return a;
}

export function rat(n, d = 1n) {
  n = BigInt(n); d = BigInt(d);
  if (d === 0n) throw new RangeError('division by zero');
  if (d < 0n) { n = -n; d = -d; }
  const g = gcd(n, d) || 1n;
  return Object.freeze({ n: n / g, d: d / g });
}

export const ZERO = rat(0);
export const ONE = rat(1);

const RAT_RE = /^\s*([+-]?)(\d{1,400})(?:\.(\d{1,400}))?(?:\s*\/\s*([+-]?)(\d{1,400}))?\s*$/;

/** Parses "3", "-2", "0.75", "51/16", "-1.5/2"; returns null for anything else (or a zero denominator). */
export function parseRat(text) {
  if (typeof text === 'number') return Number.isSafeInteger(text) ? rat(text) : fromNumber(text, 1n << 40n);
  if (typeof text !== 'string') return null;
  const m = RAT_RE.exec(text);
  if (!m) return null;
  const frac = m[3] ?? '';
  let n = BigInt(m[2] + frac) * (m[1] === '-' ? -1n : 1n);
  let d = 10n ** BigInt(frac.length);
  if (m[5] !== undefined) {
    const den = BigInt(m[5]) * (m[4] === '-' ? -1n : 1n);
    if (den === 0n) return null;
    d *= den;
  }
  return rat(n, d);
}

export const add = (a, b) => rat(a.n * b.d + b.n * a.d, a.d * b.d);
export const sub = (a, b) => rat(a.n * b.d - b.n * a.d, a.d * b.d);
export const mul = (a, b) => rat(a.n * b.n, a.d * b.d);
export const div = (a, b) => rat(a.n * b.d, a.d * b.n);
export const neg = (a) => rat(-a.n, a.d);
export const cmp = (a, b) => { const c = a.n * b.d - b.n * a.d; return c < 0n ? -1 : c > 0n ? 1 : 0; };
export const eq = (a, b) => a.n === b.n && a.d === b.d;
export const isZero = (a) => a.n === 0n;

/** A float approximation (display and drawing only). */
export function toNumber(a) {
  const n = Number(a.n), d = Number(a.d);
  if (Number.isFinite(n) && Number.isFinite(d)) return n / d;
  // Huge parts: scale both down by the same power of ten first.
  const shift = Math.max(a.n.toString().length, a.d.toString().length) - 300;
  const s = 10n ** BigInt(Math.max(shift, 0));
  return Number(a.n / s) / Number(a.d / s);
}

/** "51/16", "-2", "0" (the solver's own spelling). */
export const toText = (a) => (a.d === 1n ? a.n.toString() : `${a.n}/${a.d}`);

/** The nearest multiple of 1/den to the float x (ties away from zero). */
export function fromNumber(x, den = 1n) {
  den = BigInt(den);
  if (!Number.isFinite(x)) throw new RangeError(`not a finite number: ${x}`);
  return rat(BigInt(Math.round(x * Number(den))), den);
}

/** Snaps the float x to the grid of step `step` (a Rat): the nearest k * step. */
export function snap(x, step) {
  const k = Math.round((x * Number(step.d)) / Number(step.n));
  return mul(rat(k), step);
}

/** A decimal string with at most `digits` decimals (trailing zeros trimmed), exact digits, rounded half up. */
export function toDecimal(a, digits = 6) {
  const s = 10n ** BigInt(digits);
  const sign = a.n < 0n ? '-' : '';
  const q = (abs(a.n) * s * 2n + a.d) / (2n * a.d);
  let int = (q / s).toString();
  let frac = (q % s).toString().padStart(digits, '0').replace(/0+$/, '');
  const text = frac ? `${int}.${frac}` : int;
  return text === '0' ? '0' : sign + text;
}

export const lcm = (a, b) => (a === 0n || b === 0n ? 0n : abs(a * b) / gcd(a, b));
export { gcd };
