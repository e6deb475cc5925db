import { test } from 'node:test';
import assert from 'node:assert/strict';
import { inside, planBounds, union } from '../../web/src/scene/view_fit.js';

test('a plan\'s box spans its x and y (state entries 0 and 2), skipping non-finite rows', () => {
  const z = [[0, 9, 1, 9, 0, 0], [3, 0, -2, 0, 0, 0], [NaN, 0, 50, 0, 0, 0], [-1, 0, 4, 0, 0, 0]];
  assert.deepEqual(planBounds({ z }), [-1, -2, 3, 4]);
  assert.equal(planBounds({ z: [] }), null);
  assert.equal(planBounds(null), null);
});

test('union holds every box and skips the missing ones', () => {
  assert.deepEqual(union([0, 0, 1, 1], null, [-2, 0.5, 0.5, 3]), [-2, 0, 1, 3]);
  assert.equal(union(null, null), null);
});

test('inside needs the whole box within the view, clear of the margin', () => {
  const view = [-5, -3, 5, 3];
  assert.ok(inside([-1, -1, 1, 1], view, 0.5));
  assert.ok(!inside([-1, -1, 4.8, 1], view, 0.5), 'too close to the right edge');
  assert.ok(!inside([-6, -1, 1, 1], view), 'past the left edge');
});
