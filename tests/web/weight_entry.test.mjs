import { test } from 'node:test';
import assert from 'node:assert/strict';
import { parseWeight, weightText } from '../../web/src/panel/weight_entry.js';

test('a typed weight keeps every digit, in plain or exponent notation', () => {
  assert.deepEqual(parseWeight('123.456', { allowZero: false }), { value: 123.456 });
  assert.deepEqual(parseWeight(' 2.5e-4 ', { allowZero: false }), { value: 2.5e-4 });
  assert.deepEqual(parseWeight('.5', { allowZero: true }), { value: 0.5 });
  assert.deepEqual(parseWeight('1E3', { allowZero: true }), { value: 1000 });
});

test('Q may be 0, R may not; neither may be negative', () => {
  assert.deepEqual(parseWeight('0', { allowZero: true }), { value: 0 });
  assert.match(parseWeight('0', { allowZero: false }).error, /> 0/);
  assert.match(parseWeight('-1', { allowZero: true }).error, /≥ 0/);
  assert.match(parseWeight('-0.5', { allowZero: false }).error, /> 0/);
});

test('what Number() would read but a weight box must refuse', () => {
  for (const text of ['', '  ', '0x10', 'abc', '1,5', '1e', 'Infinity', 'NaN', '1 2']) {
    assert.ok(parseWeight(text, { allowZero: true }).error, `"${text}" refused`);
  }
  assert.match(parseWeight('1e999', { allowZero: true }).error, /too large/);
});

test('the box shows up to six significant digits, and no trailing zeros', () => {
  assert.equal(weightText(100), '100');
  assert.equal(weightText(0.001), '0.001');
  assert.equal(weightText(123.456789), '123.457');
  assert.equal(weightText(2.5e-7), '2.5e-7');
});
