// Edit-to-screen latency: both orders of "plan drawn" and "PATCH answered", timed by hand.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { editAnswered, emptyLatency, planDrawn } from '../../web/src/live/latency.js';

test('edits answered before their plan is drawn are measured when it is', () => {
  let l = emptyLatency();
  ({ latency: l } = editAnswered(l, 3, 100)); // edit at 100 ms became revision 3
  ({ latency: l } = editAnswered(l, 4, 150));
  let samples;
  ({ latency: l, samples } = planDrawn(l, 3, 400));
  assert.deepEqual(samples, [{ revision: 3, ms: 300 }]);
  assert.deepEqual([...l.waiting], [[4, 150]], 'revision 4 still waits');
  ({ latency: l, samples } = planDrawn(l, 5, 500)); // a later revision's plan covers revision 4
  assert.deepEqual(samples, [{ revision: 4, ms: 350 }]);
  assert.equal(l.waiting.size, 0);
});

test('a plan drawn before the PATCH\'s answer arrives is measured on the answer', () => {
  const { latency } = planDrawn(emptyLatency(), 6, 700);
  assert.deepEqual(editAnswered(latency, 6, 650).samples, [{ revision: 6, ms: 50 }]);
  const later = editAnswered(latency, 7, 690);
  assert.deepEqual(later.samples, []);
  assert.deepEqual([...later.latency.waiting], [[7, 690]]);
  assert.equal(latency.waiting.size, 0, 'the input state is left as it was');
});
