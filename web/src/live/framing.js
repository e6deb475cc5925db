// When the live view frames the run again by itself, and what it frames: a reset, a controller or
// scenario change, and the end of a lost episode bring the reference and the vehicle back into
// view, however far a lost vehicle's plan made the view grow (issue 30). Pure.
import { specBounds } from '../scene/bounds.js';
import { union } from '../scene/view_fit.js';

/** The one-point box [x, y, x, y] of state z, or null without a finite position. */
export const pointBox = (z) => (Number.isFinite(z?.[0]) && Number.isFinite(z?.[2]) ? [z[0], z[2], z[0], z[2]] : null);

/** The reference, the start and the targets (specBounds), with the vehicle at z when given. */
export const homeBox = (spec, z) => union(spec && specBounds(spec), pointBox(z)) ?? [-1, -1, 1, 1];

/**
 * Did the status `run` end the lost episode `before` (the previous status) was in: lost then, and
 * now not lost, or the run started over (its step went back: a reset or a loop).
 */
export const lostEnded = (before, run) => before?.tracking === 'lost' && (run.tracking !== 'lost' || run.step < before.step);

/**
 * A controller change past the horizon: the server flies the hold law (LQR at the final target)
 * whatever the controller, and re-plans nothing until a reset. The words that say so.
 */
export const holdingChangeText = (type) =>
  `${type} is set, but the run is past its horizon (holding): nothing re-plans and the hold LQR keeps flying the final target. Re-plan needs a reset (r).`;
