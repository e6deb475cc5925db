import { test } from 'node:test';
import assert from 'node:assert/strict';
import { eigenText, sameGain } from '../../web/src/panel/lqr_info.js';

test('conjugate pairs print once with ±; real eigenvalues print alone', () => {
  const eig = [[0.98, 0.03], [0.98, -0.03], [0.95, 0], [0.9, 0.1], [0.9, -0.1], [0.5, 0]];
  assert.deepEqual(eigenText(eig), ['0.98 ± 0.03i', '0.95', '0.9 ± 0.1i', '0.5']);
});

test('a complex eigenvalue without its conjugate next to it is printed with its own sign', () => {
  assert.deepEqual(eigenText([[0.5, 0.2], [0.4, 0], [0.5, -0.2]]), ['0.5 + 0.2i', '0.4', '0.5 − 0.2i']);
});

test('gains compare to round-off, not exactly, and any entry that differs counts', () => {
  const K = [[1, 2, 3, 4, 5, 6], [-1, -2, -3, -4, -5, -6]];
  const close = K.map((row) => row.map((v) => v * (1 + 1e-12)));
  assert.ok(sameGain(K, close));
  const off = K.map((row) => [...row]);
  off[1][5] = -6.001;
  assert.ok(!sameGain(K, off));
});
