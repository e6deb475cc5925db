// The timeline's state (web/src/replay.js) on a hand-made log of steps 10 ms apart.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { advanced, following, indexAtOrBefore, scrubbed, scrubbedToTime, toggled } from '../../web/src/replay/replay.js';

const log = { t: [0, 0.01, 0.02, 0.03, 0.04], length: 5 };

test('scrubbing replays the step asked for, clamped to the log', () => {
  const s = scrubbed(following(), 'live', log, 2);
  assert.deepEqual([s.mode, s.source, s.index, s.time], ['replay', 'live', 2, 0.02]);
  assert.equal(scrubbed(s, 'live', log, 99).index, 4);
  assert.equal(scrubbed(s, 'live', log, -3).index, 0);
});

test('a hovered t shows the last step at or before it', () => {
  assert.equal(indexAtOrBefore(log, 0.025), 2);
  assert.equal(indexAtOrBefore(log, 0.03), 3);
  assert.equal(indexAtOrBefore(log, -1), 0);
  assert.equal(indexAtOrBefore(log, 9), 4);
  assert.equal(scrubbedToTime(following(), 'file', log, 0.015).index, 1);
});

test('playback runs recorded time at the speed, keeps sub-step time, and pauses at the end', () => {
  let s = toggled(scrubbed(following(), 'live', log, 0), log);
  assert.equal(s.playing, true);
  s = advanced({ ...s, speed: 0.25 }, log, 20); // 5 ms of the run: still step 0
  assert.equal(s.index, 0);
  s = advanced(s, log, 20); // 10 ms: step 1
  assert.equal(s.index, 1);
  s = advanced({ ...s, speed: 4 }, log, 5); // +20 ms: 30 ms
  assert.equal(s.index, 3);
  s = advanced(s, log, 1000);
  assert.deepEqual([s.index, s.playing], [4, false], 'paused at the last step');
  assert.equal(advanced(s, log, 1000), s, 'paused, time stands still');
});

test('play from the last step starts over; pause keeps the step', () => {
  const end = scrubbed(following(), 'file', log, 4);
  const again = toggled(end, log);
  assert.deepEqual([again.index, again.playing], [0, true]);
  assert.deepEqual([toggled(again, log).index, toggled(again, log).playing], [0, false]);
});

test('the shown step: the newest while live, the clamped index while replaying, n from the log', async () => {
  const { shownStep } = await import('../../web/src/replay/replay.js');
  // A log that starts at server step 40 (its first steps were dropped): n is not the index.
  const ran = { t: [0.4, 0.41, 0.42], n: [40, 41, 42], length: 3 };
  assert.deepEqual(shownStep(following(), ran), { index: 2, t: 0.42, n: 42 });
  const at = (index) => shownStep({ ...following(), mode: 'replay', index }, ran);
  assert.deepEqual(at(0), { index: 0, t: 0.4, n: 40 });
  assert.deepEqual(at(1), { index: 1, t: 0.41, n: 41 });
  assert.deepEqual(at(7), { index: 2, t: 0.42, n: 42 }, 'an index past a shorter log (another source) clamps');
  assert.deepEqual(at(-1), { index: 0, t: 0.4, n: 40 });
  assert.deepEqual(shownStep(following(), { t: [], n: [], length: 0 }), { index: 0 });
  assert.deepEqual(shownStep({ ...following(), mode: 'replay', index: 5 }, { t: [], n: [], length: 0 }), { index: 0 });
});
