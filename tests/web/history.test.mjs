// The solver charts' series: a de-duplication sequence and a restarting iLQR worked by hand.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { addIteration, addSolve, costOfPlan, emptyCost, emptySolves } from '../../web/src/history.js';
import { deepFreeze } from './freeze.mjs';

const plan = (revision, cost, solveMs, iterations = 3) => deepFreeze({ revision, solver: { cost, solve_ms: solveMs, iterations } });

test('one solve-time point per revision (worked by hand)', () => {
  const steps = [
    // [plan, points after it]
    [plan(0, 10, 5), [[0], [5]]], // the first plan
    [plan(0, 10, 5.5), [[0], [5.5]]], // resent for the same revision (reconnect): its time is replaced
    [plan(1, 10, 5.5), [[0], [5.5]]], // a speed-only PATCH re-announces the same solve: no point
    [plan(2, 8, 7), [[0, 2], [5.5, 7]]], // a new solve
    [plan(3, 8, 7, 4), [[0, 2, 3], [5.5, 7, 7]]], // same cost and time but other iterations: a new solve
    [plan(1, 9, 6), [[0, 2, 3], [5.5, 7, 7]]], // an older revision arriving late: no point
  ];
  let solves = emptySolves(0);
  let previous = null;
  steps.forEach(([p, [revisions, ms]], i) => {
    solves = deepFreeze(addSolve(solves, p, previous));
    previous = p;
    assert.deepEqual([solves.revisions, solves.ms], [revisions, ms], `after plan ${i}`);
    assert.equal(solves.version, i + 1, 'every plan bumps the version, so the chart redraws');
  });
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
