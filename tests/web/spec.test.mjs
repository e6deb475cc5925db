// mergeSpec against the merge rule of docs/API.md: objects merge key by key, arrays and scalars replace.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { mergeSpec } from '../../web/src/core/spec.js';
import { deepFreeze } from './freeze.mjs';

const base = () => deepFreeze({
  horizon: 500,
  controller: { type: 'lqr', Q: [1, 2, 3, 4, 5, 6], R: [1, 1], u_min: 0, u_max: 6 },
  disturbance: { enabled: false, magnitude: 1 },
});

test('objects merge key by key; arrays, scalars and null replace (worked by hand)', () => {
  const merged = mergeSpec(base(), { horizon: 10, controller: { Q: [9], u_max: null }, disturbance: { enabled: true } });
  assert.deepEqual(merged, {
    horizon: 10,
    controller: { type: 'lqr', Q: [9], R: [1, 1], u_min: 0, u_max: null },
    disturbance: { enabled: true, magnitude: 1 },
  });
});

test('a key the base lacks is added; an object over a scalar replaces it; an empty base works', () => {
  assert.deepEqual(mergeSpec(base(), { reference: { type: 'circle' } }).reference, { type: 'circle' });
  assert.deepEqual(mergeSpec({ a: 1 }, { a: { b: 2 } }), { a: { b: 2 } });
  assert.deepEqual(mergeSpec({}, { controller: { R: [2, 2] } }), { controller: { R: [2, 2] } });
  assert.deepEqual(mergeSpec(undefined, { scenario: 'flip' }), { scenario: 'flip' });
});

test('the inputs are left as they were (they are frozen here, so a write would throw)', () => {
  const b = base();
  const patch = deepFreeze({ controller: { Q: [7] } });
  mergeSpec(b, patch);
  assert.deepEqual(b, base());
});

// session.js coalesces queued edits by merging them first: that must equal applying them in turn.
test('merging two panel edits, then applying them, equals applying one after the other', () => {
  const edits = [
    [{ controller: { Q: [5, 5, 5, 5, 5, 5] } }, { controller: { R: [2, 3] } }],
    [{ controller: { u_min: 1, u_max: 5 } }, { controller: { u_min: null, u_max: null } }],
    [{ disturbance: { enabled: true } }, { disturbance: { seed: 7 }, controller: { type: 'ilqr' } }],
  ];
  for (const [p, q] of edits) assert.deepEqual(mergeSpec(base(), mergeSpec(p, q)), mergeSpec(mergeSpec(base(), p), q));
});
