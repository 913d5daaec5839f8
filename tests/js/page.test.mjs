// node --test tests/js/  — the page's pure modules: rationals and fractions, coordinate
// transforms, URL state, obstacle formulas (polygon included) and the region evaluator.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { add, fromNumber, parseRat, rat, snap, toDecimal, toNumber, toText } from '../../www/js/rational.js';
import { decimalOf, fractionParts, shortAlgebraic, stateAt, trajectoryCsv, trajectoryJson, trajectoryView, verdictWords } from '../../www/js/format.js';
import { fit, gridStep, makeView, pan, toScreen, toWorld, zoomAt } from '../../www/js/view.js';
import { decodeFragment, encodeFragment, parseProblemText, repeatedKey, repeatedKeyError, safeCopy } from '../../www/js/state.js';
import { boxFormula, diskFormula, ellipseFormula, halfPlaneFormula, lineThrough, linearText, polygonFormula, polygonProblem, triangulate } from '../../www/js/shapes.js';
import { boundarySegments, compileRegion, rasterize } from '../../www/js/region.js';
import { SCENES } from '../../www/js/scenes.js';

const R = (s) => parseRat(s);
const P = (...xs) => xs.map((p) => p.map(R));

test('rationals parse, normalise and print exactly', () => {
  assert.equal(toText(R('51/16')), '51/16');
  assert.equal(toText(R('0.75')), '3/4');
  assert.equal(toText(R('-6/4')), '-3/2');
  assert.equal(toText(R('4/-8')), '-1/2');
  assert.equal(toText(R(' 7 ')), '7');
  assert.equal(toText(R('1.5/2')), '3/4');
  for (const bad of ['', '1/0', 'x', '1e3', '--1', '1/2/3', '0x10', null, {}]) assert.equal(parseRat(bad), null, String(bad));
  assert.equal(toText(add(R('1/3'), R('1/6'))), '1/2');
  assert.equal(toNumber(R('51/16')), 3.1875);
  assert.equal(toText(fromNumber(0.3333, 12n)), '1/3');
  assert.equal(toText(snap(3.2, R('1/4'))), '13/4');
  assert.equal(toText(snap(-0.1, R('1/2'))), '0');
  assert.equal(toDecimal(R('1/3'), 4), '0.3333');
  assert.equal(toDecimal(R('-2/3'), 3), '-0.667');
  assert.equal(toDecimal(R('5'), 3), '5');
  assert.equal(toDecimal(R('-1/10000'), 2), '0');
  assert.throws(() => rat(1, 0), RangeError);
});

test('fractions and decimals for display', () => {
  assert.deepEqual(fractionParts('51/16'), { kind: 'fraction', sign: '', num: '51', den: '16' });
  assert.deepEqual(fractionParts('-3/2'), { kind: 'fraction', sign: '−', num: '3', den: '2' });
  assert.deepEqual(fractionParts('4'), { kind: 'integer', text: '4' });
  assert.equal(fractionParts('sqrt(6)').kind, 'algebraic');
  assert.equal(fractionParts(undefined).kind, 'algebraic');
  assert.equal(decimalOf('49/20'), '2.45');
  assert.equal(decimalOf('sqrt(6)', '2.449489742783'), '≈ 2.44949');
  assert.equal(decimalOf('root(x^2-2, (1, 2))', '~1.41421356'), '≈ 1.414214');
  assert.match(shortAlgebraic(`root(x^2 - 2, (${'1'.repeat(80)}, 2))`), /^root\(x\^2 - 2, \(…\)\)$/);
  assert.deepEqual(verdictWords({ feasible: false, reason: 'infeasible: segment 0 meets the disk' }), { verdict: 'infeasible', words: 'Segment 0 meets the disk' });
  assert.equal(verdictWords({ feasible: null, reason: 'unknown: no candidate' }).verdict, 'unknown');
  assert.equal(verdictWords({ feasible: null, reason: 'unknown: segment 0: unknown: the boundary velocities are not all zero' }).words, 'Segment 0: the boundary velocities are not all zero');
  assert.equal(verdictWords({ feasible: false, reason: 'infeasible: segment 1 ((1, 1) -> (4, 4)): the path meets "unknown: x"' }).words, 'Segment 1 ((1, 1) -> (4, 4)): the path meets "unknown: x"');
  assert.equal(verdictWords(null).verdict, 'unknown');
  assert.equal(verdictWords({ feasible: false, reason: 'infeasible: at s = root(2*x^2 - 1, (51535560800360308737/72057594037927936, 12883890200090077/18014398509481984)) of it; t = root(x^2 - 2, (1, 3/2))' }).words,
    'At s = root(2*x^2 - 1, (51535560800360308737/72057594037927936, 12883890200090077/18014398509481984)) of it; t = root(x^2 - 2, (1, 3/2))'); // numbers as the solver wrote them: explain.js rewrites them
});

test('trajectory view, sampling and exports', () => {
  // The paper's numbers, segment 0: x = 1 + 2t^3 - 3/2 t^4 on [0, 1].
  const segs = SCENES.find((s) => s.name === 'worked-example-paper-numbers').problem.trajectory.segments;
  const v = trajectoryView(segs);
  assert.equal(v.total, 3);
  assert.deepEqual(v.segments[0].vel[0], [0, 0, 6, -6]);
  assert.deepEqual(v.segments[0].acc[0], [0, 12, -18]);
  const s = stateAt(v, 1);
  assert.equal(s.segment, 0);
  assert.ok(Math.abs(s.pos[0] - 1.5) < 1e-12 && Math.abs(s.pos[1] - 0.5) < 1e-12);
  assert.equal(stateAt(v, 99).t, 3);
  const csv = trajectoryCsv(segs, ['x', 'y'], 2).trim().split('\n');
  assert.equal(csv[0], 'segment,t,x,y,vx,vy,ax,ay');
  assert.equal(csv.length, 1 + 3 + 2 + 2);
  assert.equal(csv[1], '0,0,1,1,0,0,0,0');
  const back = JSON.parse(trajectoryJson(segs));
  assert.equal(back.segments.length, 3);
  assert.deepEqual(back.segments[0].position, segs[0].position);
  assert.deepEqual(trajectoryView([{ duration: null }]).segments, [null]);
});

test('coordinate transforms round-trip; zoom keeps the point under the cursor', () => {
  const v = makeView(800, 600, 2, 3, 50);
  assert.deepEqual(toScreen(v, 2, 3), [400, 300]);
  assert.deepEqual(toScreen(v, 3, 4), [450, 250]);
  const [x, y] = toWorld(v, 123, 456);
  const [sx, sy] = toScreen(v, x, y);
  assert.ok(Math.abs(sx - 123) < 1e-9 && Math.abs(sy - 456) < 1e-9);
  const z = zoomAt(v, 100, 100, 2);
  assert.equal(z.scale, 100);
  const before = toWorld(v, 100, 100), after = toWorld(z, 100, 100);
  assert.ok(Math.abs(before[0] - after[0]) < 1e-9 && Math.abs(before[1] - after[1]) < 1e-9);
  assert.equal(zoomAt(v, 0, 0, 1e9).scale, 20000);
  const p = pan(v, 50, 0);
  assert.equal(p.cx, 1);
  const f = fit(v, [0, 0, 4, 4], 30);
  assert.equal(f.cx, 2);
  assert.equal(f.scale, (600 - 60) / 4);
  assert.equal(gridStep(50), 1);
  assert.equal(gridStep(500), 0.1);
  assert.equal(gridStep(10), 5);
});

test('URL fragment round trip, for every example scene', () => {
  for (const s of SCENES) {
    const hash = encodeFragment(s.problem, { embed: true, hide: [0], solve: true });
    assert.match(hash, /^#scene=[A-Za-z0-9_-]+&embed=1&solve=1&hide=0$/);
    const back = decodeFragment(hash);
    assert.deepEqual(back.problem, s.problem, s.name);
    assert.equal(back.embed, true);
    assert.deepEqual(back.hide, [0]);
  }
  const unicode = { version: 1, obstacles: [{ name: 'Hindernis ü → ∞ <b>', region: 'x < 1' }] };
  assert.deepEqual(decodeFragment(encodeFragment(unicode)).problem, unicode);
  assert.deepEqual(decodeFragment(''), { problem: null, embed: false, solve: false, hide: [] });
});

test('hostile fragments and files are refused or defused, never thrown', () => {
  const b64 = (t) => Buffer.from(t).toString('base64url');
  for (const hash of ['#scene=%%%', '#scene=!!', `#scene=${b64('not json')}`, `#scene=${b64('[1,2]')}`, `#scene=${b64('"str"')}`,
    `#scene=${b64('null')}`, `#scene=${Buffer.from([0xff, 0xfe]).toString('base64url')}`, `#scene=${'A'.repeat(300000)}`,
    `#scene=${b64('['.repeat(100) + ']'.repeat(100))}`]) {
    const r = decodeFragment(hash);
    assert.equal(r.problem, null, hash.slice(0, 40));
    assert.equal(typeof r.error, 'string', hash.slice(0, 40));
  }
  const deep = decodeFragment(`#scene=${b64(`{"a":${'{"a":'.repeat(60)}1${'}'.repeat(60)}}`)}`);
  assert.match(deep.error, /nested too deeply/);
  const evil = decodeFragment(`#scene=${b64('{"__proto__": {"polluted": 1}, "constructor": {"prototype": {"x": 1}}, "version": 1}')}`);
  assert.deepEqual(evil.problem, { version: 1 });
  assert.equal({}.polluted, undefined);
  assert.deepEqual(decodeFragment('#hide=1,x,-2,3&embed=0').hide, [1, 3]);
  assert.equal(parseProblemText('{"a": 1e999}').problem.a, null);
  assert.match(parseProblemText('{').error, /not JSON/);
  assert.match(parseProblemText('[]').error, /object/);
  assert.throws(() => safeCopy(Array.from({ length: 30000 }, () => 1)), RangeError);
});

test('a key repeated in any object is refused with the solver\'s words, not kept last-wins (issue 9)', () => {
  // Symptom: a file with "obstacles" twice loaded with the first list silently dropped (Figure 1
  // became feasible). Cause: JSON.parse keeps the last of repeated keys. Fix: repeatedKey refuses it.
  // The expected texts are the wasm solver's own replies to `plan` with this text as `problem`.
  const figure = '{\n  "dimension": 2,\n  "start": {"position": ["0", "0"]},\n  "goal": {"position": ["1", "1"]},\n  "obstacles": [{"region": "x^2 + y^2 < 1/100"}],\n  "obstacles": []\n}';
  assert.deepEqual(repeatedKey(figure), { path: 'obstacles', key: 'obstacles', line: 6, column: 13 });
  assert.deepEqual(repeatedKeyError(repeatedKey(figure)), {
    message: 'obstacles: appears twice in the same object (the second time at line 6, column 13)',
    hint: 'keep one "obstacles": a repeated key is refused because only the last would count',
  });
  assert.equal(repeatedKeyError(repeatedKey('{"a": {"b": 1, "b": 2}}')).message, 'a.b: appears twice in the same object (the second time at line 1, column 18)');
  // Paths through arrays; columns in UTF-8 bytes, as serde_json counts them ("é" is two).
  assert.equal(repeatedKeyError(repeatedKey('{"é": 1, "waypoints": [{"x": 1}, {"position": 1,   "position": 2}]}')).message,
    'waypoints[1].position: appears twice in the same object (the second time at line 1, column 62)');
  assert.deepEqual(repeatedKey('[1, "x", [2, {"k": 1}], {"a": 1, "a": 2}]'), { path: '[3].a', key: 'a', line: 1, column: 36 });
  assert.deepEqual(repeatedKey('{\n\t"a":1,\r\n  "a" : 2}'), { path: 'a', key: 'a', line: 3, column: 6 });
  assert.deepEqual(repeatedKey('{"a": 1, "a"\n  : 2}'), { path: 'a', key: 'a', line: 2, column: 2 });
  // Keys compare decoded; braces, quotes and colons inside strings are not structure.
  assert.deepEqual(repeatedKey('{"a": 1, "\\u0061": 2}'), { path: 'a', key: 'a', line: 1, column: 17 });
  for (const ok of ['{}', '{"a": {"a": {"a": 1}}, "b": [{"a": 1}, {"a": 2}]}', '{"s": "{\\"s\\": 1, \\"s\\": 2}", "t": "a\\\\", "u": true, "v": null, "w": -1.5e-3}',
    JSON.stringify({ obstacles: [{ name: 'x, "y": {', region: 'x < 1' }], name: 'obstacles' })]) {
    assert.equal(repeatedKey(ok), null, ok);
  }
  assert.match(parseProblemText(figure).error, /^obstacles: appears twice in the same object \(the second time at line 6, column 13\) \(hint: keep one "obstacles"/);
  const link = decodeFragment(`#scene=${Buffer.from(figure).toString('base64url')}`);
  assert.equal(link.problem, null);
  assert.match(link.error, /^the link's scene: obstacles: appears twice/);
});

test('obstacle tools write exact formulas', () => {
  assert.equal(diskFormula(P(['2', '2'])[0], R('1')), '(x - 2)^2 + (y - 2)^2 <= 1');
  assert.equal(diskFormula(P(['0', '-1/2'])[0], R('3/2'), false), 'x^2 + (y + 1/2)^2 < 9/4');
  assert.equal(boxFormula(P(['3', '1'])[0], P(['1', '2'])[0]), '1 <= x <= 3 and 1 <= y <= 2');
  assert.equal(ellipseFormula(P(['1', '0'])[0], R('2'), R('1/2')), '1/4*(x - 1)^2 + 4*y^2 <= 1');
  assert.deepEqual(lineThrough(...P(['0', '0'], ['1', '1'])), [-1n, 1n, 0n]);
  assert.equal(linearText([-1n, 1n, 0n]), '-x + y');
  assert.equal(halfPlaneFormula(...P(['0', '1/2'], ['2', '1/2'])), 'y - 1/2 >= 0'.replace('y - 1/2', '2*y - 1'));
  assert.throws(() => diskFormula(P(['0', '0'])[0], R('0')), RangeError);
  assert.throws(() => boxFormula(P(['0', '0'])[0], P(['0', '1'])[0]), RangeError);
});

test('polygons: simple-polygon checks and the formula agrees with point-in-polygon', () => {
  assert.match(polygonProblem(P(['0', '0'], ['1', '0'])), /at least 3/);
  assert.match(polygonProblem(P(['0', '0'], ['2', '2'], ['2', '0'], ['0', '2'])), /cross/);
  assert.match(polygonProblem(P(['0', '0'], ['1', '0'], ['0', '0'], ['0', '1'])), /same point/);
  assert.match(polygonProblem(P(['0', '0'], ['1', '0'], ['2', '0'])), /area|overlap/);
  assert.equal(polygonFormula(P(['0', '0'], ['2', '0'], ['0', '2'])), 'y >= 0 and -x - y + 2 >= 0 and x >= 0');
  // An L shape (non-convex), clockwise on purpose.
  const L = P(['0', '0'], ['0', '3'], ['1', '3'], ['1', '1'], ['3', '1'], ['3', '0']);
  assert.equal(triangulate(L.slice().reverse()).length, 4);
  const inL = (x, y) => x >= 0 && y >= 0 && x <= 3 && y <= 3 && (x <= 1 || y <= 1);
  const onEdge = (x, y) => inL(x, y) && (x === 0 || y === 0 || x === 3 || y === 3 || (x === 1 && y >= 1) || (y === 1 && x >= 1));
  for (const closed of [true, false]) {
    const c = compileRegion(polygonFormula(L, closed));
    assert.equal(c.error, undefined);
    for (let i = -2; i <= 14; i++) {
      for (let j = -2; j <= 14; j++) {
        const x = i / 4, y = j / 4;
        const want = closed ? inL(x, y) : inL(x, y) && !onEdge(x, y);
        assert.equal(c.test({ x, y }), want, `${closed ? 'closed' : 'open'} at (${x}, ${y})`);
      }
    }
  }
});

test('region evaluator: values, closedness, errors with columns', () => {
  const d = compileRegion('(x-2)^2 + (y-2)^2 <= 1');
  assert.equal(d.closedness, 'closed');
  assert.equal(d.test({ x: 2, y: 3 }), true);
  assert.equal(d.test({ x: 3, y: 3 }), false);
  const o = compileRegion('(x-1)^2 + (y-1)^2 < 1');
  assert.equal(o.closedness, 'open');
  assert.equal(o.test({ x: 1, y: 0 }), false);
  assert.equal(compileRegion('not (x < 0)').closedness, 'closed');
  assert.equal(compileRegion('x < 0 or y >= 1').closedness, 'mixed');
  assert.equal(compileRegion('0 <= x <= 1 and -x^2 = -1/4 or x >= 0.75').test({ x: 0.5, y: 0 }), true);
  assert.equal(compileRegion('-x^2 >= -1').test({ x: 0.5 }), true); // -x^2 is -(x^2)
  assert.equal(compileRegion('x >= 0 ==> y >= 0').test({ x: 1, y: -1 }), false);
  assert.equal(compileRegion('(x >= 0) <==> (y >= 0)').test({ x: -1, y: -1 }), true);
  assert.equal(compileRegion('(x + 1)^2 / 4 <= 1').test({ x: 0.9, y: 0 }), true);
  assert.equal(compileRegion('z >= 0', ['x', 'y', 'z']).test({ x: 0, y: 0, z: 1 }), true);
  const cases = [
    ['x +* 1 > 0', 4, 5, /unexpected `\*`/],
    ['x > 0 and', 10, 11, /end of input/],
    ['w > 0', 1, 2, /unknown variable `w`/],
    ['x / y > 0', 5, 6, /constant/],
    ['x^2^3 > 0', 4, 5, /second/],
    ['ex x: x > 0', 1, 3, /quantifier-free/],
    ['x > 0 $', 7, 8, /unexpected character/],
    ['x + 1', 6, 7, /expected a relation/],
  ];
  for (const [src, col, end, re] of cases) {
    const { error } = compileRegion(src);
    assert.ok(error, src);
    assert.equal(error.column, col, `${src}: column`);
    assert.equal(error.end_column, end, `${src}: end`);
    assert.match(error.message, re, src);
  }
  assert.equal(compileRegion('x > 0 and\n  y ?').error.line, 2);
  assert.ok(compileRegion('('.repeat(500) + 'x' + ')'.repeat(500) + ' > 0').error);
  assert.ok(compileRegion(42).error);
});

test('rasterize and boundary segments', () => {
  const { test: t } = compileRegion('x >= 2');
  const g = rasterize(t, 4, 2, (i, j) => [i, j]);
  assert.deepEqual([...g], [0, 0, 1, 1, 0, 0, 1, 1]);
  const segs = boundarySegments(g, 4, 2);
  assert.deepEqual(segs.map((s) => s.slice(0, 4)), [[1.5, 0, 1.5, 1]]);
  const disk = compileRegion('x^2 + y^2 <= 4').test;
  const g2 = rasterize(disk, 9, 9, (i, j) => [i - 4.5, j - 4.5]);
  const s2 = boundarySegments(g2, 9, 9);
  // A closed loop: every segment end is shared by exactly two segments.
  const ends = new Map();
  for (const [a, b, c, d] of s2) for (const k of [`${a},${b}`, `${c},${d}`]) ends.set(k, (ends.get(k) ?? 0) + 1);
  assert.ok(s2.length >= 8 && [...ends.values()].every((n) => n === 2));
});

test('QE console: the new request fields are sent only to a build that takes them', async () => {
  const { decideWith, qeDetails, DEFAULT_EXTRAS } = await import('../../www/js/qe.js');
  const unknown = { apiError: { code: 'invalid_input', message: 'unknown field `method`, expected `formula` or `budget`', field: 'method' } };
  const sent = [];
  const old = async (req) => { sent.push(req); if ('method' in req) throw unknown; return { result: 'true' }; };
  const state = { extras: null };
  let out = await decideWith(old, 'ex x: x > 0', { ...DEFAULT_EXTRAS }, state);
  assert.equal(out.reply.result, 'true');
  assert.equal(out.note, null);
  assert.equal(state.extras, false);
  assert.deepEqual(sent, [{ formula: 'ex x: x > 0', method: 'auto', answer: false, generic: false }, { formula: 'ex x: x > 0' }]);
  out = await decideWith(old, 'ex x: x > 0', { method: 'vs', answer: true, generic: false }, state);
  assert.equal(sent.length, 3, 'a known-old build gets one request');
  assert.match(out.note, /does not take method/);
  const fresh = { extras: null };
  const calls = [];
  out = await decideWith(async (req) => { calls.push(req); return { result: 'x > 0', answers: [] }; }, 'ex y: x < y', { method: 'vs', answer: true, generic: true }, fresh);
  assert.equal(fresh.extras, true);
  assert.deepEqual(calls, [{ formula: 'ex y: x < y', method: 'vs', answer: true, generic: true }]);
  // Other errors are not retried.
  await assert.rejects(decideWith(async () => { throw { apiError: { code: 'parse_error', message: 'unexpected' } }; }, 'x +', DEFAULT_EXTRAS, { extras: null }), (e) => e.apiError.code === 'parse_error');
  assert.deepEqual(qeDetails({ result: 'a > 0', witness: null, answers: [{ guard: 'a > 0', values: [{ variable: 'x', value: 'root(x^2 - a, 2)' }] }],
    assumptions: ['a <> 0'], point: [{ variable: 'x', exact: '1/2', approx: '0.5' }], method: 'vs', steps: 12 }),
  ['answer when a > 0: x = root(x^2 - a, 2)', 'assuming a <> 0', 'point: x = 1/2 (≈ 0.5)', 'method: vs', '12 steps']);
  assert.deepEqual(qeDetails({ result: 'false', witness: { kind: 'counterexample', variable: 't', exact: '1/2', approx: '0.5' }, method: 'one-variable', steps: 3, point: null }),
    ['counterexample: t = 1/2 (≈ 0.5)', 'method: one-variable', '3 steps']);
  assert.deepEqual(qeDetails(null), []);
});

test('QE console: the "at values" field becomes the request\'s `at` map, and the reply\'s `at` is shown', async () => {
  const { parseAtValues, qeDetails } = await import('../../www/js/qe.js');
  assert.deepEqual(parseAtValues(''), { at: null });
  assert.deepEqual(parseAtValues('  '), { at: null });
  assert.deepEqual(parseAtValues('a = 1, b = 2'), { at: { a: '1', b: '2' } });
  assert.deepEqual(parseAtValues('a=1 b=-2/3'), { at: { a: '1', b: '-2/3' } });
  assert.deepEqual(parseAtValues('a = 0.5; c2 = 7'), { at: { a: '0.5', c2: '7' } });
  assert.deepEqual(parseAtValues('b = 1 / 3'), { at: { b: '1/3' } });
  assert.match(parseAtValues('a = x').error, /^a: "x" is not a number \(one optional sign/);
  assert.match(parseAtValues('= 2').error, /"= 2" is not of the form name = number/);
  // The API's number grammar (api::parse_at_value, issue 9): one optional sign, no bare `.5`.
  assert.deepEqual(parseAtValues('a = +3, b = -0.25, c = -3/4, d = 1.5/2'), { at: { a: '+3', b: '-0.25', c: '-3/4', d: '1.5/2' } });
  for (const bad of ['.5', '--1', '+-1', '1.', '1/', '/2', '1e3', '0x10', '- 1', '1/-2']) {
    assert.match(parseAtValues(`a = ${bad}`).error ?? '', /^a: ".*" is not a number/, bad);
  }
  assert.match(parseAtValues('a = 1/0').error, /^a: "1\/0": fraction with zero denominator$/);
  assert.match(parseAtValues('a = 1/0.00').error, /zero denominator/);
  assert.match(parseAtValues('a = 1,, b = 2').error, /item 2 is empty/);
  assert.match(parseAtValues('a = 1,').error, /item 2 is empty/);
  assert.match(parseAtValues('a = 1, a = 2').error, /a is given twice/);
  assert.match(parseAtValues('__proto__ = 1, = 2').error, /"= 2"/);
  const keys = parseAtValues('constructor = 1').at;
  assert.deepEqual(Object.keys(keys), ['constructor']);
  assert.deepEqual(qeDetails({ result: 'a <> 0', at: { truth: true, point: [{ variable: 'x', exact: '-2', approx: '-2' }], method: 'virtual substitution' } }),
    ['at the given values: true, witness x = -2 (virtual substitution)']);
  assert.deepEqual(qeDetails({ result: 'a > 0', at: { truth: false, point: null, method: '' } }), ['at the given values: false']);
  assert.deepEqual(qeDetails({ result: 'a > 0', at: { truth: false, point: null, method: '' } }, { a: '-1', b: '2/3' }), ['at a = -1, b = 2/3: false']);
});

test('settings fields: an entry the page cannot use is named in words, never dropped silently', async () => {
  const { parseBound, parseBudget, parseDurations } = await import('../../www/js/settings.js');
  assert.deepEqual(parseDurations('3, 5/2, , 4', 4), { durations: ['3', '5/2', null, '4'], problems: [] });
  assert.deepEqual(parseDurations('', 2), { durations: [null, null], problems: [] });
  const bad = parseDurations('3, abc', 3);
  assert.deepEqual(bad.durations, ['3', null, null]);
  assert.match(bad.problems[0], /segment 1: "abc" is not an exact number.*left free/);
  assert.match(parseDurations('1, 2, 3', 2).problems[0], /1 duration more than the 2 segments: ignored/);
  assert.deepEqual(parseBudget(''), { budget: null });
  assert.deepEqual(parseBudget(' 200 '), { budget: 200 });
  assert.deepEqual(parseBudget('50_000'), { budget: 50000 });
  for (const b of ['abc', '0', '-5', '1.5', '1e3', '99999999999999999999']) assert.match(parseBudget(b).problem, /not a positive whole number of steps; the default is used/, b);
  assert.deepEqual(parseBound('', ' ', 'v'), { bound: null });
  assert.deepEqual(parseBound('-1/2', '0.75', 'v'), { bound: ['-1/2', '3/4'] });
  const half = parseBound('1', '', 'velocity bounds on x');
  assert.equal(half.bound, null);
  assert.match(half.problem, /^velocity bounds on x: the upper bound is missing; give both/);
  assert.deepEqual([half.badLo, half.badHi], [false, true]);
  assert.match(parseBound('x', '2', 'a').problem, /lower "x" is not an exact number/);
});

test('"Add a formula" puts its starter disk clear of the start, waypoints and goal', async () => {
  const { freeSpot } = await import('../../www/js/shapes.js');
  const T = (q) => q.map(toText);
  // Nothing near: the grid point nearest the view's centre.
  assert.deepEqual(T(freeSpot([[5, 5]], [1.1, 0.9], 3 / 4)), ['1', '1']);
  // The worked example's start (1, 1) sits at the centre: the nearest clear grid point instead.
  const pts = [[1, 1], [1.5, 0.5], [19 / 12, 2], [1.5, 4]];
  const c = T(freeSpot(pts, [1, 1], 3 / 4)).map((t) => toNumber(R(t)));
  assert.ok(pts.every(([x, y]) => Math.hypot(x - c[0], y - c[1]) >= 3 / 4), `too close: ${c}`);
  assert.ok(Math.hypot(c[0] - 1, c[1] - 1) <= 1.5, `too far from the centre: ${c}`);
  // Unreadable positions are ignored; with no room at all, the centre.
  assert.deepEqual(T(freeSpot([[NaN, NaN]], [0, 0], 1)), ['0', '0']);
  assert.deepEqual(T(freeSpot([[0, 0]], [0, 0], 100, undefined, 2)), ['0', '0']);
});

test('fixed durations keep one entry per segment when points are added, removed or reordered', async () => {
  const { durationsAfterEdit, durationsText } = await import('../../www/js/settings.js');
  const d = ['5', '5', '6'];
  assert.deepEqual(durationsAfterEdit(d, { split: 2 }), ['5', '5', null, null]);
  assert.deepEqual(durationsAfterEdit(d, { split: 0 }), [null, null, '5', '6']);
  assert.deepEqual(durationsAfterEdit(d, { merge: 1 }), ['5', null]);
  assert.deepEqual(durationsAfterEdit(d, { free: [-1, 0, 1] }), [null, null, '6']);
  assert.deepEqual(d, ['5', '5', '6'], 'the input is not changed');
  assert.equal(durationsAfterEdit(undefined, { split: 0 }), undefined);
  assert.equal(durationsText(['3', null, '5/2']), '3, , 5/2');
});
