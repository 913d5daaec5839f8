// node --test tests/js/ — when the scene is solved (www/js/solve.js), with a fake solver client.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { SolveQueue } from '../../www/js/solve.js';

/** A client whose requests wait until the test answers them. */
function fakeClient() {
  const calls = [];
  return {
    calls,
    request(op, request) {
      return new Promise((resolve, reject) => calls.push({ op, request, resolve, reject }));
    },
  };
}
const tick = () => new Promise((r) => setImmediate(r));

function queue(client, log) {
  let n = 0;
  return new SolveQueue({
    client,
    build: (kind) => ({ op: kind === 'live' ? 'replan' : 'plan', request: { n: ++n } }),
    onStart: (kind) => log.push(`start ${kind}`),
    onStop: () => log.push('stop'),
    onDone: ({ op, reply }) => log.push(`done ${op} ${reply}`),
    onFail: (e) => log.push(`fail ${e.message}`),
    onSettled: (seq) => log.push(`settled ${seq}`),
    now: () => 0,
  });
}

test('nothing is solved before the solver is ready and the page has started; one solve is owed', () => {
  const c = fakeClient(), log = [];
  const q = queue(c, log);
  q.request('full');
  q.setReady(true);
  assert.equal(c.calls.length, 0);
  q.start();
  assert.equal(c.calls.length, 1);
  assert.deepEqual(log, ['start full']);
  const q2 = queue(fakeClient(), []);
  q2.start();
  q2.forget();
  q2.setReady(true);
  assert.equal(q2.busy(), false);
});

test('requests made during a solve wait; the latest wins and a full solve outranks a live one', async () => {
  const c = fakeClient(), log = [];
  const q = queue(c, log);
  q.setReady(true); q.start();
  q.request('live'); q.request('full'); q.request('live');
  assert.equal(c.calls.length, 1);
  c.calls[0].resolve({ result: 'A', ms: 1 });
  await tick();
  // The queued solve starts before the answer is drawn, so the worker computes meanwhile.
  assert.deepEqual(log, ['start full', 'stop', 'start full', 'done plan A', 'settled 1']);
  assert.equal(c.calls.length, 2);
  c.calls[1].reject(new Error('boom'));
  await tick();
  assert.deepEqual(log.slice(5), ['stop', 'fail boom', 'settled 2']);
  assert.equal(q.busy(), false);
});

test('live solves ask for replan; a dropped queue does not run', async () => {
  const c = fakeClient(), log = [];
  const q = queue(c, log);
  q.setReady(true); q.start();
  c.calls[0].resolve({ result: 'A', ms: 1 });
  await tick();
  q.request('live');
  assert.equal(c.calls[1].op, 'replan');
  q.request('live');
  q.dropQueued();
  c.calls[1].resolve({ result: 'B', ms: 1 });
  await tick();
  assert.equal(c.calls.length, 2);
  assert.equal(q.busy(), false);
});
