import { test } from 'node:test';
import assert from 'node:assert/strict';
import { costNote, fixedTicks, replanRange } from '../../web/src/charts/chart_axes.js';

test('ticks keep their leading zero and the decimals their step needs', () => {
  assert.deepEqual(fixedTicks([0, 0.025, 0.05, 0.075]), ['0.000', '0.025', '0.050', '0.075']);
  assert.deepEqual(fixedTicks([0.2, 0.4, 0.6]), ['0.2', '0.4', '0.6']);
  assert.deepEqual(fixedTicks([0, 5, 10]), ['0', '5', '10']);
  assert.deepEqual(fixedTicks([0, 0.1, null]), ['0.0', '0.1', '']);
  assert.deepEqual(fixedTicks([0.075]), ['0.075'], 'a single tick');
  assert.ok(fixedTicks([0.075, 0.08]).every((t) => t.startsWith('0.')));
});

test('the re-plan axis spans the points it has: one point is not 0…100', () => {
  assert.deepEqual(replanRange(1, 1), [0, 2]);
  assert.deepEqual(replanRange(1, 12), [0, 13]);
  assert.deepEqual(replanRange(null, null), [0, 2]);
});

test('the cost chart explains itself for controllers that do not iterate', () => {
  assert.match(costNote('lqr'), /^No iterations: LQR is solved in closed form/);
  assert.match(costNote('tvlqr'), /^No iterations: TV-LQR/);
  assert.equal(costNote('ilqr'), null);
  assert.equal(costNote('mpc'), null);
});

test('an iterating controller\'s empty cost chart while holding says why it is empty (issue 30)', () => {
  assert.match(costNote('mpc', { holding: true, points: 0 }), /^No iterations to plot: the run is past its horizon.*reset \(r\)\.$/);
  assert.match(costNote('ilqr', { holding: true, points: 0 }), /hold law/);
  assert.equal(costNote('mpc', { holding: true, points: 3 }), null, 'the last solve\'s costs still show');
  assert.equal(costNote('mpc', { holding: false, points: 0 }), null, 'flying: its first solve is coming');
  assert.match(costNote('lqr', { holding: true, points: 0 }), /closed form/);
});
