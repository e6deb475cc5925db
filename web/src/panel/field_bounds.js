// What the server takes for each field the panel's sliders edit, from docs/API.md ("Ranges") and
// the OpenAPI document (GET /api/openapi.json: minimum, maximum, integer), and the check of a
// typed value against it. A value outside is refused with the field's name; lil-gui would
// otherwise clamp it to the slider and snap it to the slider's step without a word (issue 30).

const STATE = 1e6; // states and targets within ±1e6
const MAX_HORIZON = 100000; // kMaxHorizon
// A seed is an integer in [0, 2⁶⁴); a JS number is exact only up to 2⁵³ − 1.
const MAX_SEED = Number.MAX_SAFE_INTEGER;

/** params key → {field (spec path), min, max, integer}; the sliders span at most [min, max]. */
export const BOUNDS = {
  magnitude: { field: 'disturbance.magnitude', min: 0, max: STATE },
  period: { field: 'disturbance.period_steps', min: 1, max: Infinity, integer: true }, // a C++ int: the server says past it
  seed: { field: 'disturbance.seed', min: 0, max: MAX_SEED, integer: true },
  mpc_horizon: { field: 'controller.mpc.horizon', min: 0, max: MAX_HORIZON, integer: true },
  mpc_replan_every: { field: 'controller.mpc.replan_every', min: 1, max: MAX_HORIZON, integer: true },
  mpc_max_iterations: { field: 'controller.mpc.max_iterations', min: 1, max: 1000, integer: true },
  mpc_delay_steps: { field: 'controller.mpc.delay_steps', min: 0, max: MAX_HORIZON, integer: true },
  targetX: { field: 'target x', min: -STATE, max: STATE },
  targetY: { field: 'target y', min: -STATE, max: STATE },
  targetTheta: { field: 'target θ', min: -STATE, max: STATE },
  uMin: { field: 'controller.u_min', min: -Infinity, max: Infinity },
  uMax: { field: 'controller.u_max', min: -Infinity, max: Infinity },
};

// Plain decimal notation only: Number('') is 0, Number('0x10') is 16, Number(' ') is 0.
const DECIMAL = /^[+-]?(\d+\.?\d*|\.\d+)(e[+-]?\d+)?$/i;

const range = ({ min, max }) => (max === Infinity ? `≥ ${min}` : min === -Infinity ? `≤ ${max}` : `in [${min}, ${max}]`);

/**
 * The value typed in `text` for a field of `bound` ({field, min, max, integer}), or why the
 * server would not take it. Returns {value} or {error} (the error names the field).
 */
export function parseBounded(text, bound) {
  const trimmed = String(text).trim();
  const refuse = (why) => ({ error: `${bound.field}: ${why}` });
  if (!DECIMAL.test(trimmed)) return refuse(`"${trimmed}" is not a number`);
  const value = Number(trimmed);
  if (!Number.isFinite(value)) return refuse(`${trimmed} is not a finite number`);
  if (bound.integer && !Number.isInteger(value)) return refuse(`${trimmed} is not a whole number`);
  if (value < bound.min || value > bound.max) {
    const kind = bound.integer ? 'a whole number' : 'a number';
    return refuse(`${trimmed} is outside what the server takes (${kind} ${range(bound)})`);
  }
  return { value };
}

/**
 * Thrust limits with u min above u max, `typed` ('u_min' or 'u_max') being the one just typed:
 * refused even while the limits are off (turning them on would be). Null when they are in order.
 */
export function limitsError(uMin, uMax, typed = 'u_min') {
  if (!(uMin > uMax)) return null;
  const why = typed === 'u_min' ? `${uMin} N is above u max (${uMax} N)` : `${uMax} N is below u min (${uMin} N)`;
  return `controller.${typed}: ${why}; the server takes u_min ≤ u_max only`;
}
