// The page's built-in scenes are the CLI's example files, unchanged.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { SCENES } from '../../www/js/scenes.js';
import { describePlan, describeVerify } from '../../www/js/protocol.js';

test('every page scene equals its examples/scenes file', () => {
  for (const s of SCENES) {
    const file = JSON.parse(readFileSync(new URL(`../../examples/scenes/${s.name}.json`, import.meta.url), 'utf8'));
    assert.deepEqual(s.problem, file, s.name);
  }
});

test('describePlan names the verdict and each segment', () => {
  const d = describePlan({ feasible: false, reason: 'infeasible: segment 0 ...', total_duration: null,
    segments: [{ index: 0, from: ['1', '1'], to: ['4', '4'], decision: 'infeasible', pattern: '++', duration: '1',
      min_duration: { exact: '0', approx: '0' } }] });
  assert.equal(d.headline, 'infeasible');
  assert.match(d.details[1], /segment 0: \(1, 1\) → \(4, 4\), infeasible, pattern \+\+/);
  assert.equal(describePlan({ feasible: null, reason: 'unknown', segments: [] }).headline, 'unknown');
});

test('describeVerify lists violations with their worst values', () => {
  const d = describeVerify({ ok: false, violations: [{ constraint: 'acceleration_bounds[1]', message: 'm', worst: { exact: '24' } }],
    patterns: ['+-'], checks: [1, 2] });
  assert.equal(d.headline, '1 violation(s)');
  assert.equal(d.details[0], 'acceleration_bounds[1]: m (worst 24)');
});

test('the examples menu has every scene of examples/scenes (the README says so)', async () => {
  const { readdirSync } = await import('node:fs');
  const files = readdirSync(new URL('../../examples/scenes/', import.meta.url)).filter((f) => f.endsWith('.json')).map((f) => f.slice(0, -5)).sort();
  assert.deepEqual(SCENES.map((s) => s.name).sort(), files);
});
