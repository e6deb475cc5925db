// The camera box for the scenarios' own geometry (from `quadlab scenarios`), worked by hand.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { specBounds } from '../../web/src/scene/bounds.js';

const zero = [0, 0, 0, 0, 0, 0];
const at = (x, y) => [x, 0, y, 0, 0, 0];
// Every reference carries a radius (`quadlab scenarios`); only a circle's counts.
const spec = ({ start = zero, reference = { type: 'setpoint', target: zero, radius: 1 }, schedule } = {}) => ({
  initial_state: start, reference, controller: schedule ? { schedule } : {},
});

test('hover: everything is at the origin', () => {
  assert.deepEqual(specBounds(spec()), [0, 0, 0, 0]);
});

test('circle: started at (1, 0) on the 1 m circle around the origin', () => {
  assert.deepEqual(specBounds(spec({ start: at(1, 0), reference: { type: 'circle', radius: 1, target: zero } })), [-1, -1, 1, 1]);
});

test('flip: segment targets (0, 0), (1.5, 3), (3, 0); and a schedule that is not symmetric in x and y', () => {
  const schedule = (points) => points.map(([x, y]) => ({ target: at(x, y) }));
  const reference = { type: 'schedule', target: zero, radius: 1 };
  assert.deepEqual(specBounds(spec({ reference, schedule: schedule([[0, 0], [1.5, 3], [3, 0]]) })), [0, 0, 3, 3]);
  assert.deepEqual(specBounds(spec({ reference, schedule: schedule([[-1, 2], [0.5, -0.5]]) })), [-1, -0.5, 0.5, 2]);
});

test('a setpoint below-right of the start: x from the start, y from the target', () => {
  assert.deepEqual(specBounds(spec({ start: at(-0.5, 1), reference: { type: 'setpoint', target: at(2, -1) } })), [-0.5, -1, 2, 1]);
});

test('a saved run: the box of every flown position, non-finite ones (null) left out', async () => {
  const { runBounds } = await import('../../web/src/scene/bounds.js');
  const log = { z: [[0, 1.5, null, 3], [], [0, 3, 2, null]] };
  assert.deepEqual(runBounds(log), [0, 0, 3, 3]);
  assert.deepEqual(runBounds({ z: [[null], [], [null]] }), [-1, -1, 1, 1], 'nothing finite: a 2 m box');
});
