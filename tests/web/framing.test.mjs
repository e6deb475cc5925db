// When the live view frames the run again, and what it frames (web/src/live/framing.js): issue 30,
// the view that grew to x −534…4 m around a lost LQR flip stays so after a reset or a new controller.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { holdingChangeText, homeBox, lostEnded, pointBox } from '../../web/src/live/framing.js';

// The flip's shape: start at the origin, targets (1.5, 3) and (3, 0).
const flip = {
  initial_state: [0, 0, 0, 0, 0, 0],
  reference: { type: 'schedule' },
  controller: { schedule: [{ target: [1.5, 0, 3, 0, 3.14, 0] }, { target: [3, 0, 0, 0, 6.28, 0] }] },
};

test('home is the reference and the start, with the vehicle where it is when asked', () => {
  assert.deepEqual(homeBox(flip), [0, 0, 3, 3]);
  assert.deepEqual(homeBox(flip, null), [0, 0, 3, 3]);
  assert.deepEqual(homeBox(flip, [-12, 0, 5, 0, 0, 0]), [-12, 0, 3, 5]);
  assert.deepEqual(homeBox(flip, [null, 0, null, 0, 0, 0]), [0, 0, 3, 3], 'a step without a position adds nothing');
  assert.deepEqual(homeBox(null, null), [-1, -1, 1, 1]);
  assert.deepEqual(pointBox([2, 9, -1, 9, 9, 9]), [2, -1, 2, -1]);
});

test('a lost episode ends when the vehicle is no longer lost or the run starts over', () => {
  const lost = { tracking: 'lost', step: 400 };
  assert.equal(lostEnded(lost, { tracking: 'lost', step: 500 }), false, 'still lost');
  assert.equal(lostEnded(lost, { tracking: 'off_plan', step: 500 }), true, 'back within reach');
  assert.equal(lostEnded(lost, { tracking: 'on_plan', step: 500 }), true);
  assert.equal(lostEnded(lost, { tracking: 'lost', step: 3 }), true, 'a reset or a loop, lost again at once');
  assert.equal(lostEnded({ tracking: 'off_plan', step: 10 }, { tracking: 'on_plan', step: 20 }), false, 'not lost before');
  assert.equal(lostEnded(null, { tracking: 'on_plan', step: 0 }), false);
});

test('a controller change past the horizon says that nothing re-plans, and how to re-plan', () => {
  assert.match(holdingChangeText('mpc'), /^mpc is set, but the run is past its horizon \(holding\): nothing re-plans.*Re-plan needs a reset \(r\)\.$/);
});
