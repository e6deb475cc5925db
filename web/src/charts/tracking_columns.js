// The tracking chart's columns (plots.js): each step's distance in the plane from the plan in
// force at that step and from the reference. Both come from what the page already holds: the
// frames' z and z_des, and the plan events' paths by start step (replay/plan_history.js). The
// server's tracking_error says the same about the plan, but only in status events, once a second.
// (live/tracking.js's referenceError is the same distance for one step; charts import nothing of live.)

/** The distance (m) of step i of `log` from its reference, or null (a step without one: null). */
function fromReference(log, i) {
  const [xDes, yDes] = [log.zDes[0][i], log.zDes[2][i]];
  if (xDes === null || yDes === null) return null;
  return Math.hypot(log.z[0][i] - xDes, log.z[2][i] - yDes);
}

/**
 * Step i's distance (m) from the plan planAt(n) gives for its step n ({from, z}: row k of z is
 * step from + k), or null: no plan kept, or the step is past the plan's end.
 */
function fromPlan(log, i, planAt) {
  const plan = planAt?.(log.n[i]);
  const row = plan?.z[log.n[i] - plan.from];
  if (!row) return null;
  return Math.hypot(log.z[0][i] - row[0], log.z[2][i] - row[2]);
}

/** [from plan, from reference] for the steps of `log` from index i0 on. planAt: null for a saved run (no plans). */
export function trackingColumns(log, i0, planAt) {
  const plan = [];
  const ref = [];
  for (let i = i0; i < log.length; i += 1) {
    plan.push(fromPlan(log, i, planAt));
    ref.push(fromReference(log, i));
  }
  return [plan, ref];
}

const referenceCache = new WeakMap(); // log → {version, column}: a pin's log never changes

/** The distance from the reference over the whole of `log` (a pin's line over the chart), kept
 *  until the log changes: the overlay asks for it at every draw, twice (its extent, its line). */
export function referenceColumn(log) {
  const kept = referenceCache.get(log);
  if (kept && kept.version === log.version) return kept.column;
  const column = trackingColumns(log, 0, null)[1];
  referenceCache.set(log, { version: log.version, column });
  return column;
}
