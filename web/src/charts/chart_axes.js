// Pure pieces of the charts' axes: tick text, the re-plan axis range, and the note shown in the
// cost chart's place for controllers that do not iterate.

/**
 * Tick text with a leading zero and as many decimals as the tick step needs: [0.025, 0.05, 0.075]
 * → ['0.025', '0.050', '0.075'] (uPlot's default would print ".075"). values: the ticks (null allowed).
 */
export function fixedTicks(values) {
  const decimals = Math.max(0, ...values.filter(Number.isFinite).map(decimalsOf));
  return values.map((v) => (Number.isFinite(v) ? v.toFixed(decimals) : ''));
}

// The fewest decimals (at most 6) that write v exactly, up to float noise.
function decimalsOf(v) {
  for (let d = 0; d < 6; d++) {
    const scaled = v * 10 ** d;
    if (Math.abs(scaled - Math.round(scaled)) < 1e-6 * Math.max(1, Math.abs(scaled))) return d;
  }
  return 6;
}

/** The re-plan (x) axis: one past each end of the counts, never uPlot's 0…100 for a single point. */
export const replanRange = (min, max) => (Number.isFinite(min) && Number.isFinite(max) ? [Math.max(0, min - 1), max + 1] : [0, 2]);

const CLOSED_FORM = {
  lqr: 'No iterations: LQR is solved in closed form (one Riccati equation), so there is no cost per iteration to plot.',
  tvlqr: 'No iterations: TV-LQR is one backward Riccati sweep along its reference, so there is no cost per iteration to plot.',
};

const HOLDING = 'No iterations to plot: the run is past its horizon, where the hold law (LQR at the final target) flies and nothing re-plans until a reset (r).';

/**
 * The note in place of the cost chart for `controller`, or null when the chart has something to
 * show. holding: the run is past its horizon; points: the cost chart's points. An iterating
 * controller's chart is empty while holding (its re-plan there is no solve): a blank chart without
 * axes said nothing (issue 30).
 */
export function costNote(controller, { holding = false, points = 1 } = {}) {
  if (CLOSED_FORM[controller]) return CLOSED_FORM[controller];
  return holding && points === 0 ? HOLDING : null;
}
