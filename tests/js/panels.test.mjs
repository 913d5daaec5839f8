// node --test tests/js/ — the words and values the page's panels show (www/js/ui/*.js), without
// a DOM: the canvas tools, the editor, the settings, the results, files and sharing, the QE
// console and the DOM helpers' pure parts.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { parseRat } from '../../www/js/rational.js';
import { compileRegion } from '../../www/js/region.js';
import { decodeFragment } from '../../www/js/state.js';
import { SCENES } from '../../www/js/scenes.js';
import { TOOLS, shapeRegion, toolAfter, toolHint } from '../../www/js/ui/canvas.js';
import { MAX_ROWS, coordinateProblem, pointsHint, regionKind } from '../../www/js/ui/editor.js';
import { readBoundFields } from '../../www/js/ui/settings-panel.js';
import { canvasOf, errorWords, issueLines, parsePos, resultSegments, segmentRows, timeLabel, verifyWords } from '../../www/js/ui/results.js';
import { badLinkReason, problemFileText, shareUrl } from '../../www/js/ui/files.js';
import { isAtError, qeErrorWords, qeSummary } from '../../www/js/ui/console.js';
import { attributeName, sourceErrorParts } from '../../www/js/ui/dom.js';

const Q = (a, b) => [parseRat(a), parseRat(b)];

test('canvas tools: hints, arrow-key order, and the exact formulas of drawn shapes', () => {
  assert.deepEqual(TOOLS.map((t) => t[0]), ['select', 'waypoint', 'disk', 'box', 'ellipse', 'halfplane', 'polygon']);
  assert.equal(toolAfter('select', -1), 'polygon');
  assert.equal(toolAfter('polygon', 1), 'select');
  assert.equal(toolAfter('disk', 1), 'box');
  assert.match(toolHint('disk'), /without a mouse: "Add a formula"/);
  assert.doesNotMatch(toolHint('select'), /without a mouse/);
  const step = parseRat('1/4');
  // A radius of hypot(1, 0.3) ≈ 1.04 rounds to 4 snap steps of 1/4: radius 1.
  assert.equal(shapeRegion('disk', { a: Q('2', '2'), b: Q('3', '2.3') }, { closed: true, step }), '(x - 2)^2 + (y - 2)^2 <= 1');
  // A tiny drag still gives one snap step.
  assert.equal(shapeRegion('disk', { a: Q('0', '0'), b: Q('0', '0.01') }, { closed: false, step }), 'x^2 + y^2 < 1/16');
  assert.equal(compileRegion(shapeRegion('box', { a: Q('1', '1'), b: Q('0', '2') }, { closed: true, step })).test({ x: 0.5, y: 1.5 }), true);
  const ell = compileRegion(shapeRegion('ellipse', { a: Q('0', '0'), b: Q('-2', '1') }, { closed: true, step }));
  assert.equal(ell.test({ x: 1.9, y: 0 }), true);
  assert.equal(ell.test({ x: 0, y: 1.1 }), false);
  assert.throws(() => shapeRegion('halfplane', { a: Q('1', '1'), b: Q('1', '1') }, { closed: true, step }));
  assert.throws(() => shapeRegion('star', {}, { closed: true, step }), /no tool star/);
});

test('editor: a coordinate that cannot be used is named in words; how a region reads', () => {
  assert.equal(coordinateProblem('waypoint 1 y', ' 1e5 ', '3'), 'waypoint 1 y: "1e5" is not an exact number (write 3, 0.75 or 19/12); the last valid value 3 is used');
  assert.equal(regionKind(compileRegion('x^2 + y^2 <= 1')), 'closed (solid)');
  assert.equal(regionKind(compileRegion('x^2 + y^2 < 1')), 'open (dashed)');
  assert.equal(regionKind(compileRegion('x < 1 and y <= 1')), 'mixed');
  assert.equal(regionKind(compileRegion('x <')), 'error');
  assert.equal(MAX_ROWS, 150);
});

test('settings: bound fields per axis, half a bound names the problem and applies nothing', () => {
  const names = ['x', 'y'];
  assert.deepEqual(readBoundFields('velocity_bounds', names, [['-1', '1'], ['', '']]), { bounds: [['-1', '1'], null], invalid: [[false, false], [false, false]], problem: null });
  assert.deepEqual(readBoundFields('velocity_bounds', names, [['', ''], ['', '']]).bounds, null);
  const half = readBoundFields('acceleration_bounds', names, [['-1', '1'], ['0.5', '']]);
  assert.equal(half.bounds, null);
  assert.deepEqual(half.invalid, [[false, false], [false, true]]);
  assert.match(half.problem, /^acceleration bounds on y: the upper bound is missing/);
  assert.deepEqual(readBoundFields('acceleration_bounds', ['x'], [['1/2', '3/4']]).bounds, [['1/2', '3/4']]);
});

test('results: error banners, verify verdicts, canvas colours, table rows and issue lines', () => {
  const cancelled = errorWords({ code: 'cancelled', message: 'cancelled' });
  assert.equal(cancelled.kind, 'unknown');
  assert.match(cancelled.reason, /^You stopped this solve/);
  const budget = errorWords({ code: 'budget_exceeded', message: 'work budget exceeded in stage planning', stage: 'planning' });
  assert.deepEqual([budget.kind, budget.word], ['error', 'budget exceeded']);
  assert.match(budget.hint, /raise the work budget under Settings \(empty: the default 50000000 steps\)/);
  assert.equal(errorWords({ code: 'invalid_input', message: 'goal: bad', hint: 'fix it' }).hint, 'fix it');
  assert.equal(errorWords({ code: 'parse_error', message: 'x' }).word, 'parse error');

  const verifyScene = SCENES.find((s) => s.name === 'worked-example-paper-numbers').problem;
  const reply = { ok: false, patterns: ['+-', '++', '--'], violations: [
    { segment: 0, time: { exact: '1/2', approx: '0.5' }, position: ['5/4', '3/4'], constraint: 'acceleration_bounds[0]', message: 'segment 0: acceleration on axis x leaves [-1, 1]', worst: { exact: '12' } },
    { segment: 0, constraint: 'pattern', message: 'wrong label' }] };
  assert.deepEqual(verifyWords(reply), { kind: 'infeasible', word: '2 violations', reason: "The trajectory breaks the problem's conditions. First: segment 0: acceleration on axis x leaves [-1, 1]" });
  assert.equal(verifyWords({ ok: true }).word, 'certified');
  const shown = canvasOf('verify', reply, verifyScene);
  assert.deepEqual(shown.decisions, ['infeasible', 'feasible', 'feasible']);
  assert.deepEqual(shown.marks, [[1.25, 0.75]]);
  const result = { op: 'verify', reply, problem: verifyScene };
  assert.equal(resultSegments(result), verifyScene.trajectory.segments);
  const rows = segmentRows(result, ['x', 'y'], [{ position: ['1', '1'] }, { position: ['3/2', '1/2'] }, { position: ['19/12', '2'] }, { position: ['3/2', '4'] }]);
  assert.equal(rows.length, 3);
  assert.equal(rows[0].path, '(1, 1) → (3/2, 1/2)');
  assert.equal(rows[0].decision, 'violations');
  assert.equal(rows[1].decision, 'checks hold');
  assert.equal(rows[0].pattern, '+- (actual +-)');
  assert.equal(rows[0].coefficients.split('\n')[0], 'position x: [1, 0, 0, 2, -3/2]');
  assert.deepEqual(issueLines(result), ['acceleration_bounds[0]: segment 1: acceleration on axis x leaves [-1, 1] — at t ≈ 0.5 — worst 12', 'pattern: wrong label']);

  const planned = { feasible: false, segments: [{ decision: 'infeasible', duration: '3', from: ['1', '1'], to: ['4', '4'], min_duration: { exact: 'sqrt(6)', approx: '2.449' }, parameter_set: { formula: 'false', exact: true } }],
    infeasibility: { segment: 0, constraint: 'obstacles[0] "disk"', message: 'meets the disk', first_contact: { time: { exact: '1', approx: '1' }, position: ['2', '1'] } }, why_no_duration_fixes_it: 'the path is the same' };
  const c = canvasOf('plan', planned, {});
  assert.deepEqual([c.decisions, c.contact], [['infeasible'], [2, 1]]);
  const prow = segmentRows({ op: 'plan', reply: planned }, ['x', 'y'], [])[0];
  assert.deepEqual([prow.path, prow.decision, prow.minimal], ['(1, 1) → (4, 4)', 'infeasible', ['sqrt(6)', '2.449']]);
  assert.deepEqual(issueLines({ op: 'plan', reply: planned }), ['obstacle 1 "disk": meets the disk — at t ≈ 1', 'the path is the same']);
  assert.equal(timeLabel(1.234, [1, 0.5], ['x', 'y']), 't ≈ 1.23 · x ≈ 1.00, y ≈ 0.50');
  assert.deepEqual(parsePos(['7']), [7, 0]);
  assert.equal(parsePos([]), null);
});

test('files and sharing: the share link round-trips the scene and the hidden obstacles', () => {
  const p = SCENES.find((s) => s.name === 'figure3-waypoint').problem;
  const url = shareUrl('http://host/www/index.html#scene=old', p, new Set([0]));
  assert.match(url, /^http:\/\/host\/www\/index\.html#scene=[A-Za-z0-9_-]+&hide=0$/);
  const back = decodeFragment(url.slice(url.indexOf('#')));
  assert.deepEqual([back.problem, back.hide], [p, [0]]);
  assert.deepEqual(JSON.parse(problemFileText(p)), p);
  assert.match(badLinkReason('the link does not hold a readable scene', true), /worked example is loaded instead, not solved yet/);
  assert.match(badLinkReason('x', false), /^x\. The scene on the page is unchanged\.$/);
});

test('QE console: error heads and hints; at errors go to the at field', () => {
  assert.equal(qeErrorWords({ code: 'unsupported', message: 'quantifier elimination needs CAD: ...' }).head, 'needs CAD (not in this release)');
  assert.equal(qeErrorWords({ code: 'unsupported', message: 'other' }).head, 'not decided by this release');
  assert.equal(qeErrorWords({ code: 'budget_exceeded', message: 'm' }).hint, "hint: raise the work budget under Settings (empty: qe's default 5000000 steps)");
  assert.equal(qeErrorWords({ code: 'parse_error', message: 'm', hint: 'write *' }).hint, 'hint: write *');
  assert.equal(qeErrorWords({ code: 'parse_error', message: 'm' }).hint, null);
  assert.ok(isAtError({ field: 'at' }) && isAtError({ field: 'at.a' }));
  assert.ok(!isAtError({ field: 'atom' }) && !isAtError({}) && !isAtError(null));
});

test('QE console: with parametric_error the instance\'s answer is the headline and the parametric failure is beside it', () => {
  // The wasm solver's reply to {formula: 'all x: x^4 + p*x^2 + q*x + r >= 0', at: {p: '0', q: '0', r: '-1'}}.
  const reply = {
    result: 'unsupported', truth: null, witness: null, answers: [], assumptions: [], point: null,
    method: 'the formula with parameters was not eliminated (see parametric_error); the instance at the given values was decided',
    at: { truth: false, point: [{ variable: 'x', exact: '0', approx: '0' }], method: 'one-variable decision (exact real root isolation and sign evaluation)' },
    parametric_error: {
      code: 'unsupported', message: 'unsupported: quantifier elimination needs CAD: `x` has degree 4 in `x^4 + p*x^2 + q*x + r < 0` (every variable left to eliminate, x, has degree above 2 even after degree reduction), virtual substitution handles degree at most 2, and CAD is not in this release (method auto will hand such formulas to CAD once it lands)',
      line: null, column: null, end_column: null, field: null, hint: 'give values to some parameters, or reformulate so that `x` occurs with degree at most 2', stage: null,
    },
    steps: 636,
  };
  const at = { p: '0', q: '0', r: '-1' };
  const s = qeSummary(reply, at);
  assert.equal(s.headline, 'false at p = 0, q = 0, r = -1');
  assert.equal(s.truth, false);
  assert.equal(s.copy, 'false');
  assert.equal(s.parametric.head, 'the formula with parameters: needs CAD (not in this release)');
  assert.equal(s.parametric.text, reply.parametric_error.message);
  assert.equal(s.parametric.hint, 'hint: give values to some parameters, or reformulate so that `x` occurs with degree at most 2');
  const budget = qeSummary({ ...reply, at: { ...reply.at, truth: true }, parametric_error: { code: 'budget_exceeded', message: 'work budget of 5000000 steps ran out', stage: 'virtual substitution' } });
  assert.equal(budget.headline, 'true at the given values');
  assert.equal(budget.parametric.head, 'the formula with parameters: budget exceeded');
  assert.match(budget.parametric.hint, /raise the work budget/);
  // Without parametric_error: the result is the headline, as before.
  assert.deepEqual(qeSummary({ result: 'a <> 0', truth: null, at: { truth: true, point: null, method: 'm' }, parametric_error: null }),
    { headline: 'a <> 0', truth: null, copy: 'a <> 0', parametric: null });
  assert.deepEqual(qeSummary({ result: 'true', truth: true }), { headline: 'true', truth: true, copy: 'true', parametric: null });
});

test('DOM helpers: attribute names and the marked part of a source line', () => {
  assert.equal(attributeName('ariaLabel'), 'aria-label');
  assert.equal(attributeName('dataSolverInvalid'), 'data-solver-invalid');
  const e = { code: 'parse_error', message: 'unexpected `*` at line 2, column 3', line: 2, column: 3, end_column: 5 };
  assert.deepEqual(sourceErrorParts('x > 0 and\nx **2 > 1', e).mark, { before: 'x ', marked: '**', after: '2 > 1' });
  // Columns count code points; a column past the end marks a space.
  assert.deepEqual(sourceErrorParts('é < ', { code: 'parse_error', message: 'm', column: 5 }).mark, { before: 'é < ', marked: ' ', after: '' });
  assert.equal(sourceErrorParts('x', { code: 'invalid_input', message: 'no column' }).mark, null);
});

test('the points list says what its derivative fields mean (boundary velocities)', () => {
  assert.equal(pointsHint([]), '');
  assert.match(pointsHint(['v']), /^Under each point: v the velocity the robot has there, per axis \(exact numbers; empty is 0, so a point left empty is passed at rest\)\. A non-zero velocity/);
  assert.match(pointsHint(['v', 'a', 'j']), /v the velocity, a the acceleration, j the jerk the robot has there/);
  // Acceleration continuity with two integrators: no acceleration field, the input is shared.
  assert.match(pointsHint(['v'], 'acceleration'), /With 2 integrators the acceleration is the input, not a field here: at every waypoint it is shared/);
  assert.doesNotMatch(pointsHint(['v', 'a'], 'acceleration'), /With 2 integrators/);
  assert.doesNotMatch(pointsHint(['v'], 'velocity'), /With 2 integrators/);
  assert.equal(coordinateProblem('goal velocity x', 'fast', '3'), 'goal velocity x: "fast" is not an exact number (write 3, 0.75 or 19/12); the last valid value 3 is used');
});
