// node --test tests/js/ — the plots' time ticks and bound labels (www/js/ui/plot.js): the time
// axis showed only 0 and the end, and the bound lines carried no values.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { boundLabels, fmt, timeTicks } from '../../www/js/ui/plot.js';

test('the time axis has labelled ticks at 1-2-5 steps, not only 0 and the end', () => {
  assert.deepEqual(timeTicks(3, 600), [0, 0.5, 1, 1.5, 2, 2.5]);
  const worked = Math.sqrt(105 / 4) + Math.sqrt(39);
  assert.deepEqual(timeTicks(worked, 600), [0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10]);
  // None crowds the end label: the last tick is 60 px or more before it.
  for (const [total, w] of [[3, 600], [worked, 600], [0.37, 250], [1234, 900]]) {
    const ticks = timeTicks(total, w);
    assert.ok(ticks.length >= 2 && ticks[0] === 0, `${total}`);
    assert.ok((total - ticks.at(-1)) * (w / total) >= 60, `${total}: ${ticks}`);
    for (let k = 1; k < ticks.length; k++) assert.ok((ticks[k] - ticks[k - 1]) * (w / total) >= 50);
  }
  // The tangent scene (t = 4.9 on a 340 px plot): the tick 4 sat on the end label "t = 4.9".
  assert.deepEqual(timeTicks(4.9, 340), [0, 1, 2, 3]);
  assert.deepEqual(timeTicks(0, 600), []);
  assert.deepEqual(timeTicks(NaN, 600), []);
});

test('bound lines carry their values, exact as the problem wrote them', () => {
  assert.deepEqual(boundLabels([[-1, 1], null, [-0.5, 0.5]], [['-1', '1'], null, ['-1/2', '1/2']], ['x', 'y', 'z']), [
    { axis: 0, value: -1, upper: false, text: 'x ≥ -1' }, { axis: 0, value: 1, upper: true, text: 'x ≤ 1' },
    { axis: 2, value: -0.5, upper: false, text: 'z ≥ -1/2' }, { axis: 2, value: 0.5, upper: true, text: 'z ≤ 1/2' }]);
  assert.deepEqual(boundLabels([[0, 2 / 3]], null, ['x']).map((l) => l.text), ['x ≥ 0', 'x ≤ 0.667']);
  assert.deepEqual(boundLabels(null, null, ['x']), []);
  assert.equal(fmt(1e-5), '1.00e-5');
});

import { exactAndDecimal, exactStateAt, hoverTime, trajectoryView } from '../../www/js/format.js';
import { readoutText } from '../../www/js/ui/results.js';
import { timeAtPixel } from '../../www/js/ui/plot.js';
import { parseRat, toText } from '../../www/js/rational.js';

test('the exact state at a rational time: the segment, its local time, x, v, a as rationals', () => {
  const segs = [{ duration: '2', position: [['1', '0', '1/2']] }, { duration: '1/2', position: [['3', '2', '-1']] }];
  const s = exactStateAt(segs, parseRat('9/4'));
  assert.deepEqual([s.segment, toText(s.local), toText(s.pos[0]), toText(s.vel[0]), toText(s.acc[0])], [1, '1/4', '55/16', '3/2', '-2']);
  assert.equal(exactStateAt(segs, parseRat('2')).segment, 0); // a boundary belongs to the segment it ends
  assert.equal(toText(exactStateAt(segs, parseRat('9')).local), '1/2'); // clamped
  assert.equal(exactStateAt([{ duration: 'sqrt(6)', position: [['1']] }], parseRat('1')), null);
  assert.equal(exactStateAt([{ duration: '1', position: [['root(x^2 - 2, (1, 2))']] }], parseRat('1')), null);
});

test('hover times are exact decimals about a pixel apart; values are shown exact with decimals', () => {
  assert.equal(toText(hoverTime(3.4789, 11.6, 400)), '87/25');
  assert.equal(toText(hoverTime(-1, 5, 400)), '0');
  assert.equal(toText(hoverTime(0.123456, 0.5, 1000)), '247/2000'); // 0.1235: 2000 px per unit, four decimals
  assert.equal(exactAndDecimal(parseRat('55/16')), '55/16 = 3.4375');
  assert.equal(exactAndDecimal(parseRat('1/3')), '1/3 ≈ 0.3333');
  assert.equal(exactAndDecimal(parseRat('-2')), '-2');
  assert.equal(timeAtPixel(46, 556, 10), 0);
  assert.equal(timeAtPixel(546, 556, 10), 10);
  assert.equal(timeAtPixel(9999, 556, 10), 10);
});

test('the read-out names the segment from 1 and gives x, v, a per axis; decimals only when not rational', () => {
  const segs = [{ duration: '2', position: [['1', '0', '1/2'], ['0']] }];
  assert.equal(readoutText(segs, trajectoryView(segs), parseRat('1'), ['x', 'y']), 't = 1 (segment 1, local time 1) · x = 3/2 = 1.5, y = 0 · vx = 1, vy = 0 · ax = 1, ay = 0');
  const alg = [{ duration: '2', position: [['root(x^2 - 2, (1, 2))', '1']] }];
  assert.match(readoutText(alg, { segments: [{ index: 0, t0: 0, T: 2, pos: [[1.414, 1]], vel: [[1]], acc: [[0]] }], total: 2 }, parseRat('1'), ['x']), /^t ≈ 1 \(segment 1; not all numbers are rational: decimals only\) · x ≈ 2\.414/);
});
