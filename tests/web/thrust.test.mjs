// Hover thrust against the model: its constants and its vertical dynamics in include/quadlab/model.hpp.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import { test } from 'node:test';
import { firstValue, hoverThrust, negativeThrust, negativeThrustText, thrustLines } from '../../web/src/scene/thrust.js';

const header = fs.readFileSync(new URL('../../include/quadlab/model.hpp', import.meta.url), 'utf8');
const constant = (name) => Number(header.match(new RegExp(`double ${name} = ([0-9.]+);`))[1]);

// v̇y = (u1 + u2)·cos θ / m − g (model.hpp, f(z, u)); at hover θ = 0.
const verticalAcceleration = ({ mass, gravity }, u1, u2, theta = 0) => ((u1 + u2) * Math.cos(theta)) / mass - gravity;

test('the default model hovers at 0.6 · 9.81 / 2 = 2.943 N per rotor (worked by hand)', () => {
  assert.equal(constant('mass'), 0.6);
  assert.equal(constant('gravity'), 9.81);
  assert.ok(Math.abs(hoverThrust({ mass: 0.6, gravity: 9.81 }) - 2.943) < 1e-12);
});

test('hover thrust on both rotors holds the model still vertically, for any mass and gravity', () => {
  const models = [{ mass: constant('mass'), gravity: constant('gravity') }, { mass: 2, gravity: 1.62 }, { mass: 0.05, gravity: 0 }];
  for (const model of models) {
    const u = hoverThrust(model);
    assert.ok(Math.abs(verticalAcceleration(model, u, u)) < 1e-12, `v̇y at hover for ${JSON.stringify(model)}`);
  }
});

test('the thrust lines of a spec: hover, and a limit pair shown by its u1 entry', () => {
  const spec = { model: { mass: 1, gravity: 10 }, controller: { u_min: [1, 2], u_max: 6 } };
  assert.deepEqual(thrustLines(spec), { hover: 5, uMin: 1, uMax: 6 });
  assert.deepEqual(thrustLines({ model: { mass: 1, gravity: 10 }, controller: { u_min: null, u_max: [null, 4] } }), { hover: 5, uMin: null, uMax: null });
  assert.deepEqual(thrustLines(null), { hover: null, uMin: null, uMax: null });
  assert.equal(firstValue(3), 3);
});

test('negative thrust in a plan: the steps that ask for it and the most negative value', () => {
  assert.equal(negativeThrust({ u: [[2.9, 2.9], [0, 3]] }), null, 'zero is allowed');
  assert.equal(negativeThrust(null), null);
  assert.equal(negativeThrust({ u: [] }), null);
  const found = negativeThrust({ u: [[3, 3], [-1, 2], [4, -5.7], [2, 2]] });
  assert.deepEqual(found, { steps: 2, least: -5.7 });
  const text = negativeThrustText(found);
  assert.equal(text, 'Rotors cannot push down: 2 steps of this plan ask for negative thrust (down to -5.7 N).');
  assert.match(negativeThrustText({ steps: 1, least: -0.04 }), /1 step of/);
});
