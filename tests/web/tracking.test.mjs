// The tracking words on the pill and the one "lost" notice per episode, worked by hand.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { lostMessage, newEpisode, trackingText, watchTracking } from '../../web/src/live/tracking.js';
import { deepFreeze } from './freeze.mjs';

test('the pill says how far off the plan the vehicle is, and nothing for a server that does not say', () => {
  assert.equal(trackingText({ tracking: 'on_plan', tracking_error: 0.0432 }), 'on plan 0.04 m');
  assert.equal(trackingText({ tracking: 'off_plan', tracking_error: 1.26 }), 'off plan 1.3 m');
  assert.equal(trackingText({ tracking: 'lost', tracking_error: 12.4 }), 'lost 12 m');
  assert.equal(trackingText({ tracking: 'lost' }), 'lost');
  assert.equal(trackingText({ status: 'running' }), '');
});

test('the notice says what happened and what to try, per controller', () => {
  assert.equal(lostMessage('lqr', 12.2, 'running'),
    'The vehicle left its plan by 12 m: LQR cannot fly this reference; try iLQR or MPC, or reset');
  assert.match(lostMessage('mpc', 3, 'running'), /^The vehicle left its plan by 3\.0 m: MPC .*horizon/);
  assert.match(lostMessage('ilqr', null, 'holding'), /^The vehicle left its plan while holding the final target: .*MPC/);
  assert.match(lostMessage('pid', 1, 'running'), /try another controller, or reset$/);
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
