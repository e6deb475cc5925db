// The sweep panel's arithmetic (web/src/sweep_grid.js), against cases worked by hand.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import {
  INFINITE_COLOUR, autoLog, axesOf, cellAt, cellIndices, cellPatch, cellRows, cellValues, colourOf, defaultRange, domain, figure,
  histogram, matrix, palette, parsePath, progressText, runOverrides, scaleOf, short, sizeOf, spaced, sweepDocument,
} from '../../web/src/sweep/sweep_grid.js';
import { deepFreeze } from './freeze.mjs';

test('linear and log spacing, rounded to 4 significant digits; integers deduplicated', () => {
  assert.deepEqual(spaced(0, 1, 5), [0, 0.25, 0.5, 0.75, 1]);
  assert.deepEqual(spaced(0.1, 100, 4, 'log'), [0.1, 1, 10, 100]);
  assert.deepEqual(spaced(1, 10, 3, 'log'), [1, 3.162, 10]); // √10 = 3.16227…
  assert.deepEqual(spaced(2, 7, 1), [2]);
  assert.deepEqual(spaced(50, 52, 5, 'linear', true), [50, 51, 52]); // 50, 50.5→51, 51, 51.5→52, 52
  assert.throws(() => spaced(0, 10, 3, 'log'), /log range needs from and to > 0/);
  assert.throws(() => spaced(1, 2, 0), /whole number ≥ 1/);
});

test('the sweep document: grid from the ranges, pushes turned on in the base, errors named', () => {
  const base = deepFreeze({ scenario: 'hover', controller: { type: 'lqr' } });
  const doc = sweepDocument({
    base,
    axes: [
      { path: 'controller.R[0]', from: 1, to: 100, count: 3, spacing: 'log' },
      { path: 'model.mass', from: 0.5, to: 1, count: 2, spacing: 'linear' },
    ],
    seeds: 4,
  });
  assert.deepEqual(doc, {
    base: { scenario: 'hover', controller: { type: 'lqr' }, disturbance: { enabled: true } },
    grid: { 'controller.R[0]': [1, 10, 100], 'model.mass': [0.5, 1] },
    seeds: 4,
  });
  assert.deepEqual(sizeOf(doc), { cells: 6, runs: 24 });
  assert.equal(sweepDocument({ base, axes: [{ path: 'model.mass', from: 1, to: 2, count: 2 }], seeds: 1, pushes: false }).base, base);
  const twice = { path: 'model.mass', from: 1, to: 2, count: 2 };
  assert.throws(() => sweepDocument({ base, axes: [twice, twice], seeds: 1 }), /picked twice/);
  assert.throws(() => sweepDocument({ base, axes: [], seeds: 1 }), /one or two/);
  assert.throws(() => sweepDocument({ base, axes: [twice], seeds: 0 }), /seeds/);
  // disturbance.period_steps is a whole number of steps.
  const period = sweepDocument({ base, axes: [{ path: 'disturbance.period_steps', from: 50, to: 100, count: 4 }], seeds: 1 });
  assert.deepEqual(period.grid['disturbance.period_steps'], [50, 67, 83, 100]);
});

test('cells are row-major over the sorted paths, the last fastest (docs: cell 1 = first R, second mass)', () => {
  // Given in the other order: the server sorts by path, so controller.R[0] is the slow axis.
  const axes = axesOf({ 'model.mass': [0.5, 1], 'controller.R[0]': [1, 10, 100] });
  assert.deepEqual(axes.map((a) => a.path), ['controller.R[0]', 'model.mass']);
  assert.deepEqual([0, 1, 2, 3, 4, 5].map((c) => cellIndices(axes, c)), [[0, 0], [0, 1], [1, 0], [1, 1], [2, 0], [2, 1]]);
  for (let c = 0; c < 6; c++) assert.equal(cellAt(axes, cellIndices(axes, c)), c);
  assert.deepEqual(cellValues(axes, 3), { 'controller.R[0]': 10, 'model.mass': 1 });
  assert.deepEqual(cellValues(axesOf({ 'model.mass': [0.5, 1, 2] }), 2), { 'model.mass': 2 });
});

test('spec paths: keys and indexes; a patch carries whole arrays from the resolved spec', () => {
  assert.deepEqual(parsePath('controller.Q[0]'), ['controller', 'Q', 0]);
  assert.deepEqual(parsePath('controller.schedule[1].Q[3]'), ['controller', 'schedule', 1, 'Q', 3]);
  assert.throws(() => parsePath('controller..Q'), /not a spec path/);
  const spec = deepFreeze({ model: { mass: 0.6 }, controller: { Q: [1, 2, 3, 4, 5, 6], R: [1, 1] } });
  assert.deepEqual(cellPatch(spec, { 'controller.Q[1]': 9, 'controller.Q[4]': 7, 'model.mass': 0.8 }), {
    controller: { Q: [1, 9, 3, 4, 7, 6] },
    model: { mass: 0.8 },
  });
  assert.deepEqual(cellPatch(spec, { 'controller.R[1]': 0.1 }), { controller: { R: [1, 0.1] } });
});

test('a cell and seed flown live: base, the cell values over the base\'s arrays, and the seed', () => {
  const spec = deepFreeze({ controller: { Q: [1, 2, 3, 4, 5, 6], R: [1, 1] }, disturbance: { enabled: false, seed: 1 } });
  const base = deepFreeze({ scenario: 'hover', controller: { R: [3, 3] }, disturbance: { enabled: true } });
  assert.deepEqual(runOverrides(base, spec, { 'controller.R[0]': 10, 'model.mass': 1 }, 7), {
    controller: { R: [10, 3] }, // R[1] from the base's edit, not the resolved spec's 1
    disturbance: { enabled: true, seed: 7 },
    model: { mass: 1 },
  });
});

test('a first range around the spec\'s value: ÷10…×10 for weights, ±50 % otherwise', () => {
  const spec = deepFreeze({ controller: { R: [2, 1] }, model: { mass: 0.6 }, disturbance: { period_steps: 100, magnitude: 0 } });
  assert.deepEqual(defaultRange('controller.R[0]', spec), { from: 0.2, to: 20, spacing: 'log' });
  assert.deepEqual(defaultRange('model.mass', spec), { from: 0.3, to: 0.9, spacing: 'linear' });
  assert.deepEqual(defaultRange('disturbance.period_steps', spec), { from: 50, to: 150, spacing: 'linear' });
  // No positive value to centre on: the parameter's own range.
  assert.deepEqual(defaultRange('disturbance.magnitude', spec), { from: 0.5, to: 3, spacing: 'linear' });
  assert.deepEqual(defaultRange('controller.Q[0]', spec), { from: 0.1, to: 100, spacing: 'log' });
});

const aggregate = (cell, p50, extra = {}) => ({
  cell, runs: 4, lost: 0, successes: 4, success_rate: 1, cost: { mean: p50, p50, p95: p50 * 2, max: p50 * 3 }, ...extra,
});

test('aggregates as a matrix: rows the first axis, columns the second; null is +∞; missing stays undefined', () => {
  const axes = axesOf({ a: [1, 2, 3], b: [10, 20] });
  const cells = [aggregate(0, 1), aggregate(1, 2), aggregate(2, 3), aggregate(5, 6), { ...aggregate(3, 4), cost: { p50: null } }];
  assert.deepEqual(matrix(axes, cells, 'cost'), [[1, 2], [3, Infinity], [undefined, 6]]);
  assert.deepEqual(matrix(axes, cells, 'cost', 'p95'), [[2, 4], [6, undefined], [undefined, 12]]);
  assert.deepEqual(matrix(axesOf({ a: [1, 2, 3] }), [aggregate(2, 5)], 'success_rate'), [[undefined, undefined, 1]]);
  assert.equal(figure({ ...aggregate(0, 1), success_rate: 0.25 }, 'success_rate'), 0.25);
  assert.deepEqual(domain([[1, Infinity], [undefined, 0.5]]), [0.5, 1]);
  assert.deepEqual(domain([[0, 10, 100]], true), [10, 100]);
  assert.equal(domain([[Infinity]]), null);
});

test('log colour by default when the figures are positive and span 100× or more', () => {
  assert.equal(autoLog([[0.165, 0.198], [0.337, 39200]]), true);
  assert.equal(autoLog([[1, 99.9]]), false);
  assert.equal(autoLog([[0, 1000]]), false); // 0 has no log
  assert.equal(autoLog([[1, Infinity, undefined, 100]]), true); // only the finite ones count
  assert.equal(autoLog([[5]]), false);
});

test('colour scale: ends of the palette, linear and log positions, +∞ red, unfinished none', () => {
  assert.deepEqual(palette(0), [68, 1, 84]);
  assert.deepEqual(palette(1), [253, 231, 37]);
  assert.deepEqual(palette(0.0625), [70, 23, 103]); // halfway between the first two stops: (68+71)/2 → 70 (69.5 rounds up)
  assert.equal(scaleOf([0, 10])(2.5), 0.25);
  assert.equal(scaleOf([1, 1000], true)(10), 1 / 3);
  assert.equal(scaleOf([5, 5])(5), 0.5);
  assert.deepEqual(colourOf(10, [0, 10]), [253, 231, 37]);
  assert.deepEqual(colourOf(Infinity, [0, 10]), INFINITE_COLOUR);
  assert.equal(colourOf(undefined, [0, 10]), null);
});

test('histogram bins: equal widths over the finite values, the maximum in the last bin, +∞ counted apart', () => {
  assert.deepEqual(histogram([0, 1, 2, 3, 4, 10, null, Infinity], 5), {
    edges: [0, 2, 4, 6, 8, 10], counts: [2, 2, 1, 0, 1], infinite: 2,
  });
  assert.deepEqual(histogram([3, 3, 3], 4), { edges: [2.5, 3.5], counts: [3], infinite: 0 });
  assert.deepEqual(histogram([null], 4), { edges: [], counts: [], infinite: 1 });
});

test('one cell\'s rows, worst first; a lost run (null) before every finite one', () => {
  const rows = [
    { cell: 0, seed: 1, cost: 5, success: true }, { cell: 1, seed: 1, cost: 50, success: true },
    { cell: 1, seed: 2, cost: null, success: false }, { cell: 1, seed: 3, cost: 7, success: true },
    { cell: 1, seed: 4, cost: 50, success: true },
  ];
  assert.deepEqual(cellRows(rows, 1, 'cost').map((r) => r.seed), [2, 1, 4, 3]);
  assert.deepEqual(cellRows(rows, 1, 'success_rate').map((r) => r.seed), [2, 1, 3, 4]); // the failure first
});

test('labels and the progress line', () => {
  assert.equal(short(0.0001234), '1.2e-4');
  assert.equal(short(123456), '1.2e+5');
  assert.equal(short(3.14159), '3.14');
  assert.equal(short(Infinity), '∞');
  assert.equal(short(undefined), '–');
  assert.equal(progressText({ done: 12, total: 24, elapsed_s: 1.2, eta_s: 1.25, state: 'running' }),
    '12/24 runs (50 %) · 1.2 s elapsed · ETA 1.3 s');
  assert.equal(progressText({ done: 24, total: 24, elapsed_s: 75, eta_s: 0, state: 'done' }),
    '24/24 runs (100 %) · 1 min 15 s elapsed · done');
});
