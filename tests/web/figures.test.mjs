// The table's figures (web/src/pins/figures.js): the server's row renamed, and how many steps of
// a live log it scores (up to the last step held, never past N, whatever frames were dropped).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { figuresOf, stepsToScore } from '../../web/src/pins/figures.js';
import { RunLog } from '../../web/src/core/state.js';

function logOfSteps(ns) {
  const log = new RunLog();
  log.add({ steps: ns.map((n) => ({ n, t: n / 100, z: [0, 0, 0, 0, 0, 0], u: [1, 1], z_des: [0, 0, 0, 0, 0, 0] })) });
  return log;
}

test('a log scores its steps up to the last one it holds, at most step N', () => {
  assert.equal(stepsToScore(logOfSteps([]), 100), 0);
  assert.equal(stepsToScore(logOfSteps([0, 1, 2]), 100), 3);
  assert.equal(stepsToScore(logOfSteps([0, 1, 7, 8]), 100), 9); // dropped frames: the server has them all
  assert.equal(stepsToScore(logOfSteps([98, 99, 100, 101, 102]), 100), 101); // held past N: not scored
});

test("the server's row is renamed field by field, and no row is no figures", () => {
  const row = { cost: 12.5, max_position_error: 0.3, rms_position_error: 0.1, max_abs_u: 4.2, saturated_steps: 7, settle_time: null };
  assert.deepEqual(figuresOf(row, 301), {
    steps: 301, cost: 12.5, maxPositionError: 0.3, rmsPositionError: 0.1, maxAbsU: 4.2, saturatedSteps: 7, settleTime: null,
  });
  assert.equal(figuresOf(null, 0), null);
});
