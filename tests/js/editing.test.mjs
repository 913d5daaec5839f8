// Scene editing: undo history, obstacles read back as shapes and edited exactly, free formulas
// translated by substitution, New scene, waypoint derivatives.
import test from 'node:test';
import assert from 'node:assert/strict';
import { History } from '../../www/js/history.js';
import { dragHandle, meet, parseLinear, recognizeShape, shapeFormula, shapeHandles, translateRegion, translateShape } from '../../www/js/shape-edit.js';
import { boxFormula, diskFormula, ellipseFormula, halfPlaneFormula, polygonFormula } from '../../www/js/shapes.js';
import { parseRat, rat, toText } from '../../www/js/rational.js';
import { Scene, blankProblem } from '../../www/js/scene.js';
import { compileRegion } from '../../www/js/region.js';

const P = (a, b) => [parseRat(a), parseRat(b)];

test('history: steps, coalesced keystrokes, redo dropped by a new edit, limit', () => {
  const h = new History('a', { limit: 3 });
  assert.equal(h.canUndo(), false);
  assert.equal(h.record('a'), false); // nothing changed
  h.record('b');
  h.record('bc', { key: 'k', now: 0 });
  h.record('bcd', { key: 'k', now: 500 }); // the same field within the window: one step
  assert.equal(h.undo(), 'b');
  assert.equal(h.redo(), 'bcd');
  assert.equal(h.redo(), null);
  h.undo();
  h.record('x');
  assert.equal(h.canRedo(), false);
  for (const s of ['1', '2', '3', '4']) h.record(s);
  let n = 0;
  while (h.undo() !== null) n++;
  assert.equal(n, 3);
  h.reset('z');
  assert.equal(h.canUndo() || h.canRedo(), false);
});

test('linear texts and line intersections are exact', () => {
  assert.deepEqual(parseLinear('3*x-2*y+5'), [3n, -2n, 5n]);
  assert.deepEqual(parseLinear('-x+y'), [-1n, 1n, 0n]);
  assert.equal(parseLinear('x*y'), null);
  assert.equal(parseLinear(''), null);
  assert.deepEqual(meet([1n, 0n, -1n], [0n, 2n, -1n]).map(toText), ['1', '1/2']);
  assert.equal(meet([1n, 1n, 0n], [2n, 2n, 1n]), null);
});

test('every tool shape is read back exactly from its formula (and from the README spelling)', () => {
  const cases = [
    [diskFormula(P('2', '2'), rat(1)), 'disk'],
    ['(x-2)^2 + (y-2)^2 <= 1', 'disk'],
    [diskFormula(P('0', '-1/2'), rat(3, 2), false), 'disk'],
    [boxFormula(P('-1', '0'), P('2', '3/2')), 'box'],
    [ellipseFormula(P('1', '1'), rat(2), rat(1, 2)), 'ellipse'],
    [halfPlaneFormula(P('0', '0'), P('1', '2')), 'halfplane'],
    [polygonFormula([P('0', '0'), P('2', '0'), P('1', '2')]), 'polygon'],
    [polygonFormula([P('0', '0'), P('4', '0'), P('4', '4'), P('2', '1'), P('0', '4')]), 'polygon'],
    [polygonFormula([P('0', '0'), P('4', '0'), P('4', '4'), P('2', '1'), P('0', '4')], false), 'polygon'],
  ];
  for (const [f, kind] of cases) {
    const s = recognizeShape(f);
    assert.equal(s?.kind, kind, f);
    assert.equal(shapeFormula(s).replace(/\s/g, ''), f.replace(/\s/g, ''));
  }
  for (const free of ['x^4 + y^4 <= 1', 'x^2 + y^2 <= 1 and x > 0', '(x-1)^2 + (y-1)^2 <= 1 or x > 5', 'x + y >= 0 and x*y >= 1']) assert.equal(recognizeShape(free), null, free);
  // Other axis names: a region in (u, v) is read in those.
  assert.equal(shapeFormula(recognizeShape('(u - 1)^2 + v^2 <= 4', ['u', 'v']), ['u', 'v']), '(u - 1)^2 + v^2 <= 4');
});

test('moving and resizing shapes regenerates exact formulas', () => {
  const d = recognizeShape('(x - 2)^2 + (y - 2)^2 <= 1');
  assert.equal(shapeFormula(translateShape(d, P('1/2', '-1'))), '(x - 5/2)^2 + (y - 1)^2 <= 1');
  assert.equal(shapeFormula(dragHandle(d, 'radius', P('4', '2'))), '(x - 2)^2 + (y - 2)^2 <= 4');
  assert.equal(shapeFormula(dragHandle(d, 'radius', P('2', '2'), rat(1, 4))), '(x - 2)^2 + (y - 2)^2 <= 1/16'); // at least one step
  const b = recognizeShape('4 <= x <= 5 and 0 <= y <= 1');
  assert.equal(shapeFormula(dragHandle(b, 'corner00', P('3', '-1/2'))), '3 <= x <= 5 and -1/2 <= y <= 1');
  assert.throws(() => dragHandle(b, 'corner11', P('4', '1')), RangeError);
  const e = recognizeShape('1/4*(x - 7)^2 + (y - 1)^2 <= 1/4');
  assert.equal(shapeFormula(dragHandle(e, 'rx', P('9', '1'))), '1/4*(x - 7)^2 + 4*(y - 1)^2 <= 1');
  assert.deepEqual(shapeHandles(e).map((h) => h.at), [[7, 1], [8, 1], [7, 1.5]]);
  const h = recognizeShape('y - 8 >= 0', ['x', 'y'], P('3', '3'));
  assert.deepEqual(shapeHandles(h).map((x) => x.at), [[3, 8], [5, 8]]);
  assert.equal(shapeFormula(dragHandle(h, 'q', P('5', '9'))), '-x + 2*y - 13 >= 0');
  const t = recognizeShape('y - 4 >= 0 and -2*x - y + 24 >= 0 and 2*x - y - 12 >= 0');
  assert.deepEqual(t.points.map((p) => p.map(toText).join()), ['8,4', '10,4', '9,6']);
  assert.throws(() => dragHandle(t, 'v2', P('9', '4'))); // flat: no area
});

test('a free formula is translated exactly by substituting x -> x - dx', () => {
  const vars = ['x', 'y'];
  assert.equal(translateRegion('x^4 + y^4 <= 1', vars, P('1', '-1/2')), '(x - 1)^4 + (y + 1/2)^4 <= 1');
  assert.equal(translateRegion('(x - 1)^4 + (y + 1/2)^4 <= 1', vars, P('1/2', '1/2')), '(x - 3/2)^4 + (y)^4 <= 1');
  assert.equal(translateRegion('(x - 1/3)*y + x*x < 2 and not x = 0', vars, P('1/3', '0')), '(x - 2/3)*y + (x - 1/3)*(x - 1/3) < 2 and not (x - 1/3) = 0');
  assert.equal(translateRegion('(x - 2*y)^2 <= 1', vars, P('1', '0')), '((x - 1) - 2*y)^2 <= 1');
  assert.equal(translateRegion('xy + x <= 1', ['x', 'xy'], P('1', '0')), 'xy + (x - 1) <= 1'); // names are tokens, not letters
  assert.throws(() => translateRegion('x <= ', vars, P('1', '0')));
  // Semantics: the translated region at p + d is the region at p, at sample points.
  const f = 'x^3 - 2*x*y + y^2 <= 3 or (x - 1/2)*(y + 1) > 4';
  const g = translateRegion(f, vars, P('3/4', '-2'));
  const a = compileRegion(f, vars), b = compileRegion(g, vars);
  for (let i = -4; i <= 4; i++) for (let j = -4; j <= 4; j++) assert.equal(b.test({ x: i / 2 + 0.75, y: j / 2 - 2 }), a.test({ x: i / 2, y: j / 2 }), `${i}, ${j}`);
});

test('New scene keeps the settings, start and goal only; derivatives are edited per point', () => {
  const p = { version: 1, dimension: 2, integrators: 3, velocity_bounds: [['-1', '1'], null], start: { position: ['1', '1'] }, goal: { position: ['4', '4'] },
    waypoints: [{ position: ['2', '2'] }], obstacles: [{ name: 'd', region: 'x^2 + y^2 <= 1' }], workspace: 'x >= 0', durations: [null, '3'] };
  const b = blankProblem(p);
  assert.deepEqual(b, { version: 1, dimension: 2, integrators: 3, velocity_bounds: [['-1', '1'], null], start: { position: ['0', '0'] }, goal: { position: ['4', '3'] } });
  assert.deepEqual(blankProblem({ dimension: 3, start: { position: ['0', '0', '0'] }, goal: { position: ['1', '1', '1'] } }).goal.position, ['4', '3', '0']);
  const s = new Scene(structuredClone(p));
  assert.deepEqual(s.derivativeFields().map((f) => f[1]), ['v', 'a']);
  s.setDerivative(1, 'velocity', 0, '1/2');
  assert.deepEqual(s.problem.waypoints[0].velocity, ['1/2', '0']);
  s.setDerivative(1, 'higher 0', 1, '-3');
  assert.deepEqual(s.problem.waypoints[0].higher, [['0', '-3']]);
  assert.equal(s.derivative(1, 'higher 0', 1), '-3');
  s.setDerivative(1, 'velocity', 0, '');
  s.setDerivative(1, 'higher 0', 1, '0');
  assert.equal('velocity' in s.problem.waypoints[0] || 'higher' in s.problem.waypoints[0], false); // all zero: left out again
  assert.equal(new Scene({ integrators: 1, start: { position: ['0'] }, goal: { position: ['1'] } }).derivativeFields().length, 0);
  // Under continuity a waypoint's velocity left out is free (the solver's Problem::shares): a typed 0 stays in the file.
  const c = new Scene({ integrators: 2, continuity: 'velocity', start: { position: ['0', '0'] }, waypoints: [{ position: ['1', '1'] }], goal: { position: ['2', '0'] } });
  assert.equal(c.sharedWhenEmpty(1, 'velocity'), true);
  assert.equal(c.sharedWhenEmpty(0, 'velocity'), false); // the start, the goal: never
  assert.equal(c.sharedWhenEmpty(2, 'velocity'), false);
  assert.equal(c.sharedWhenEmpty(1, 'higher 0'), false); // acceleration only under "acceleration", with 3+ integrators
  c.setDerivative(1, 'velocity', 0, '0');
  assert.deepEqual(c.problem.waypoints[0].velocity, ['0', '0']);
  c.clearDerivative(1, 'velocity');
  assert.equal('velocity' in c.problem.waypoints[0], false);
  const a3 = new Scene({ integrators: 3, continuity: 'acceleration', start: { position: ['0'] }, waypoints: [{ position: ['1'] }], goal: { position: ['2'] } });
  assert.equal(a3.sharedWhenEmpty(1, 'higher 0'), true);
  a3.setDerivative(1, 'higher 0', 0, '0');
  assert.deepEqual(a3.problem.waypoints[0].higher, [['0']]);
  a3.clearDerivative(1, 'higher 0');
  assert.equal('higher' in a3.problem.waypoints[0], false);
});
