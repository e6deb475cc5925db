// A run's comparison figures from its recorded steps, with the server's definitions
// (include/quadlab/simulate.hpp `evaluate`, problem.hpp, compare.hpp `comparison_row`), so a live
// run's row and a pinned one's are computed alike and match POST /api/compare's `table`:
//   cost   J = Σ_{n<N} ½(z̄ᵀQₙz̄ + ūᵀRū) + ½ z̄_Nᵀ Q_N z̄_N, z̄ = z − z_des, ū = u − m·g/2
//   max and RMS of ‖(x, y) − (x, y)_des‖ over the steps; max |u| over both rotors;
//   saturated steps: a rotor within 1e-9 N of a limit; settle time: the first t from which the
//   position error stays within 0.1 m to the end (null when the last step is outside).
// Only the steps 0..N of the spec's horizon count (a live run holding past N flies on).

export const SETTLE_TOLERANCE = 0.1; // m, as the server's kSettleTolerance
const AT_LIMIT = 1e-9;

const limit = (v, none) => (v === null || v === undefined ? none : v);
// A thrust limit is one number for both rotors (the panel's edits) or one per rotor (the server's).
const perRotor = (v, none) => (Array.isArray(v) ? v : [v, v]).map((x) => limit(x, none));

// Q_n: the schedule segment covering step n (the last one also covers n = N), else Q.
function weightAt(controller, n, N) {
  const s = (controller.schedule ?? []).find((seg) => (seg.from <= n && n < seg.to) || (n === N && seg.to === N));
  return s ? s.Q : controller.Q;
}

function quadratic(dz, q) {
  let sum = 0;
  for (let k = 0; k < q.length; k++) sum += dz[k] * q[k] * dz[k];
  return sum;
}

const column = (cols, i) => cols.map((c) => c[i]);
const sub = (a, b) => a.map((v, k) => v - b[k]);

function positionErrors(log, end) {
  const e2 = [];
  for (let i = 0; i < end; i++) {
    const dx = log.z[0][i] - log.zDes[0][i];
    const dy = log.z[2][i] - log.zDes[2][i];
    e2.push(dx * dx + dy * dy);
  }
  return e2;
}

function cost(log, spec, end) {
  const { controller, horizon: N } = spec;
  const hover = (spec.model.mass * spec.model.gravity) / 2;
  let J = 0;
  for (let i = 0; i < end; i++) {
    const n = log.n[i];
    const dz = sub(column(log.z, i), column(log.zDes, i));
    const q = weightAt(controller, n, N);
    if (n === N) {
      J += 0.5 * quadratic(dz, q);
    } else if (log.u[0][i] !== null) {
      const du = column(log.u, i).map((u) => u - hover);
      J += 0.5 * (quadratic(dz, q) + quadratic(du, controller.R));
    }
  }
  return J;
}

function controls(log, spec, end) {
  const uMin = perRotor(spec.controller.u_min, -Infinity);
  const uMax = perRotor(spec.controller.u_max, Infinity);
  let lo = Infinity;
  let hi = -Infinity;
  let saturated = 0;
  for (let i = 0; i < end; i++) {
    if (log.u[0][i] === null || log.n[i] >= spec.horizon) continue;
    const u = column(log.u, i);
    lo = Math.min(lo, u[0], u[1]);
    hi = Math.max(hi, u[0], u[1]);
    if (u.some((v, k) => v - uMin[k] <= AT_LIMIT || uMax[k] - v <= AT_LIMIT)) saturated++;
  }
  const maxAbsU = lo === Infinity ? 0 : Math.max(Math.abs(lo), Math.abs(hi));
  return { maxAbsU, saturatedSteps: saturated };
}

function settleTime(log, e2, end) {
  let t = null;
  for (let i = end - 1; i >= 0; i--) {
    if (!(Math.sqrt(e2[i]) <= SETTLE_TOLERANCE)) break;
    t = log.t[i];
  }
  return t;
}

/**
 * log: a RunLog (or anything with n, t, z, u, zDes columns); spec: the resolved spec it flew.
 * Returns {steps, cost, maxPositionError, rmsPositionError, maxAbsU, saturatedSteps, settleTime};
 * null for an empty log.
 */
export function runMetrics(log, spec) {
  let end = 0;
  while (end < log.length && log.n[end] <= spec.horizon) end++;
  if (!end) return null;
  const e2 = positionErrors(log, end);
  return {
    steps: end,
    cost: cost(log, spec, end),
    maxPositionError: Math.sqrt(e2.reduce((m, v) => Math.max(m, v), 0)),
    rmsPositionError: Math.sqrt(e2.reduce((s, v) => s + v, 0) / end),
    ...controls(log, spec, end),
    settleTime: settleTime(log, e2, end),
  };
}
