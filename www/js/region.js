// A float evaluator of the qeplan formula grammar, for DRAWING regions only: the solver decides
// everything exactly in wasm. `compileRegion(text)` parses a quantifier-free formula in the
// position variables and returns {test(env) -> boolean, closedness, variables}, or {error} shaped
// like the solver's ApiError (line, column, end_column; 1-based, code points) so the page can
// underline a mistake while the user types. The compiled form is a tree of closures: no eval, no
// Function constructor (the page's CSP forbids both). It accepts and refuses what the solver's
// parser does, with the same limits and columns: tests/golden/regions.json is a corpus both must
// read alike (tests/js/regions.test.mjs here, tests/regions.rs for the solver).
//
// Grammar (README, "The formula language"; quantifiers are refused here because regions are
// quantifier-free):
//   equiv := implies ['<==>' implies]   implies := disj ['==>' implies]
//   disj := conj ('or' conj)*   conj := unary ('and' unary)*
//   unary := 'not' unary | 'true' | 'false' | '(' formula ')' | atom
//   atom := poly rel poly (rel poly)*     rel := = <> != < <= > >=
//   poly := term (('+'|'-') term)*   term := signed (('*'|'/') signed)*
//   signed := ('+'|'-')* power   power := primary ['^' natural]   primary := number | name | '(' poly ')'

// The solver's limits (tests/golden/regions.json holds formulas both must read alike): a region of
// at most 64 KiB of UTF-8 (motion::model::MAX_REGION_BYTES), 200 levels of nesting, exponents up
// to 10000 and literals of at most 10000 digits (src/poly/parse.rs).
export const MAX_REGION_BYTES = 64 * 1024;
const MAX_DEPTH = 200;
const MAX_DIGITS = 10000;
const MAX_EXPONENT = 10000; // also the largest total degree of any product or power
// Operators of other languages, refused as the solver's lexer refuses them, with its hints.
const UNKNOWN_OPS = [['<==>', null], ['<=>', 'use <==> for equivalence'], ['<==', 'use ==> with the sides swapped'], ['==>', null],
  ['**', 'use ^ for powers: x^2'], ['/\\', 'use and'], ['/=', 'use <> or != for `not equal`'], ['==', 'use = for equality'],
  ['=>', 'use ==> for implication (or >= for `greater or equal`)'], ['=<', 'use <='], ['!=', null], ['!', 'use not'],
  ['&&', 'use and'], ['&', 'use and'], ['||', 'use or'], ['|', 'use or'], ['\\/', 'use or'], ['~', 'use not']];
const KEYWORDS = new Set(['ex', 'all', 'not', 'and', 'or', 'true', 'false']);
const RELS = ['<==>', '==>', '<=', '>=', '<>', '!=', '=', '<', '>'];

/** The tokens of a formula (kind, text, line, column, end; an `eof` last); throws {api} on a lexical error. */
export function tokenize(src) {
  const toks = [];
  let line = 1, col = 1, i = 0;
  const chars = Array.from(src);
  while (i < chars.length) {
    const c = chars[i];
    if (c === '\n') { line++; col = 1; i++; continue; }
    if (c === ' ' || c === '\t' || c === '\r') { col++; i++; continue; }
    const start = { line, column: col };
    let m;
    const rest = chars.slice(i, i + 4).join('');
    if (/[0-9]/.test(c)) {
      let j = i;
      while (j < chars.length && /[0-9]/.test(chars[j])) j++;
      if (chars[j] === '.' && /[0-9]/.test(chars[j + 1] ?? '')) {
        j++;
        while (j < chars.length && /[0-9]/.test(chars[j])) j++;
      }
      const text = chars.slice(i, j).join('');
      const digits = text.replace('.', '').length;
      if (digits > MAX_DIGITS) throw parseError(`number has ${digits} digits, more than the limit of ${MAX_DIGITS}`, start.line, start.column, col + (j - i));
      toks.push({ kind: 'num', text, value: Number(text), ...start, end: col + (j - i) });
      col += j - i; i = j; continue;
    }
    if (/[A-Za-z_]/.test(c)) {
      let j = i;
      while (j < chars.length && /[A-Za-z0-9_]/.test(chars[j])) j++;
      const text = chars.slice(i, j).join('');
      toks.push({ kind: KEYWORDS.has(text) ? text : 'name', text, ...start, end: col + (j - i) });
      col += j - i; i = j; continue;
    }
    const unknown = UNKNOWN_OPS.find(([op]) => rest.startsWith(op));
    if (unknown && unknown[1]) throw parseError(`unknown operator \`${unknown[0]}\``, start.line, start.column, start.column + unknown[0].length, unknown[1]);
    if ((m = RELS.find((r) => rest.startsWith(r)))) {
      toks.push({ kind: m === '<==>' || m === '==>' ? m : 'rel', text: m, ...start, end: col + m.length });
      col += m.length; i += m.length; continue;
    }
    if ('+-*/^(),:'.includes(c)) {
      toks.push({ kind: c, text: c, ...start, end: col + 1 });
      col++; i++; continue;
    }
    throw parseError(`unexpected character \`${c}\``, start.line, start.column, start.column + 1);
  }
  toks.push({ kind: 'eof', text: '', line, column: col, end: col + 1 });
  return toks;
}

function parseError(message, line, column, end_column, hint = undefined) {
  const e = new Error(message);
  e.api = { code: 'parse_error', message: `${message} at line ${line}, column ${column}`, line, column, end_column, ...(hint ? { hint } : {}) };
  return e;
}

const REL_FN = {
  '=': (a, b) => a === b, '<>': (a, b) => a !== b, '!=': (a, b) => a !== b,
  '<': (a, b) => a < b, '<=': (a, b) => a <= b, '>': (a, b) => a > b, '>=': (a, b) => a >= b,
};

class Parser {
  constructor(toks, allowed) {
    this.toks = toks; this.i = 0; this.depth = 0; this.allowed = allowed; this.used = new Set();
  }
  peek(k = 0) { return this.toks[this.i + k]; }
  next() { return this.toks[this.i++]; }
  fail(tok, message) { throw parseError(message ?? (tok.kind === 'eof' ? 'unexpected end of input' : `unexpected \`${tok.text}\``), tok.line, tok.column, tok.end); }
  expect(kind) { const t = this.next(); if (t.kind !== kind) this.fail(t, t.kind === 'eof' ? `expected \`${kind}\`, found the end of input` : `expected \`${kind}\`, found \`${t.text}\``); return t; }
  nest(tok) { if (++this.depth > MAX_DEPTH) this.fail(tok, `nesting deeper than ${MAX_DEPTH}`); }

  // Formulas return {f: env => bool, atoms: [{strict, eq, ne, sign}]} where sign is the polarity.
  formula() {
    const t = this.peek();
    if (t.kind === 'ex' || t.kind === 'all') this.fail(t, 'a region is quantifier-free: remove `' + t.text + '`');
    return this.equiv();
  }
  equiv() {
    const a = this.implies();
    if (this.peek().kind === '<==>') {
      this.next();
      const b = this.implies();
      return { f: (e) => a.f(e) === b.f(e), atoms: [...a.atoms, ...b.atoms, ...flip(a.atoms), ...flip(b.atoms)] };
    }
    return a;
  }
  implies() {
    const a = this.disj();
    if (this.peek().kind === '==>') {
      const tok = this.next();
      this.nest(tok);
      const b = this.implies();
      this.depth--;
      return { f: (e) => !a.f(e) || b.f(e), atoms: [...flip(a.atoms), ...b.atoms] };
    }
    return a;
  }
  disj() {
    const parts = [this.conj()];
    while (this.peek().kind === 'or') { this.next(); parts.push(this.conj()); }
    if (parts.length === 1) return parts[0];
    const fs = parts.map((p) => p.f);
    return { f: (e) => fs.some((f) => f(e)), atoms: parts.flatMap((p) => p.atoms) };
  }
  conj() {
    const parts = [this.unary()];
    while (this.peek().kind === 'and') { this.next(); parts.push(this.unary()); }
    if (parts.length === 1) return parts[0];
    const fs = parts.map((p) => p.f);
    return { f: (e) => fs.every((f) => f(e)), atoms: parts.flatMap((p) => p.atoms) };
  }
  unary() {
    const t = this.peek();
    if (t.kind === 'not') {
      this.next(); this.nest(t);
      const a = this.unary();
      this.depth--;
      return { f: (e) => !a.f(e), atoms: flip(a.atoms) };
    }
    if (t.kind === 'true' || t.kind === 'false') { this.next(); const v = t.kind === 'true'; return { f: () => v, atoms: [] }; }
    if (t.kind === 'ex' || t.kind === 'all') this.fail(t, 'a region is quantifier-free: remove `' + t.text + '`');
    if (t.kind === '(' && this.groupIsFormula()) {
      this.next(); this.nest(t);
      const a = this.formula();
      this.expect(')');
      this.depth--;
      return a;
    }
    return this.atom();
  }
  /** Whether the group opening here holds a relation or connective at its own level (a formula, not a polynomial). */
  groupIsFormula() {
    let depth = 0;
    for (let k = this.i; k < this.toks.length; k++) {
      const t = this.toks[k];
      if (t.kind === '(') depth++;
      else if (t.kind === ')') { depth--; if (depth === 0) return false; }
      else if (depth === 1 && ['rel', 'and', 'or', 'not', '==>', '<==>', 'true', 'false', 'ex', 'all'].includes(t.kind)) return true;
      else if (t.kind === 'eof') return false;
    }
    return false;
  }
  atom() {
    const first = this.poly();
    const polys = [first];
    const rels = [];
    while (this.peek().kind === 'rel') { rels.push(this.next().text); polys.push(this.poly()); }
    if (rels.length === 0) {
      const t = this.peek();
      this.fail(t, t.kind === 'eof' ? 'expected a relation (such as <= or >), found the end of input' : `expected a relation (such as <= or >), found \`${t.text}\``);
    }
    const tests = rels.map((r, k) => { const a = polys[k], b = polys[k + 1], op = REL_FN[r]; return (e) => op(a(e), b(e)); });
    const atoms = rels.map((r) => ({ rel: r, sign: 1 }));
    return { f: tests.length === 1 ? tests[0] : (e) => tests.every((t) => t(e)), atoms };
  }
  // Polynomials are closures with `deg`, a bound on their total degree (exact but for
  // cancellations): the solver refuses any product or power of degree above MAX_EXPONENT.
  poly() {
    let acc = this.term();
    while (this.peek().kind === '+' || this.peek().kind === '-') {
      const op = this.next().kind;
      const a = acc, b = this.term();
      acc = op === '+' ? (e) => a(e) + b(e) : (e) => a(e) - b(e);
      acc.deg = Math.max(a.deg, b.deg);
    }
    return acc;
  }
  term() {
    const first = this.peek();
    let acc = this.signed();
    while (this.peek().kind === '*' || this.peek().kind === '/') {
      const tok = this.next();
      const a = acc;
      const start = this.peek();
      const b = this.signed();
      if (tok.kind === '*') {
        acc = (e) => a(e) * b(e);
        acc.deg = a.constant === 0 || b.constant === 0 ? 0 : a.deg + b.deg;
        this.degreeAtMost(acc.deg, first);
      } else {
        const d = b.constant;
        if (d === undefined) this.fail(start, 'division only by a non-zero constant');
        if (d === 0) this.fail(start, 'division by zero');
        acc = (e) => a(e) / d;
        acc.deg = a.deg;
      }
      if (a.constant !== undefined && b.constant !== undefined) acc.constant = acc({});
    }
    return acc;
  }
  degreeAtMost(deg, first) {
    if (deg > MAX_EXPONENT) this.fail(first, `degree ${deg} is more than the limit of ${MAX_EXPONENT}`);
  }
  signed() {
    let negate = false;
    let n = 0;
    while (this.peek().kind === '+' || this.peek().kind === '-') { if (this.next().kind === '-') negate = !negate; if (++n > MAX_DEPTH) this.fail(this.peek(), 'too many signs'); }
    const p = this.power();
    if (!negate) return p;
    const f = (e) => -p(e);
    f.deg = p.deg;
    if (p.constant !== undefined) f.constant = -p.constant;
    return f;
  }
  power() {
    const first = this.peek();
    const base = this.primary();
    if (this.peek().kind !== '^') return base;
    this.next();
    const t = this.next();
    if (t.kind !== 'num' || !/^\d+$/.test(t.text)) this.fail(t, 'the exponent must be a natural number');
    const k = Number(t.text);
    if (k > MAX_EXPONENT) this.fail(t, `exponent ${t.text} is more than the limit of ${MAX_EXPONENT}`);
    if (this.peek().kind === '^') this.fail(this.peek(), 'a second `^` is ambiguous: add parentheses');
    const f = (e) => base(e) ** k;
    f.deg = base.constant === 0 ? 0 : base.deg * k;
    this.degreeAtMost(f.deg, first);
    if (base.constant !== undefined) f.constant = base.constant ** k;
    return f;
  }
  primary() {
    const t = this.next();
    if (t.kind === 'num') { const v = t.value; const f = () => v; f.constant = v; f.deg = 0; return f; }
    if (t.kind === 'name') {
      if (!this.allowed.includes(t.text)) this.fail(t, `unknown variable \`${t.text}\` (regions use ${this.allowed.join(', ')})`);
      this.used.add(t.text);
      const name = t.text;
      const f = (e) => e[name];
      f.deg = 1;
      return f;
    }
    if (t.kind === '(') {
      this.nest(t);
      const p = this.poly();
      this.expect(')');
      this.depth--;
      return p;
    }
    this.fail(t);
  }
}

const flip = (atoms) => atoms.map((a) => ({ ...a, sign: -a.sign }));

/**
 * 'closed' when every relation reads as closed (<=, >=, = in positive position; <, >, <> under a
 * negation), 'open' when every one reads as open, otherwise 'mixed' (also for constant formulas).
 */
function closedness(atoms) {
  if (atoms.length === 0) return 'mixed';
  const closedAtom = (a) => (a.sign > 0 ? ['<=', '>=', '='].includes(a.rel) : ['<', '>', '<>', '!='].includes(a.rel));
  const openAtom = (a) => (a.sign > 0 ? ['<', '>', '<>', '!='].includes(a.rel) : ['<=', '>=', '='].includes(a.rel));
  if (atoms.every(closedAtom)) return 'closed';
  if (atoms.every(openAtom)) return 'open';
  return 'mixed';
}

/** Compiles a region formula; returns {test, closedness, variables} or {error}. */
export function compileRegion(text, variables = ['x', 'y']) {
  if (typeof text !== 'string') return { error: { code: 'invalid_input', message: 'the region is not text' } };
  const bytes = new TextEncoder().encode(text).length;
  if (bytes > MAX_REGION_BYTES) return { error: { code: 'invalid_input', message: `the region is ${bytes} bytes long, more than the limit of ${MAX_REGION_BYTES}` } };
  try {
    const toks = tokenize(text);
    const p = new Parser(toks, variables);
    const out = p.formula();
    if (p.peek().kind !== 'eof') p.fail(p.peek());
    return { test: out.f, closedness: closedness(out.atoms), variables: [...p.used] };
  } catch (e) {
    if (e.api) return { error: e.api };
    if (e instanceof RangeError) return { error: { code: 'invalid_input', message: 'the region is nested too deeply to draw' } };
    throw e;
  }
}

/**
 * Rasterises a region on a grid: `cols` x `rows` cells; cell (i, j) is sampled at its centre
 * `toWorld(i + 0.5, j + 0.5)`. Returns a Uint8Array (1 inside), row-major.
 */
export function rasterize(test, cols, rows, toWorld, extra = {}) {
  const grid = new Uint8Array(cols * rows);
  const env = { ...extra, x: 0, y: 0 };
  for (let j = 0; j < rows; j++) {
    for (let i = 0; i < cols; i++) {
      const [x, y] = toWorld(i + 0.5, j + 0.5);
      env.x = x; env.y = y;
      grid[j * cols + i] = test(env) ? 1 : 0;
    }
  }
  return grid;
}

/**
 * The boundary of a rasterised region by marching squares over the cell centres: segments
 * [u0, v0, u1, v1, parity] in centre-grid units (cell (i, j)'s centre is (i, j)), joining the
 * points between samples that differ: the midpoints, or with `crossing(i0, j0, i1, j1)` the
 * fraction (0..1) of the way from sample (i0, j0) to its neighbour (i1, j1) where the region's
 * test changes (see `crossingOf`), so that small disks are drawn round, not as octagons.
 * `parity` (i + j of the square) lets callers dash open boundaries.
 */
export function boundarySegments(grid, cols, rows, crossing = null) {
  const segs = [];
  const at = crossing ?? (() => 0.5);
  for (let j = 0; j + 1 < rows; j++) {
    for (let i = 0; i + 1 < cols; i++) {
      const a = grid[j * cols + i], b = grid[j * cols + i + 1], c = grid[(j + 1) * cols + i + 1], d = grid[(j + 1) * cols + i];
      const k = a * 8 + b * 4 + c * 2 + d;
      if (k === 0 || k === 15) continue;
      const T = [i + (a !== b ? at(i, j, i + 1, j) : 0.5), j], R = [i + 1, j + (b !== c ? at(i + 1, j, i + 1, j + 1) : 0.5)];
      const B = [i + (d !== c ? at(i, j + 1, i + 1, j + 1) : 0.5), j + 1], L = [i, j + (a !== d ? at(i, j, i, j + 1) : 0.5)];
      const put = (p, q) => segs.push([p[0], p[1], q[0], q[1], i + j]);
      switch (k) {
        case 1: case 14: put(L, B); break;
        case 2: case 13: put(B, R); break;
        case 3: case 12: put(L, R); break;
        case 4: case 11: put(T, R); break;
        case 6: case 9: put(T, B); break;
        case 7: case 8: put(L, T); break;
        case 5: put(L, T); put(B, R); break;
        case 10: put(T, R); put(L, B); break;
        default: break;
      }
    }
  }
  return segs;
}

/**
 * A `crossing` for `boundarySegments`: bisects the region's `test` between the two samples
 * (`toWorld(i + 0.5, j + 0.5)`, as `rasterize` samples) `steps` times; the fraction of the way
 * where it changes, to 1/2^steps of a cell.
 */
export function crossingOf(test, toWorld, extra = {}, steps = 8) {
  const env = { ...extra, x: 0, y: 0 };
  const inside = (u, v) => { const [x, y] = toWorld(u + 0.5, v + 0.5); env.x = x; env.y = y; return test(env); };
  return (i0, j0, i1, j1) => {
    const first = inside(i0, j0);
    let lo = 0, hi = 1;
    for (let k = 0; k < steps; k++) {
      const mid = (lo + hi) / 2;
      if (inside(i0 + (i1 - i0) * mid, j0 + (j1 - j0) * mid) === first) lo = mid; else hi = mid;
    }
    return (lo + hi) / 2;
  };
}
