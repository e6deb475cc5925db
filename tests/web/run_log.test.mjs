// The page's run log against what a new stream sends: the run's history from step 0, then live
// steps; a replay of steps it holds is skipped, a run it does not hold replaces the old one. And the
// export of a server recording: the same CSV rows as the log it stands in for.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { RunLog } from '../../web/src/core/state.js';
import { logOfRecording, toCsv } from '../../web/src/replay/export.js';

const step = (n, x = n / 10) => ({ n, t: n / 100, z: [x, 0, 1, 0, 0, 0], u: [4.9, 4.9], z_des: [0, 0, 1, 0, 0, 0] });
const frame = (ns, x) => ({ steps: ns.map((n) => step(n, x?.(n))), dropped: 0 });
const range = (a, b) => Array.from({ length: b - a }, (_, i) => a + i);

test('a new stream\'s history from step 0, then live steps: every step once, in order', () => {
  const log = new RunLog();
  log.expectReplay();
  log.add(frame(range(0, 30)));
  log.add(frame(range(30, 33)));
  assert.deepEqual(log.n, range(0, 33));
  assert.equal(log.duplicates, 0);
});

test('after a reconnect the replayed steps it holds are skipped, the new ones appended', () => {
  const log = new RunLog();
  log.add(frame(range(0, 20)));
  log.expectReplay();
  log.add(frame(range(0, 25))); // a fresh stream starts again at step 0 of the run
  assert.deepEqual(log.n, range(0, 25));
  assert.equal(log.duplicates, 20);
});

test('a replay of another run (a reset while away) replaces the old run from where they differ', () => {
  const log = new RunLog();
  log.add(frame(range(0, 20)));
  log.expectReplay();
  // The new run matches the old one for 5 steps (same start), then flies differently.
  log.add(frame(range(0, 8), (n) => (n < 5 ? n / 10 : -n)));
  assert.deepEqual(log.n, range(0, 8));
  assert.deepEqual(log.z[0], [0, 0.1, 0.2, 0.3, 0.4, -5, -6, -7]);
  assert.equal(log.duplicates, 5);
});

test('a recording exports the same CSV as the log holding the same steps', () => {
  const log = new RunLog();
  log.add(frame(range(0, 4)));
  const steps = range(0, 4).map((n) => step(n));
  const recording = {
    count: 4, total_steps: 4, truncated: false, max_steps: 100000,
    n: steps.map((s) => s.n), t: steps.map((s) => s.t), z: steps.map((s) => s.z), u: steps.map((s) => s.u), z_des: steps.map((s) => s.z_des),
  };
  const fromServer = logOfRecording(recording);
  assert.equal(toCsv(fromServer), toCsv(log));
  assert.equal(toCsv(fromServer).trim().split('\n').length, 5);
});

test('a run that starts over by itself (on_end: loop) counts as an unasked restart; our reset does not', () => {
  const log = new RunLog();
  log.add(frame(range(0, 50)));
  log.add(frame(range(0, 5))); // the horizon ended and the session looped
  assert.deepEqual(log.n, range(0, 5));
  assert.equal(log.unaskedRestarts, 1);
  log.add(frame(range(5, 40)));
  log.markRestart(); // our reset; its new run's steps come before the command's answer
  log.add(frame(range(0, 3)));
  assert.deepEqual(log.n, range(0, 3));
  assert.equal(log.unaskedRestarts, 1, 'the reset we asked for is no loop');
});

test('the epoch moves on when the run starts over (clear, reset, loop), not for new or replayed steps', () => {
  const log = new RunLog();
  const e0 = log.epoch;
  log.add(frame(range(0, 5)));
  log.expectReplay();
  log.add(frame(range(3, 8))); // a reconnect: 3 and 4 are held and skipped
  assert.equal(log.epoch, e0, 'no restart: the plans of this run still hold');
  log.add(frame(range(0, 2))); // step 0 again: a loop
  assert.equal(log.epoch, e0 + 1);
  log.clear();
  assert.equal(log.epoch, e0 + 2);
});
