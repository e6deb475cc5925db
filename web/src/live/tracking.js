// How well the vehicle follows its plan, as the server judges it (`tracking` and `tracking_error`
// in status events and the session view; absent from servers before issue 9): the words on the
// status pill, and the one notice per episode when the vehicle is lost.
import { formatMetres } from '../core/format.js';

const WORDS = { on_plan: 'on plan', off_plan: 'off plan', lost: 'lost' };

/** "on plan 0.04 m", or '' when the server does not say. */
export function trackingText({ tracking, tracking_error: error }) {
  if (!WORDS[tracking]) return '';
  return Number.isFinite(error) ? `${WORDS[tracking]} ${formatMetres(error)}` : WORDS[tracking];
}

// What to try when a controller lost the vehicle.
const ADVICE = {
  lqr: 'LQR cannot fly this reference; try iLQR or MPC, or reset',
  tvlqr: 'TV-LQR cannot bring it back this far from its reference; try iLQR or MPC, or reset',
  ilqr: 'the iLQR plan was made from the start and is not re-planned; try MPC, which re-plans from where the vehicle is, or reset',
  mpc: 'MPC did not bring it back; try a longer horizon, more iterations or fewer delay steps, or reset',
};

/** The notice for a lost vehicle flown by `controller`, `error` metres from its plan. */
export function lostMessage(controller, error, status) {
  const by = Number.isFinite(error) ? ` by ${formatMetres(error)}` : '';
  const holding = status === 'holding' ? ' while holding the final target' : '';
  const advice = ADVICE[controller] ?? 'try another controller, or reset';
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
    lost: lost ? lostMessage(controller, run.tracking_error, run.status) : null,
  };
}
