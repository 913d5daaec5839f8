// node --test tests/js/ — the shared corpus of region formulas (tests/golden/regions.json): the
// page's drawing evaluator (www/js/region.js) accepts and refuses each as the solver does
// (tests/regions.rs checks the solver), at the same column.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { compileRegion } from '../../www/js/region.js';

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
