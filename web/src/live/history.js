// The solver charts' series, columnar for uPlot: cost per iteration of the newest solve, and
// solve time and iterations per re-plan. `version` bumps on every update so the charts redraw lazily.

export const emptyCost = (version) => ({ version, revision: null, iterations: [], costs: [] });
export const emptySolves = (version) => ({ version, n: [], ms: [], iterations: [], last: null });
export const MAX_REPLANS = 600;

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
 * The re-plan chart after `plan` arrived, `previous` being the plan before it (or null): one point
 * per re-plan (x = its count since the session started), its solve time (ms) and iterations.
 * A plan resent for the newest re-plan (same revision and start step: a reconnect) replaces its
 * point; a re-announced solve (a speed-only PATCH) or an older revision than the newest adds
 * nothing. An MPC session re-plans under one revision, each time from a later start step.
 * Only the newest MAX_REPLANS points are kept (MPC re-plans up to ~30 times a second).
 */
export function addSolve(solves, plan, previous) {
  const version = solves.version + 1;
  const { revision, start_step: startStep = null } = plan;
  const { solve_ms: time = null, iterations = null } = plan.solver;
  const last = solves.last;
  if (last && last.revision === revision && last.startStep === startStep) {
    return { ...solves, version, ms: [...solves.ms.slice(0, -1), time], iterations: [...solves.iterations.slice(0, -1), iterations] };
  }
  const reannounced = previous && previous.start_step === plan.start_step && sameSolve(previous.solver, plan.solver);
  if (reannounced || (last && last.revision > revision)) return { ...solves, version };
  const cut = Math.max(0, solves.n.length + 1 - MAX_REPLANS);
  return {
    version,
    n: [...solves.n.slice(cut), (solves.n.at(-1) ?? 0) + 1],
    ms: [...solves.ms.slice(cut), time],
    iterations: [...solves.iterations.slice(cut), iterations],
    last: { revision, startStep },
  };
}
