// The solver charts' series, columnar for uPlot: cost per iteration of the newest solve, and
// solve time per plan revision. `version` bumps on every update so the charts redraw lazily.

export const emptyCost = (version) => ({ version, revision: null, iterations: [], costs: [] });
export const emptySolves = (version) => ({ version, revisions: [], ms: [] });

// A speed-only PATCH re-announces the flying plan under a new revision: that is not a new solve.
const sameSolve = (a, b) => Boolean(a) && a.cost === b.cost && a.solve_ms === b.solve_ms && a.iterations === b.iterations;

/** The cost chart for a plan: its solve's whole cost history, under the plan's revision. */
export function costOfPlan(cost, plan) {
  const history = plan.solver.cost_history ?? [];
  return { version: cost.version + 1, revision: plan.revision, iterations: history.map((_, i) => i), costs: history };
}

/** The cost chart after a live iLQR iteration; another revision, or an iteration not after the last, starts over. */
export function addIteration(cost, { revision, iteration, cost: value }) {
  const again = revision !== cost.revision || iteration <= (cost.iterations.at(-1) ?? -1);
  const base = again ? emptyCost(cost.version) : cost;
  return { version: cost.version + 1, revision, iterations: [...base.iterations, iteration], costs: [...base.costs, value] };
}

/**
 * The solve-time chart after `plan` arrived, `previous` being the plan before it (or null).
 * One point per revision: a plan resent for the newest revision (a reconnect) replaces its time;
 * a re-announced solve or an older revision than the newest adds nothing.
 */
export function addSolve(solves, plan, previous) {
  const { revisions, ms } = solves;
  const version = solves.version + 1;
  const time = plan.solver.solve_ms;
  if (revisions.at(-1) === plan.revision) return { version, revisions, ms: [...ms.slice(0, -1), time] };
  if (sameSolve(previous?.solver, plan.solver) || revisions.at(-1) > plan.revision) return { ...solves, version };
  return { version, revisions: [...revisions, plan.revision], ms: [...ms, time] };
}
