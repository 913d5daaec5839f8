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
