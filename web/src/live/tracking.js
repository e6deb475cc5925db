// How well the vehicle follows its plan, as the server judges it (`tracking` and `tracking_error`
// in status events and the session view; absent from servers before issue 9): the words on the
// status pill, and the one notice per episode when the vehicle is lost.
import { formatMetres } from '../core/format.js';

const WORDS = { on_plan: 'on plan', off_plan: 'off plan', lost: 'lost' };

/**
 * The distance (m) in the plane from the vehicle z to the reference zDes of a step, or null. The
 * server's tracking_error is from the flying plan: an LQR plan is re-drawn from the vehicle, so a
 * vehicle 95 m from its reference can be 0.00 m from its plan (issue 30).
 */
export function referenceError(z, zDes) {
  const xy = [z?.[0], z?.[2], zDes?.[0], zDes?.[2]];
  if (!xy.every(Number.isFinite)) return null; // a step without its reference (null: Number(null) is 0)
  return Math.hypot(xy[0] - xy[2], xy[1] - xy[3]);
}

const finite = (v) => (Number.isFinite(v) ? v : null);

/**
 * The pill's words: "on plan 0.04 m · ref 0.64 m" (from the plan, then from the reference);
 * lost, the larger distance and what from ("lost 95 m from ref"); '' when the server does not say.
 * run: {tracking, tracking_error (m, the server's), referenceError (m, the page's, or absent)}.
 */
export function trackingText({ tracking, tracking_error: error, referenceError: refError }) {
  if (!WORDS[tracking]) return '';
  const [plan, ref] = [finite(error), finite(refError)];
  if (tracking === 'lost') {
    if (ref !== null && (plan === null || ref > plan)) return `lost ${formatMetres(ref)} from ref`;
    return plan === null ? 'lost' : `lost ${formatMetres(plan)} from plan`;
  }
  const words = plan === null ? WORDS[tracking] : `${WORDS[tracking]} ${formatMetres(plan)}`;
  return ref === null ? words : `${words} · ref ${formatMetres(ref)}`;
}

// What to try when a controller lost the vehicle.
const ADVICE = {
  lqr: 'LQR cannot fly this reference; try iLQR or MPC, or reset',
  tvlqr: 'TV-LQR cannot bring it back this far from its reference; try iLQR or MPC, or reset',
  ilqr: 'the iLQR plan was made from the start and is not re-planned; try MPC, which re-plans from where the vehicle is, or reset',
  mpc: 'MPC did not bring it back; try a longer horizon, more iterations or fewer delay steps, or reset',
};

const HOLDING_ADVICE = 'past the horizon the hold LQR flies whatever the controller, and nothing re-plans; reset (r) to fly again';

/**
 * The notice for a lost vehicle flown by `controller`: run is the status (tracking_error, status)
 * with the page's referenceError. It names the larger of the two distances, as the pill does.
 */
export function lostMessage(controller, { tracking_error: error, referenceError: refError, status }) {
  const [plan, ref] = [finite(error), finite(refError)];
  const holding = status === 'holding' ? ' while holding the final target' : '';
  // Past the horizon the server flies its hold LQR whatever the controller and re-plans nothing.
  const advice = status === 'holding' ? HOLDING_ADVICE : ADVICE[controller] ?? 'try another controller, or reset';
  if (ref !== null && (plan === null || ref > plan)) return `The vehicle left its reference by ${formatMetres(ref)}${holding}: ${advice}`;
  const by = plan === null ? '' : ` by ${formatMetres(plan)}`;
  return `The vehicle left its plan${by}${holding}: ${advice}`;
}

/** Nothing announced yet: a new session or a reset. */
export const newEpisode = () => ({ step: -1, announced: false });

/**
 * A status event `run` (or a session view) arrived. Returns {watch, lost}: lost is the notice to
 * show the first time in an episode that the server calls the vehicle lost, else null. A step below the last one seen means
 * the run started over (a reset, or on_end: loop): a new episode.
 */
export function watchTracking(watch, run, controller) {
  const restarted = run.step < watch.step;
  const announced = restarted ? false : watch.announced;
  const lost = run.tracking === 'lost' && !announced;
  return {
    watch: { step: run.step, announced: announced || lost },
    lost: lost ? lostMessage(controller, run) : null,
  };
}
