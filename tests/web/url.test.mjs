// Which scenario a link opens, for the scenario names a server offers.
import assert from 'node:assert/strict';
import { test } from 'node:test';
import { linkedStart } from '../../web/src/live/url.js';

const names = ['hover', 'circle', 'flip'];

test('no scenario in the link: hover, with the link\'s speed and edits', () => {
  assert.deepEqual(linkedStart({ scenario: null, speed: 2, overrides: { horizon: 9 } }, names),
    { scenario: 'hover', speed: 2, overrides: { horizon: 9 }, warning: null });
  assert.equal(linkedStart({ scenario: null, speed: 1, overrides: {} }, ['flip', 'circle']).scenario, 'flip');
});

test('a known scenario opens as linked', () => {
  const wanted = { scenario: 'flip', speed: 0.5, overrides: { controller: { u_max: 6 } } };
  assert.deepEqual(linkedStart(wanted, names), { ...wanted, warning: null });
});

test('an unknown scenario: hover without the link\'s edits, and a warning', () => {
  assert.deepEqual(linkedStart({ scenario: 'loop', speed: 2, overrides: { horizon: 9 } }, names), {
    scenario: 'hover', speed: 2, overrides: {}, warning: 'Unknown scenario "loop" in the link; showing hover.',
  });
});
