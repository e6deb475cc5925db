import { test } from 'node:test';
import assert from 'node:assert/strict';
import { keyCommand, typing } from '../../web/src/live/keys.js';

const key = (k, extra = {}) => ({ key: k, target: { tagName: 'BODY' }, ...extra });

test('space pauses a flying run and resumes a paused one', () => {
  assert.equal(keyCommand(key(' '), 'running'), 'pause');
  assert.equal(keyCommand(key(' '), 'holding'), 'pause');
  assert.equal(keyCommand(key(' '), 'paused'), 'resume');
  assert.equal(keyCommand(key(' ', { repeat: true }), 'running'), null, 'a held space does not toggle on and off');
});

test('→ steps only while paused; r resets', () => {
  assert.equal(keyCommand(key('ArrowRight'), 'paused'), 'step');
  assert.equal(keyCommand(key('ArrowRight'), 'running'), null);
  assert.equal(keyCommand(key('r'), 'running'), 'reset');
  assert.equal(keyCommand(key('R'), 'paused'), 'reset');
  assert.equal(keyCommand(key('x'), 'running'), null);
});

test('no shortcut while typing in a field or with a modifier (ctrl+r reloads)', () => {
  for (const tagName of ['INPUT', 'TEXTAREA', 'SELECT']) {
    assert.equal(keyCommand(key(' ', { target: { tagName } }), 'running'), null, tagName);
    assert.equal(keyCommand(key('r', { target: { tagName } }), 'running'), null, tagName);
  }
  assert.equal(keyCommand(key('r', { target: { tagName: 'DIV', isContentEditable: true } }), 'running'), null);
  assert.equal(keyCommand(key('r', { ctrlKey: true }), 'running'), null);
  assert.equal(keyCommand(key('r', { metaKey: true }), 'running'), null);
  assert.equal(typing(null), false);
});

test('while replaying: space plays or pauses, ← and → step; typing and modifiers are left alone', async () => {
  const { replayKey } = await import('../../web/src/live/keys.js');
  assert.equal(replayKey(key(' ')), 'toggle');
  assert.equal(replayKey(key(' ', { repeat: true })), null);
  assert.equal(replayKey(key('ArrowRight')), 'forward');
  assert.equal(replayKey(key('ArrowLeft')), 'back');
  assert.equal(replayKey(key('r')), null, 'r stays the live reset (keyCommand)');
  assert.equal(replayKey(key(' ', { target: { tagName: 'INPUT' } })), null);
  assert.equal(replayKey(key('ArrowRight', { ctrlKey: true })), null);
});
