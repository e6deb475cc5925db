// The retry policy, against sequences and decisions worked out by hand from the comments it replaced.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { afterStartFailure, PATCH_RETRY_MS, reconnectDelay } from '../../web/src/core/retry.js';

test('the stream reconnect back-off doubles from 0.5 s and stays at 4 s', () => {
  assert.deepEqual([0, 1, 2, 3, 4, 5, 9].map(reconnectDelay), [500, 1000, 2000, 4000, 4000, 4000, 4000]);
});

test('a PATCH the server was too busy for goes again after a quarter second', () => {
  assert.equal(PATCH_RETRY_MS, 250);
});

test('a full server: wait its Retry-After, or 2 s without one, even with a link\'s overrides', () => {
  assert.deepEqual(afterStartFailure({ code: 'session_limit', retryAfter: 3 }, {}), { retry: 'same', delayMs: 3000 });
  assert.deepEqual(afterStartFailure({ code: 'session_limit', retryAfter: null }, { horizon: 10 }), { retry: 'same', delayMs: 2000 });
});

test('another failure falls back to the defaults once, then gives up', () => {
  const bad = { code: 'invalid_field', field: 'controller.R[1]' };
  assert.deepEqual(afterStartFailure(bad, { controller: { R: [1, 0] } }), { retry: 'defaults' });
  assert.deepEqual(afterStartFailure(bad, {}), { retry: 'none' });
  assert.deepEqual(afterStartFailure({ code: 'network' }, {}), { retry: 'none' });
});
