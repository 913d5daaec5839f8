// Parameters as sliders (www/js/params.js): what can be bound, exact reads and writes, ranges.
import test from 'node:test';
import assert from 'node:assert/strict';
import { bindables, formulaLiterals, readParam, sliderRange, sliderValue, writeParam } from '../../www/js/params.js';
import { parseRat, rat, toText } from '../../www/js/rational.js';

const scene = () => ({ version: 1, dimension: 2, start: { position: ['1', '1'] }, goal: { position: ['4', '4'] }, waypoints: [{ position: ['51/16', '3/4'] }],
  velocity_bounds: [['-2', '2'], null], obstacles: [{ name: 'disk', region: '(x-2)^2 + (y-2)^2 <= 1' }, { name: 'box', region: '4 <= x <= 5 and 0 <= y <= 1' },
    { name: 'blob', region: 'x^4 + (y - 1/2)^4 <= 3/4*x + 2' }, { name: 'odd disk', region: 'x^2 + y^2 <= 2' }] });

test('the parameters a scene offers: coordinates, bounds, shape parameters, numbers of free formulas', () => {
  const labels = bindables(scene(), ['x', 'y']).map((b) => b.label);
  assert.deepEqual(labels.slice(0, 8), ['start x', 'start y', 'waypoint 1 x', 'waypoint 1 y', 'goal x', 'goal y', 'velocity lower bound on x', 'velocity upper bound on x']);
  assert.ok(labels.includes('obstacle 1 "disk" radius') && labels.includes('obstacle 2 "box" top'));
  assert.deepEqual(labels.filter((l) => l.startsWith('obstacle 3')), ['obstacle 3 "blob": number 1 (1/2)', 'obstacle 3 "blob": number 2 (3/4)', 'obstacle 3 "blob": number 3 (2)']);
  // A disk whose radius is not rational (sqrt(2)) offers its centre only.
  assert.deepEqual(labels.filter((l) => l.startsWith('obstacle 4')), ['obstacle 4 "odd disk" centre x', 'obstacle 4 "odd disk" centre y']);
  assert.deepEqual(formulaLiterals('x^2 + (1/2)*y <= 3 and x/2/3 > 0').map((l) => l.text), ['1/2', '3', '2', '3', '0']); // exponents out; x/2/3 is two numbers
});

test('reads and writes are exact, and formulas are made again', () => {
  const p = scene();
  const d = (label) => bindables(p, ['x', 'y']).find((b) => b.label === label).desc;
  assert.equal(toText(readParam(p, d('waypoint 1 x'))), '51/16');
  writeParam(p, d('waypoint 1 x'), parseRat('13/4'));
  assert.deepEqual(p.waypoints[0].position, ['13/4', '3/4']);
  writeParam(p, d('velocity upper bound on x'), rat(3));
  assert.deepEqual(p.velocity_bounds, [['-2', '3'], null]);
  writeParam(p, d('obstacle 1 "disk" radius'), parseRat('5/4'));
  assert.equal(p.obstacles[0].region, '(x - 2)^2 + (y - 2)^2 <= 25/16');
  writeParam(p, d('obstacle 2 "box" top'), parseRat('3/2'));
  assert.equal(p.obstacles[1].region, '4 <= x <= 5 and 0 <= y <= 3/2');
  assert.throws(() => writeParam(p, d('obstacle 2 "box" top'), rat(0)), RangeError); // no area
  const lit = d('obstacle 3 "blob": number 2 (3/4)');
  writeParam(p, lit, parseRat('5/4'));
  assert.equal(p.obstacles[2].region, 'x^4 + (y - 1/2)^4 <= (5/4)*x + 2');
  assert.equal(toText(readParam(p, lit)), '5/4');
  writeParam(p, lit, rat(2));
  assert.equal(p.obstacles[2].region, 'x^4 + (y - 1/2)^4 <= 2*x + 2');
  // The formula edited into another shape: the shape's parameter is gone, not guessed.
  p.obstacles[0].region = 'x^4 <= 1';
  assert.equal(readParam(p, d('obstacle 2 "box" top')) !== null, true);
  assert.equal(readParam(p, { kind: 'shape', obstacle: 0, param: 'r' }), null);
});

test('slider ranges sit on the snap grid around the value; positive parameters start at one step', () => {
  const step = rat(1, 4);
  const r = sliderRange(rat(1), step, 'r');
  assert.deepEqual([toText(r.min), toText(r.max), r.steps, r.at], ['1/4', '3', 11, 3]);
  assert.equal(toText(sliderValue(r, step, r.at + 1)), '5/4');
  const c = sliderRange(parseRat('51/16'), step, 'point');
  assert.deepEqual([toText(c.min), toText(c.max), c.steps], ['0', '13/2', 26]);
  assert.equal(toText(sliderValue(c, step, c.at)), '13/4'); // the nearest grid value; the scene keeps 51/16 until the slider moves
});
