// The thrust lines of the thrust chart, from the spec: hover and the panel's limits.

/** A limit as one number: the panel edits both rotors together, so a pair shows its u1 entry. */
export const firstValue = (v) => (Array.isArray(v) ? v[0] : v);

/** Per-rotor hover thrust u* = m·g/2 (N): both rotors together carry the weight, with no torque. */
export const hoverThrust = ({ mass, gravity }) => (mass * gravity) / 2;

/** {hover, uMin, uMax} in N for a resolved spec; null where the spec (or a limit) is absent. */
export function thrustLines(spec) {
  const ctl = spec?.controller;
  return {
    hover: spec?.model ? hoverThrust(spec.model) : null,
    uMin: firstValue(ctl?.u_min ?? null),
    uMax: firstValue(ctl?.u_max ?? null),
  };
}
