// The tracking words on the pill and the one "lost" notice per episode, worked by hand.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { lostMessage, newEpisode, referenceError, trackingText, watchTracking } from '../../web/src/live/tracking.js';
import { deepFreeze } from './freeze.mjs';

test('the pill says how far off the plan the vehicle is, and nothing for a server that does not say', () => {
  assert.equal(trackingText({ tracking: 'on_plan', tracking_error: 0.0432 }), 'on plan 0.04 m');
  assert.equal(trackingText({ tracking: 'off_plan', tracking_error: 1.26 }), 'off plan 1.3 m');
  assert.equal(trackingText({ tracking: 'lost', tracking_error: 12.4 }), 'lost 12 m from plan');
  assert.equal(trackingText({ tracking: 'lost' }), 'lost');
  assert.equal(trackingText({ status: 'running' }), '');
});

// Issue 30: LQR's plan is re-drawn from the vehicle, so the plan error is 0 while the vehicle is
// far from the reference; circle_pi4 is "on plan" 0.64 m off the circle.
test('the pill shows the distance from the reference too, and a lost vehicle the larger distance', () => {
  assert.equal(trackingText({ tracking: 'on_plan', tracking_error: 0.001, referenceError: 0.64 }), 'on plan 0.00 m · ref 0.64 m');
  assert.equal(trackingText({ tracking: 'off_plan', tracking_error: 0.7, referenceError: 2.04 }), 'off plan 0.70 m · ref 2.0 m');
  assert.equal(trackingText({ tracking: 'lost', tracking_error: 0, referenceError: 95.2 }), 'lost 95 m from ref');
  assert.equal(trackingText({ tracking: 'lost', tracking_error: 12.4, referenceError: 3 }), 'lost 12 m from plan');
  assert.equal(trackingText({ tracking: 'lost', referenceError: 7 }), 'lost 7.0 m from ref');
  assert.equal(trackingText({ tracking: 'on_plan', tracking_error: 0.01, referenceError: null }), 'on plan 0.01 m');
  assert.ok(Math.abs(referenceError([3, 0, 4, 0, 0, 0], [0, 9, 0, 9, 1, 1]) - 5) < 1e-12, 'x and y only');
  assert.equal(referenceError([1, 0, 1, 0, 0, 0], [null, 0, null, 0, 0, 0]), null);
  assert.equal(referenceError(undefined, undefined), null);
});

test('the notice says what happened and what to try, per controller', () => {
  assert.equal(lostMessage('lqr', { tracking_error: 12.2, status: 'running' }),
    'The vehicle left its plan by 12 m: LQR cannot fly this reference; try iLQR or MPC, or reset');
  assert.match(lostMessage('mpc', { tracking_error: 3, status: 'running' }), /^The vehicle left its plan by 3\.0 m: MPC .*horizon/);
  assert.equal(lostMessage('ilqr', { tracking_error: null, status: 'holding' }),
    'The vehicle left its plan while holding the final target: past the horizon the hold LQR flies whatever the controller, and nothing re-plans; reset (r) to fly again');
  assert.match(lostMessage('mpc', { tracking_error: 3941, referenceError: 20, status: 'holding' }), /by 3941 m while holding .*nothing re-plans; reset \(r\)/,
    'no MPC advice past the horizon, where MPC does not fly');
  assert.match(lostMessage('pid', { tracking_error: 1, status: 'running' }), /try another controller, or reset$/);
  // LQR on the flip: 0.00 m from its re-drawn plan, 95 m from the reference: the notice says 95 m.
  assert.equal(lostMessage('lqr', { tracking_error: 0, referenceError: 95.4, status: 'running' }),
    'The vehicle left its reference by 95 m: LQR cannot fly this reference; try iLQR or MPC, or reset');
});

test('lost is announced once per episode; a reset or a loop starts a new episode', () => {
  const runs = [
    // [status event, announced?]
    [{ step: 10, tracking: 'on_plan' }, false],
    [{ step: 50, tracking: 'off_plan' }, false],
    [{ step: 90, tracking: 'lost', tracking_error: 12 }, true],
    [{ step: 150, tracking: 'lost', tracking_error: 30 }, false], // still lost: said already
    [{ step: 200, tracking: 'off_plan' }, false],
    [{ step: 260, tracking: 'lost' }, false], // lost again in the same episode: said already
    [{ step: 3, tracking: 'on_plan' }, false], // reset (or loop): the step went back
    [{ step: 80, tracking: 'lost' }, true], // a new episode announces again
    [{ step: 2, tracking: 'lost' }, true], // lost right after another reset
  ];
  let watch = newEpisode();
  runs.forEach(([run, announced], i) => {
    const out = watchTracking(deepFreeze(watch), deepFreeze({ status: 'running', ...run }), 'lqr');
    watch = out.watch;
    assert.equal(Boolean(out.lost), announced, `status event ${i}`);
  });
});

test('a server without tracking never announces anything', () => {
  let watch = newEpisode();
  for (let step = 0; step < 5; step++) {
    const out = watchTracking(watch, { status: 'running', step }, 'lqr');
    assert.equal(out.lost, null);
    watch = out.watch;
  }
});
