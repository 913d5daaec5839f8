// The solver's explanations in a student's notation (www/js/explain.js): the exact tables first.
import test from 'node:test';
import assert from 'node:assert/strict';
import { parameterConditions, parseUnivariate, quadraticRoot, radicalText, squarePart, studentMessage, studentNumber, studentText } from '../../www/js/explain.js';
import { parseRat, rat, toText } from '../../www/js/rational.js';
import { issueLines } from '../../www/js/ui/results.js';

test('square parts and radicals', () => {
  assert.deepEqual(squarePart(0n), [1n, 0n]);
  assert.deepEqual(squarePart(1n), [1n, 1n]);
  assert.deepEqual(squarePart(48n), [4n, 3n]);
  assert.deepEqual(squarePart(105n), [1n, 105n]);
  assert.equal(radicalText(rat(0), rat(1, 2), 2n), 'sqrt(2)/2');
  assert.equal(radicalText(rat(3, 2), rat(-1, 2), 7n), '(3 - sqrt(7))/2');
  assert.equal(radicalText(rat(1), rat(-1), 2n), '1 - sqrt(2)');
  assert.equal(radicalText(rat(1), rat(2), 1n), '3'); // sqrt(1) is rational
  assert.equal(radicalText(rat(5), rat(0), 3n), '5');
});

test('the numbers the solver writes become radicals when they are quadratic', () => {
  const table = [['sqrt(6)', 'sqrt(6)'], ['sqrt(24)', '2*sqrt(6)'], ['sqrt(8)/2', 'sqrt(2)'], ['sqrt(105/4)', 'sqrt(105)/2'], ['sqrt(48)', '4*sqrt(3)'],
    ['3*sqrt(2)', '3*sqrt(2)'], ['sqrt(0)', '0'], ['sqrt(9/4)', '3/2'], ['root(x^2 - 6, (2, 3))', 'sqrt(6)'], ['root(x^2 - 6, (-3, -2))', '-sqrt(6)'],
    ['root(2*x^2 - 6*x + 1, (0, 1))', '(3 - sqrt(7))/2'], ['root(2*x^2 - 6*x + 1, (2, 3))', '(3 + sqrt(7))/2'], ['root(-x^2 + 2, (1, 2))', 'sqrt(2)'],
    ['root(x^2 - 4, (1, 3))', '2'], ['root(3*x - 1, (0, 1))', '1/3'], ['root(162*x^8 - 1, (0, 1))', 'root(162*x^8 - 1, (0, 1))'], ['7/2', '7/2'], ['abc', 'abc']];
  for (const [a, b] of table) assert.equal(studentNumber(a), b, a);
  // Which root: decided exactly even when the interval is tight around it.
  assert.equal(quadraticRoot([rat(-2), rat(0), rat(1)], parseRat('141421356/100000000'), parseRat('141421357/100000000')), 'sqrt(2)');
  assert.equal(quadraticRoot([rat(-2), rat(0), rat(1)], rat(2), rat(3)), null);
  assert.deepEqual(parseUnivariate('162*x^8 - 432*x^7 + 1').map(toText).filter((c) => c !== '0'), ['1', '-432', '162']);
  assert.deepEqual(parseUnivariate('-x^2 + x').map(toText), ['0', '1', '-1']);
  assert.equal(parseUnivariate('x*y'), null);
});

test('messages: numbered as the editor numbers, the root in s with its interval, one time base, formulas folded', () => {
  const m = 'segment 0 ((1, 1) -> (4, 4)): it meets obstacle "disk" ((x-2)^2 + (y-2)^2 <= 1) first at the fraction s = t/T = root(6*x^4 - 8*x^3 + 1, (99671400570960709014515085155187/162259276829213363391578010288128, 24917850142740177253628771288797/40564819207303340847894502572032)) of the segment, position (~1.292893218813, ~1.292893218813)';
  assert.equal(studentText(m), 'segment 1 ((1, 1) -> (4, 4)): it meets obstacle "disk" ((x-2)^2 + (y-2)^2 <= 1) first at the fraction s = t/T = the root of 6*s^4 - 8*s^3 + 1 = 0 with s in (0.614272431867, 0.614272431868), s ≈ 0.614272 of the segment, position ≈ (1.2929, 1.2929)');
  assert.equal(studentText('the fixed duration 1 is below the minimal duration sqrt(48)'), 'the fixed duration 1 is below the minimal duration 4*sqrt(3) ≈ 6.9282');
  assert.equal(studentText('T = root(x^2 - 8, (2, 3))'), 'T = 2*sqrt(2) ≈ 2.82843');
  assert.equal(studentText('from t = root(18*x^2 - 12*x + 1, (0, 1/5)) (~0.097631); on segment 0'), 'from t = (2 - sqrt(2))/6 ≈ 0.0976311; on segment 1'); // one decimal
  assert.equal(studentText('trajectory.segments[2].pattern: segment 2 is labelled'), 'trajectory.segment 3\'s pattern: segment 3 is labelled');
  assert.equal(studentText('obstacles[2] "wall" and waypoints[0].position and waypoint 3'), 'obstacle 3 "wall" and waypoint 1\'s position and waypoint 4');
  const long = studentMessage('goal.position: (4, 0) lies inside obstacle 0 "L wall" ((-x + 4 >= 0 and 3*x - 2*y - 4 >= 0) or (y + 1 >= 0 and -2*x - y + 6 >= 0)) (hint: move it)');
  assert.deepEqual(long, [{ text: 'goal.position: (4, 0) lies inside obstacle 1 "L wall" ' }, { formula: '(-x + 4 >= 0 and 3*x - 2*y - 4 >= 0) or (y + 1 >= 0 and -2*x - y + 6 >= 0)' }, { text: ' (hint: move it)' }]);
  assert.deepEqual(studentMessage(''), []);
});

test('parameter sets: each condition once, only the strongest bound on each power of T', () => {
  assert.deepEqual(parameterConditions('(T^2 - 2 >= 0 and T^2 - 6 >= 0 and T^2 - 6 >= 0 and T^2 - 2 >= 0)'), ['T^2 >= 6']);
  assert.deepEqual(parameterConditions('(T > 0 and a0 = 0 and b0 = 0) and (T - 32/9 >= 0 and 1/2*T - 16/9 >= 0 and T^2 - 8 >= 0 and T^2 - 24 >= 0)'), ['T > 0', 'a0 = 0', 'b0 = 0', 'T >= 32/9', 'T^2 >= 24']);
  assert.deepEqual(parameterConditions('T^2 - 3 >= 0 and T^2 - 3 > 0'), ['T^2 > 3']); // equal ends: the strict one
  assert.deepEqual(parameterConditions('false'), ['false']);
  assert.deepEqual(parameterConditions('T > 0 or a0 = 0'), ['T > 0 or a0 = 0']); // not a conjunction: whole
  assert.deepEqual(parameterConditions('T > 0 and (x - 1)^2 >= 0'), ['T > 0 and (x - 1)^2 >= 0']); // parentheses inside an atom: whole
});

test('issue lines keep one time base: no whole-motion time beside a message that names its own', () => {
  const reply = { violations: [{ constraint: 'velocity_bounds[0]', segment: 1, message: 'segment 1: velocity on axis x leaves [-1, 1] from t = 1/2 (~0.5)', time: { approx: '0.5' }, global_time: { approx: '3.5' } },
    { constraint: 'pattern', segment: 0, message: 'wrong label', global_time: { approx: '1.25' } }] };
  assert.deepEqual(issueLines({ op: 'verify', reply }), ['velocity_bounds[0]: segment 2: velocity on axis x leaves [-1, 1] from t = 1/2 (≈ 0.5)', 'pattern: wrong label — at t ≈ 1.25']);
});

test('the chosen member\'s failure points at the panel, not at the reply\'s field', () => {
  assert.equal(studentText('other members of the family may be feasible: see parameter_region'), 'other members of the family may be feasible: see the parameter region panel');
});
