// The solver charts' series: de-duplication sequences (PATCHes and MPC windows) and a restarting
// iLQR worked by hand.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { MAX_REPLANS, addIteration, addSolve, costOfPlan, emptyCost, emptySolves } from '../../web/src/live/history.js';
import { deepFreeze } from './freeze.mjs';

const plan = (revision, cost, solveMs, iterations = 3) => deepFreeze({ revision, solver: { cost, solve_ms: solveMs, iterations } });

test('one re-plan point per solve (worked by hand)', () => {
  const steps = [
    // [plan, points after it: [n], [ms], [iterations]]
    [plan(0, 10, 5), [[1], [5], [3]]], // the first plan
    [plan(0, 10, 5.5), [[1], [5.5], [3]]], // resent for the same revision (reconnect): its time is replaced
    [plan(1, 10, 5.5), [[1], [5.5], [3]]], // a speed-only PATCH re-announces the same solve: no point
    [plan(2, 8, 7), [[1, 2], [5.5, 7], [3, 3]]], // a new solve
    [plan(3, 8, 7, 4), [[1, 2, 3], [5.5, 7, 7], [3, 3, 4]]], // same cost and time but other iterations: a new solve
    [plan(1, 9, 6), [[1, 2, 3], [5.5, 7, 7], [3, 3, 4]]], // an older revision arriving late: no point
  ];
  let solves = emptySolves(0);
  let previous = null;
  steps.forEach(([p, [n, ms, iterations]], i) => {
    solves = deepFreeze(addSolve(solves, p, previous));
    previous = p;
    assert.deepEqual([solves.n, solves.ms, solves.iterations], [n, ms, iterations], `after plan ${i}`);
    assert.equal(solves.version, i + 1, 'every plan bumps the version, so the chart redraws');
  });
});

test('MPC: every re-plan of one revision is a point, a resent window is not, and the oldest fall off', () => {
  const mpcPlan = (startStep, ms, iterations) => deepFreeze({ revision: 2, start_step: startStep, solver: { cost: startStep, solve_ms: ms, iterations } });
  let solves = emptySolves(0);
  let previous = null;
  for (const p of [mpcPlan(0, 4, 3), mpcPlan(5, 2, 1), mpcPlan(5, 2, 1), mpcPlan(10, 3, 2)]) {
    solves = addSolve(solves, p, previous);
    previous = p;
  }
  assert.deepEqual([solves.n, solves.ms, solves.iterations], [[1, 2, 3], [4, 2, 3], [3, 1, 2]]);
  for (let k = 3; k <= MAX_REPLANS + 10; k++) {
    const p = mpcPlan(5 * k, 1, 1);
    solves = addSolve(solves, p, previous);
    previous = p;
  }
  assert.equal(solves.n.length, MAX_REPLANS);
  assert.equal(solves.n.at(-1), MAX_REPLANS + 11, 'the count goes on past the cut');
  assert.equal(solves.n[0], 12);
});

test('a plan\'s cost history becomes the cost chart under its revision', () => {
  const withHistory = { revision: 4, solver: { cost_history: [9, 4, 2.5] } };
  assert.deepEqual(costOfPlan(emptyCost(2), withHistory), { version: 3, revision: 4, iterations: [0, 1, 2], costs: [9, 4, 2.5] });
  assert.deepEqual(costOfPlan(emptyCost(0), { revision: 1, solver: {} }), { version: 1, revision: 1, iterations: [], costs: [] });
});

test('live iterations grow the cost chart; a new revision or a restarted count starts it over', () => {
  const events = [
    [{ revision: 1, iteration: 0, cost: 50 }, [0], [50]],
    [{ revision: 1, iteration: 1, cost: 20 }, [0, 1], [50, 20]],
    [{ revision: 1, iteration: 1, cost: 45 }, [1], [45]], // the count did not advance: another solve of the same revision
    [{ revision: 1, iteration: 0, cost: 47 }, [0], [47]], // nor here
    [{ revision: 1, iteration: 1, cost: 21 }, [0, 1], [47, 21]],
    [{ revision: 2, iteration: 2, cost: 30 }, [2], [30]], // another revision's solve
  ];
  let cost = emptyCost(0);
  events.forEach(([ev, iterations, costs], i) => {
    cost = deepFreeze(addIteration(cost, ev));
    assert.deepEqual(cost, { version: i + 1, revision: ev.revision, iterations, costs });
  });
});
