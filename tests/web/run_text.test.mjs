import { test } from 'node:test';
import assert from 'node:assert/strict';
import { SETTLE_MS, measuredFactor, newSpeedWatch, runText, watchSpeed } from '../../web/src/live/run_text.js';

const run = (speed, rt, extra = {}) => ({ status: 'running', t: 1, step: 100, speed, realtime_factor: rt, ...extra });

test('after a speed change the old window\'s factor is not shown next to the new speed', () => {
  let watch = newSpeedWatch();
  watch = watchSpeed(watch, run(0.25, 0.25), 0);
  assert.equal(measuredFactor(watch, run(0.25, 0.25), SETTLE_MS + 1), 0.25, 'settled: shown');
  // Speed 1, then a reset: the status still carries the factor measured at 0.25.
  watch = watchSpeed(watch, run(1, 0.25), 10_000);
  watch = watchSpeed(watch, run(1, 0.25, { step: 0, t: 0 }), 10_500);
  const shown = runText(run(1, 0.25, { step: 0, t: 0 }), { rt: measuredFactor(watch, run(1, 0.25), 11_000) });
  assert.doesNotMatch(shown, /real-time ×0\.25/, shown);
  assert.match(shown, / 1×$/);
  // A window later the factor is the new speed's, and shown.
  watch = watchSpeed(watch, run(1, 0.99, { step: 300 }), 12_000);
  assert.equal(measuredFactor(watch, run(1, 0.99), 10_000 + SETTLE_MS), 0.99);
  // A status event whose step is behind the frames' does not restart the wait.
  watch = watchSpeed(watch, run(1, 0.99, { step: 290 }), 10_000 + SETTLE_MS + 500);
  assert.equal(measuredFactor(watch, run(1, 0.99), 10_000 + SETTLE_MS + 500), 0.99);
});

test('a paused run has no factor; resuming waits a window', () => {
  let watch = watchSpeed(newSpeedWatch(), run(1, 1), 0);
  watch = watchSpeed(watch, run(1, 0, { status: 'paused' }), 5000);
  assert.equal(measuredFactor(watch, run(1, 0.5, { status: 'paused' }), 9000), null);
  watch = watchSpeed(watch, run(1, 0.4), 9000);
  assert.equal(measuredFactor(watch, run(1, 0.4), 9500), null);
});

test('the pill text: status, tracking, clock, speed, factor, drops', () => {
  const text = runText(run(2, 1.97, { tracking: 'on_plan', tracking_error: 0.02 }), { rt: 1.97, dropped: 3 });
  assert.equal(text, 'running · on plan 0.02 m · t = 1.00 s · step 100 · 2× · real-time ×1.97 · 3 steps dropped');
  assert.equal(runText(run(1, 0)), 'running · t = 1.00 s · step 100 · 1×');
});
