// A run's comparison figures as the table shows them. The server defines them once
// (include/quadlab/compare.hpp: `comparison_row`, `flown_row`) and sends them: a live run's from
// GET /api/sessions/{id}/metrics, a compared or re-flown one's in POST /api/compare's `table`.
// This only renames the fields to the table's keys.

/** {steps, cost, maxPositionError, rmsPositionError, maxAbsU, saturatedSteps, settleTime}; null without a row. */
export function figuresOf(row, steps) {
  if (!row) return null;
  return {
    steps,
    cost: row.cost,
    maxPositionError: row.max_position_error,
    rmsPositionError: row.rms_position_error,
    maxAbsU: row.max_abs_u,
    saturatedSteps: row.saturated_steps,
    settleTime: row.settle_time,
  };
}

/** How many of the run's steps a row scores: up to the last one the log holds, at most step N. */
export function stepsToScore(log, horizon) {
  if (!log.length) return 0;
  return Math.min(log.n[log.length - 1], horizon) + 1; // n only grows within a run
}
