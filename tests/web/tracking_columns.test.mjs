// The tracking chart's columns, worked by hand: the distance from the plan in force at each step
// (row n − from of its path) and from the reference; none past a plan's end or without plans.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { RunLog } from '../../web/src/core/state.js';
import { referenceColumn, trackingColumns } from '../../web/src/charts/tracking_columns.js';

const frame = (n, x, y, xDes, yDes) => ({ steps: [{ n, t: n * 0.01, z: [x, 0, y, 0, 0, 0], u: [0, 0], z_des: [xDes, 0, yDes, 0, 0, 0] }] });

test('each step\'s distance from the plan in force and from the reference', () => {
  const log = new RunLog();
  [frame(0, 0, 0, 0, 0), frame(1, 3, 4, 0, 0), frame(2, 1, 1, 1, 2)].forEach((f) => log.add(f));
  // One plan from step 0 (two rows), one from step 2.
  const plans = { 0: { from: 0, z: [[0, 0, 0, 0, 0, 0], [3, 0, 0, 0, 0, 0]] }, 2: { from: 2, z: [[1, 0, 1, 0, 0, 0]] } };
  const planAt = (n) => plans[n >= 2 ? 2 : 0];
  const [plan, ref] = trackingColumns(log, 0, planAt);
  assert.deepEqual(plan, [0, 4, 0]);
  assert.deepEqual(ref, [0, 5, 1]);
  assert.deepEqual(trackingColumns(log, 1, planAt), [[4, 0], [5, 1]], 'from index i0 on');
});

test('no plan, or a step past the plan\'s end, is a gap; a saved run has the reference only', () => {
  const log = new RunLog();
  [frame(0, 0, 0, 0, 0), frame(1, 0, 2, 0, 0)].forEach((f) => log.add(f));
  const short = { from: 0, z: [[0, 0, 0, 0, 0, 0]] };
  assert.deepEqual(trackingColumns(log, 0, () => short)[0], [0, null]);
  assert.deepEqual(trackingColumns(log, 0, null)[0], [null, null]);
  assert.deepEqual(referenceColumn(log), [0, 2]);
});
