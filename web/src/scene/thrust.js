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

/**
 * Negative thrust in a plan (plan.u: [[u1, u2] per step], N): rotors cannot push down, so an
 * unconstrained solve asking for it flies something no real vehicle can. Returns
 * {steps, least} — how many steps ask for u < 0 on either rotor and the most negative value —
 * or null when none does.
 */
export function negativeThrust(plan) {
  let steps = 0;
  let least = 0;
  for (const u of plan?.u ?? []) {
    const low = Math.min(...u.filter(Number.isFinite));
    if (low < 0) {
      steps++;
      least = Math.min(least, low);
    }
  }
  return steps ? { steps, least } : null;
}

/** The warning's words for negativeThrust's answer (its button turns the limits on). */
export const negativeThrustText = ({ steps, least }) =>
  `Rotors cannot push down: ${steps} step${steps === 1 ? '' : 's'} of this plan ask for negative thrust (down to ${least.toFixed(1)} N).`;
