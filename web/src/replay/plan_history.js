// The plans the live run flew, each from the step it began at (the plan event's start_step), so a
// replay of the live run shows the plan in force at the shown step. A plan supersedes any kept one
// that would have begun at or after its own start (those never flew past it). MPC re-plans every
// step, so only the newest MAX_PLANS are kept; older steps then show no plan.

export const MAX_PLANS = 600;

export class PlanHistory {
  constructor() {
    this.entries = []; // {from, revision, z}, `from` rising
  }

  /** A plan event: {revision, start_step, z}. A plan with no path (a hold LQR) is not kept. */
  add(plan) {
    if (!plan.z?.length) return;
    const from = Math.max(0, plan.start_step ?? 0);
    while (this.entries.length && this.entries[this.entries.length - 1].from >= from) this.entries.pop();
    this.entries.push({ from, revision: plan.revision, z: plan.z });
    if (this.entries.length > MAX_PLANS) this.entries.splice(0, this.entries.length - MAX_PLANS);
  }

  /** A new session: none of the old one's plans. */
  clear() {
    this.entries = [];
  }

  /** The run started over (a reset or on_end: loop): the newest plan flies from its step 0. */
  restart() {
    const newest = this.entries.at(-1);
    this.entries = newest ? [{ ...newest, from: 0 }] : [];
  }

  /** The plan in force at step n ({from, revision, z}), or null if none kept began by then. */
  at(n) {
    let lo = 0;
    let hi = this.entries.length; // the first entry with from > n
    while (lo < hi) {
      const mid = (lo + hi) >> 1;
      if (this.entries[mid].from <= n) lo = mid + 1;
      else hi = mid;
    }
    return lo > 0 ? this.entries[lo - 1] : null;
  }
}
