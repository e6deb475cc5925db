// The steps received from the server, kept columnar (uPlot's shape) and free of duplicates.

export const STATE_NAMES = ['x', 'vx', 'y', 'vy', 'theta', 'omega'];
export const CONTROL_NAMES = ['u1', 'u2'];

// One hour of steps at dt = 0.01 s; older steps are dropped beyond this so a looping session
// left open cannot eat the tab's memory.
const MAX_STEPS = 360_000;

function lowerBound(sorted, value) {
  let lo = 0;
  let hi = sorted.length;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (sorted[mid] < value) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

export class RunLog {
  constructor() {
    this.clear();
  }

  clear() {
    this.restartPending = false; // we asked for a reset and its steps are not here yet
    this.replaying = false; // the stream just (re)opened and may repeat steps we hold
    this.n = [];
    this.t = [];
    this.z = STATE_NAMES.map(() => []);
    this.u = CONTROL_NAMES.map(() => []);
    this.zDes = STATE_NAMES.map(() => []);
    this.dropped = 0; // steps the server skipped for us (slow client)
    this.duplicates = 0; // steps received twice (reconnects) and ignored
    this.unaskedRestarts = 0; // the run started over without our reset (a loop)
    this.version = (this.version ?? 0) + 1; // bumps on every change, so views redraw lazily
    this.epoch = (this.epoch ?? 0) + 1; // bumps whenever the run starts over (cleared, reset, loop)
  }

  get length() {
    return this.n.length;
  }

  get last() {
    const i = this.n.length - 1;
    if (i < 0) return null;
    return {
      n: this.n[i],
      t: this.t[i],
      z: this.z.map((c) => c[i]),
      u: this.u.map((c) => c[i]),
      zDes: this.zDes.map((c) => c[i]),
    };
  }

  /** Call when the stream (re)opens: the server may replay steps we already hold. */
  expectReplay() {
    this.replaying = true;
  }

  /**
   * Appends a frame's steps. On a live stream steps only move forward, so a step n at or below
   * the newest one means the run started over (reset, or on_end: loop) and the log restarts from
   * it. Right after a (re)connection the server may replay steps we hold (a new stream starts at
   * step 0 of the run): those (the same n, t, z and u) are skipped until the stream passes our
   * newest step. A step that differs is a run we do not hold (a reset while we were away): the
   * log restarts from it.
   */
  add(frame) {
    this.dropped += frame.dropped ?? 0;
    for (const step of frame.steps) {
      const lastN = this.n.length ? this.n[this.n.length - 1] : -1;
      if (step.n <= lastN) {
        const i = lowerBound(this.n, step.n);
        if (this.replaying && this.holds(i, step)) {
          this.duplicates++;
          continue;
        }
        this.truncate(i);
        this.epoch++;
        if (!this.restartPending) this.unaskedRestarts++; // on_end: loop, or a reset from elsewhere
        this.restartPending = false;
      }
      this.replaying = false;
      this.push(step);
    }
    if (this.n.length > MAX_STEPS) this.dropFront(this.n.length - MAX_STEPS);
    this.version++;
  }

  /** Is `step` the one at index i, value for value? (The server's numbers round-trip exactly.) */
  holds(i, step) {
    return this.n[i] === step.n && this.t[i] === step.t
      && this.z.every((c, k) => c[i] === step.z[k])
      && this.u.every((c, k) => c[i] === (step.u?.[k] ?? null));
  }

  push(step) {
    this.n.push(step.n);
    this.t.push(step.t);
    for (let k = 0; k < 6; k++) {
      this.z[k].push(step.z[k]);
      this.zDes[k].push(step.z_des?.[k] ?? null);
    }
    // The last step of a finite run has no control; keep the columns aligned with nulls.
    for (let k = 0; k < 2; k++) this.u[k].push(step.u?.[k] ?? null);
  }

  /** Call before sending a reset; afterResetAnswered then knows whether its steps came yet. */
  markRestart() {
    this.restartPending = true;
  }

  /**
   * The reset's answer says the server is at `step`. If no step of the new run arrived yet (a
   * paused session may send none) and we hold later steps, they belong to the old run: clear.
   */
  afterResetAnswered(step) {
    const lastN = this.n.length ? this.n[this.n.length - 1] : -1;
    const stale = this.restartPending && step < lastN;
    this.restartPending = false;
    if (stale) this.clear();
    return stale;
  }

  columns() {
    return [this.n, this.t, ...this.z, ...this.u, ...this.zDes];
  }

  truncate(i) {
    for (const c of this.columns()) c.length = i;
  }

  dropFront(count) {
    for (const c of this.columns()) c.splice(0, count);
  }

  /** Index of the first step with t >= tMin (for a rolling window). */
  indexAtTime(tMin) {
    return lowerBound(this.t, tMin);
  }
}
