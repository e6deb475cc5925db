// Pinned runs (web/src/pins.js): names from the edits, at most four with their own colours, the
// steps up to the horizon, local storage's round trip, and a link's pins against the stored ones.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { MAX_PINS, PIN_COLOURS, addPin, fromStorage, matchLink, pinName, removePin, stepsOfRun, toLink, toStorage } from '../../web/src/pins/pins.js';
import { readUrlState, urlFor } from '../../web/src/live/url.js';
import { RunLog } from '../../web/src/core/state.js';

function logOf(steps) {
  const log = new RunLog();
  log.add({ steps: [...Array(steps).keys()].map((n) => ({ n, t: n / 100, z: [n, 0, 0.5 - n, 0, 0, 0], u: [1, 2], z_des: [0, 0, 0, 0, 0, 0] })) });
  return log;
}

test('a pin is named by what changed: the controller first, then the edits; unique', () => {
  assert.equal(pinName('flip', {}), 'flip (defaults)');
  assert.equal(pinName('flip', { controller: { type: 'lqr', R: [10, 1] } }), 'flip · lqr · R=[10,1]');
  assert.equal(pinName('hover', { disturbance: { seed: 3 }, horizon: 300 }), 'hover · seed 3 · horizon=300');
  assert.equal(pinName('hover', { controller: { Q: [1 / 3, 1, 1, 1, 1, 1] } }), 'hover · Q=[0.333,1,1,1,1,1]');
  assert.equal(pinName('flip', {}, ['flip (defaults)', 'flip (defaults) #2']), 'flip (defaults) #3');
});

// Issue 30, defect 7: the schedule dumped whole, and every disturbance field for one toggle.
test('a pin name is short: edits equal to the defaults are left out, a schedule names its edited segments', () => {
  const circle = { disturbance: { enabled: false, magnitude: 1, period_steps: 100, seed: 1 }, controller: { type: 'tvlqr', R: [1, 1] } };
  const pushesOn = { disturbance: { enabled: true, magnitude: 1, period_steps: 100, seed: 1 } };
  assert.equal(pinName('circle', pushesOn, [], circle), 'circle · pushes on');
  assert.equal(pinName('circle', { disturbance: { enabled: true, magnitude: 2.5, period_steps: 50, seed: 7 } }, [], circle),
    'circle · pushes on · push 2.5 · every 50 steps · seed 7');
  assert.equal(pinName('circle', pushesOn), 'circle · pushes on · push 1 · every 100 steps · seed 1', 'without the defaults, in words');
  const segment = (to, target) => ({ from: to - 100, to, Q: [1, 1, 1, 1, 1, 1], target });
  const flip = { controller: { type: 'ilqr', R: [1, 1], schedule: [segment(100, [1.5, 0, 3, 0, 3.14, 0]), segment(200, [3, 0, 0, 0, 6.28, 0])] } };
  const moved = { controller: { type: 'lqr', R: [3, 1], schedule: [flip.controller.schedule[0], segment(200, [4, 0, 0.5, 0, 6.28, 0])] } };
  const name = pinName('flip', moved, [], flip);
  assert.equal(name, 'flip · lqr · R=[3,1] · seg 2 target (4, 0.5)');
  assert.doesNotMatch(name, /[{}]/, 'no JSON');
  assert.equal(pinName('flip', moved), 'flip · lqr · R=[3,1] · schedule edited');
  assert.equal(pinName('flip', { controller: { type: 'ilqr' } }, [], flip), 'flip (defaults)', 'the default controller is no edit');
});

test('at most four pins, each its own colour; an unpinned colour is free again', () => {
  let pins = [];
  for (let k = 0; k < 5; k++) pins = addPin(pins, { scenario: 'hover', overrides: {}, spec: {}, log: logOf(3) });
  assert.equal(pins.length, MAX_PINS);
  assert.deepEqual(pins.map((p) => p.colour), PIN_COLOURS);
  assert.equal(new Set(pins.map((p) => p.name)).size, 4);
  pins = removePin(pins, pins[1].name);
  pins = addPin(pins, { scenario: 'flip', overrides: {}, spec: {}, log: logOf(3) });
  assert.equal(pins[3].colour, PIN_COLOURS[1]);
});

test('a pin keeps the steps 0..N (a live run holding past the horizon flies on), copied', () => {
  const live = logOf(12);
  const kept = stepsOfRun(live, 9);
  assert.deepEqual(kept.n, [...Array(10).keys()]);
  live.clear();
  assert.equal(kept.length, 10);
});

test('local storage and the link: the steps round-trip exactly; the link holds what flies a pin again', () => {
  const pins = addPin([], { scenario: 'hover', overrides: { horizon: 9 }, spec: { horizon: 9 }, log: stepsOfRun(logOf(12), 9) });
  const [back] = fromStorage(toStorage(pins));
  assert.deepEqual([back.name, back.colour, back.scenario, back.overrides, back.spec], [pins[0].name, PIN_COLOURS[0], 'hover', { horizon: 9 }, { horizon: 9 }]);
  assert.deepEqual(back.log.columns(), pins[0].log.columns());
  assert.deepEqual(fromStorage('not json'), []);
  assert.deepEqual(fromStorage(null), []);
  assert.deepEqual(toLink(pins), [{ name: 'hover · horizon=9', scenario: 'hover', overrides: { horizon: 9 } }]);
});

test('a link\'s pins: those local storage holds are kept, the others flown again, in the link\'s order', () => {
  const stored = addPin([], { name: 'a', scenario: 'hover', overrides: {}, spec: {}, log: logOf(2) });
  const linked = [{ name: 'b', scenario: 'flip', overrides: {} }, { name: 'a', scenario: 'hover', overrides: {} }, { name: 'a', scenario: 'hover', overrides: { horizon: 5 } }];
  const { keep, fly } = matchLink(linked, stored);
  assert.deepEqual(keep.map((p) => p?.name ?? null), [null, 'a', null]);
  assert.deepEqual(fly, [linked[0], linked[2]]);
});

test('the URL carries the pins; a link without them says so (null), a bad list is none', () => {
  global.window = { location: { href: 'http://h/' } };
  const pins = [{ name: 'flip · lqr', scenario: 'flip', overrides: { controller: { type: 'lqr' } } }];
  const url = new URL(urlFor({ scenario: 'flip', speed: 1, overrides: {}, pins }));
  assert.deepEqual(readUrlState(url.hash).pins, pins);
  assert.equal(readUrlState('#scenario=flip').pins, null);
  assert.deepEqual(readUrlState('#scenario=flip&pins=nope').pins, []);
  delete global.window;
});
