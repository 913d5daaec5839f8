// node --test tests/js/ — the shared corpus of region formulas (tests/golden/regions.json): the
// page's drawing evaluator (www/js/region.js) accepts and refuses each as the solver does
// (tests/regions.rs checks the solver), at the same column.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { boundarySegments, compileRegion, crossingOf, rasterize } from '../../www/js/region.js';

const corpus = JSON.parse(readFileSync(new URL('../golden/regions.json', import.meta.url), 'utf8'));
const region = (c) => c.region ?? c.parts.map(([text, times]) => text.repeat(times)).join('');

test('the page reads the shared region corpus as the solver does', () => {
  assert.deepEqual(corpus.variables, ['x', 'y']);
  assert.ok(corpus.cases.length >= 60);
  const wrong = [];
  for (const c of corpus.cases) {
    const text = region(c);
    const got = compileRegion(text, corpus.variables);
    const shown = JSON.stringify(text.slice(0, 40));
    if (!got.error && !c.ok) wrong.push(`${shown}: accepted, the corpus says refused`);
    else if (got.error && c.ok) wrong.push(`${shown}: refused (${got.error.message.slice(0, 120)}), the corpus says accepted`);
    else if (got.error && c.column !== undefined && got.error.column !== c.column) wrong.push(`${shown}: refused at column ${got.error.column} (${got.error.message.slice(0, 120)}), the corpus says ${c.column}`);
  }
  assert.deepEqual(wrong, []);
});

// Outlines follow the region between samples: small disks were drawn as octagons.
test('a small disk outline lies on its circle (to 1/100 of a cell), not on an octagon', () => {
  // Radius 2.3 cells: sample (i, j) is at (i - 4, j - 4).
  const disk = compileRegion('x^2 + y^2 <= 5.29').test;
  const toW = (u, v) => [u - 4.5, v - 4.5];
  const g = rasterize(disk, 9, 9, toW);
  const off = (segs) => Math.max(...segs.flatMap(([a, b, c, d]) => [[a, b], [c, d]]).map(([u, v]) => Math.abs(Math.hypot(u - 4, v - 4) - 2.3)));
  const mid = boundarySegments(g, 9, 9);
  const fine = boundarySegments(g, 9, 9, crossingOf(disk, toW));
  assert.ok(off(mid) > 0.1, `midpoints are off by ${off(mid)}`);
  assert.ok(off(fine) < 0.01, `crossings are off by ${off(fine)}`);
  // Still one closed loop: every end is shared by exactly two segments.
  const ends = new Map();
  for (const [a, b, c, d] of fine) for (const k of [`${a},${b}`, `${c},${d}`]) ends.set(k, (ends.get(k) ?? 0) + 1);
  assert.equal(fine.length, mid.length);
  assert.ok([...ends.values()].every((n) => n === 2));
});
