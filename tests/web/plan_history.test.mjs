// The plans a replay of the live run shows (web/src/plan_history.js), on hand-made plan events.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { MAX_PLANS, PlanHistory } from '../../web/src/replay/plan_history.js';

const plan = (revision, start_step) => ({ revision, start_step, z: [[revision, 0, start_step, 0, 0, 0]] });

test('each step shows the plan that began last at or before it', () => {
  const h = new PlanHistory();
  h.add(plan(0, 0));
  h.add(plan(1, 250));
  h.add(plan(2, 400));
  assert.equal(h.at(0).revision, 0);
  assert.equal(h.at(249).revision, 0);
  assert.equal(h.at(250).revision, 1);
  assert.equal(h.at(399).revision, 1);
  assert.equal(h.at(10_000).revision, 2);
});

test('a plan supersedes kept ones that would have begun at or after its start', () => {
  const h = new PlanHistory();
  h.add(plan(0, 0));
  h.add(plan(1, 600)); // made ahead of its step
  h.add(plan(2, 550)); // a newer edit before step 600: revision 1 never flew
  assert.deepEqual(h.entries.map((e) => e.revision), [0, 2]);
  assert.equal(h.at(700).revision, 2);
  h.add(plan(3, 550)); // the same start: replaces
  assert.deepEqual(h.entries.map((e) => [e.revision, e.from]), [[0, 0], [3, 550]]);
});

test('before the first kept plan there is none; a plan without a path is not kept', () => {
  const h = new PlanHistory();
  assert.equal(h.at(5), null);
  h.add(plan(0, 100));
  assert.equal(h.at(99), null);
  h.add({ revision: 1, start_step: 200, z: [] }); // a hold LQR's plan: nothing to draw
  assert.equal(h.at(300).revision, 0);
});

test('a restart keeps only the newest plan, flying from step 0', () => {
  const h = new PlanHistory();
  h.add(plan(0, 0));
  h.add(plan(1, 300));
  h.restart();
  assert.deepEqual(h.entries.map((e) => [e.revision, e.from]), [[1, 0]]);
  assert.equal(h.at(0).revision, 1);
  new PlanHistory().restart(); // nothing kept: nothing to do
});

test('MPC windows: only the newest MAX_PLANS are kept', () => {
  const h = new PlanHistory();
  for (let n = 0; n < MAX_PLANS + 50; n++) h.add(plan(0, n));
  assert.equal(h.entries.length, MAX_PLANS);
  assert.equal(h.at(49), null, 'the oldest windows fell off');
  assert.equal(h.at(50).from, 50);
  assert.equal(h.at(MAX_PLANS + 49).from, MAX_PLANS + 49);
});
