// Replay: the timeline (timeline.js) drives the scene and the charts' cursor from a recorded run
// — the live log, which goes on recording while it is replayed, or a saved run opened from a
// file (saved_run.js). The state is replay.js's; this module draws it and runs playback.
import * as replay from './replay.js';
import * as timeline from './timeline.js';
import * as scene from '../scene/scene.js';
import * as plots from '../charts/plots.js';
import { parseSavedRun } from './saved_run.js';
import { runBounds } from '../scene/bounds.js';

let state = replay.following();
let saved = null; // {log, spec, name}: the saved run opened last
let deps = {};
let loops = 0; // the newest playback loop's number: an older loop stops
let shownPlan = null; // the plan drawn at the replayed step ({revision, from}), or null

/**
 * root: the document. d: {liveLog (RunLog), liveSpec() (the session's spec), refresh() (redraw
 * the charts), showLive() (draw the live vehicle, trail and reference again), toast(kind, text),
 * fileShown(name) (a saved run is on screen; null: no longer), planAt(n) (the live run's plan in
 * force at step n: {revision, z}, or null)}.
 */
export function init(root, d) {
  deps = d;
  timeline.init(root, {
    scrub: (index) => scrubTo(index),
    toggle,
    speed: (speed) => { state = { ...state, speed }; show(); },
    live: backToLive,
    open: openFile,
  });
  plots.onHover((t) => {
    if (state.mode === 'replay') moveTo(replay.scrubbedToTime(state, state.source, shownLog(), t));
  });
  // From live, a click on a chart replays the run from that t (hovering alone leaves live alone).
  plots.onPick((t) => {
    const source = sourceNow();
    if (logOf(source).length) moveTo(replay.scrubbedToTime({ ...state, playing: false }, source, logOf(source), t));
  });
  show();
}

export const replaying = () => state.mode === 'replay';
export const showingFile = () => state.mode === 'replay' && state.source === 'file';

/** The run the charts and the scene show while replaying ({log, spec}), or null when live. */
export function shownRun() {
  if (state.mode !== 'replay') return null;
  return state.source === 'file' ? saved : { log: deps.liveLog, spec: deps.liveSpec() };
}

// The source a scrub or a play acts on: the one replayed, or from live the live log.
const sourceNow = () => (state.mode === 'replay' ? state.source : 'live');
const logOf = (source) => (source === 'file' && saved ? saved.log : deps.liveLog);
const shownLog = () => logOf(state.source);

/** After each live frame: the scrubber follows the live run, or its range grows while replaying it. */
export function liveFrame() {
  if (state.mode === 'live' || state.source === 'live') show();
}

function moveTo(next) {
  const entering = state.mode !== 'replay' || next.source !== state.source;
  state = next;
  if (entering) {
    deps.refresh(); // whole-run charts of the replayed run
  }
  draw();
  show();
}

function scrubTo(index) {
  const source = sourceNow();
  moveTo(replay.scrubbed({ ...state, playing: false }, source, logOf(source), index));
}

/** Play or pause the replay (the ▶ button, space while replaying). */
export function toggle() {
  const log = logOf(sourceNow());
  if (!log.length) return;
  // From live, playback starts at the run's first step.
  const from = state.mode === 'replay' ? state : replay.scrubbed(state, 'live', log, 0);
  moveTo(replay.toggled(from, log));
  if (state.playing) play();
}

/** Steps the replay by `delta` steps (the keyboard's ← and →). */
export function stepBy(delta) {
  if (state.mode === 'replay') scrubTo(state.index + delta);
}

function play() {
  const loop = ++loops;
  let last = performance.now();
  const tick = (now) => {
    if (loop !== loops || !state.playing || state.mode !== 'replay') return;
    state = replay.advanced(state, shownLog(), Math.max(0, now - last));
    last = now;
    draw();
    show();
    if (state.playing) requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
}

function backToLive() {
  if (state.mode !== 'replay') return;
  const fromFile = state.source === 'file';
  state = replay.following(state.speed);
  plots.setCursorTime(null);
  scene.showGhosts(null); // live: no pinned run at a shown t
  deps.showLive(fromFile); // the live plan's path again
  deps.refresh();
  show();
}

async function openFile(file) {
  let run;
  try {
    run = parseSavedRun(await file.text(), file.name);
  } catch (err) {
    deps.toast('error', `Could not open the run: ${err.message}`);
    return;
  }
  saved = run;
  if (run.spec?.model?.arm) scene.setVehicleModel(run.spec.model.arm);
  if (run.spec) scene.showReference(run.spec, false);
  scene.frame(runBounds(run.log));
  moveTo(replay.scrubbed({ ...state, playing: false }, 'file', run.log, 0));
  deps.refresh(); // a second file replaces the first in the charts too
  deps.toast('info', `Replaying ${run.name}: ${run.log.length} steps. "Back to live" returns to the session.`);
}

// The recorded pose, trail and thrust at the shown step, and the charts' cursor at its t.
function draw() {
  const log = shownLog();
  if (!log.length) return;
  const { index: i } = replay.shownStep(state, log);
  const column = (cols) => cols.map((c) => c[i]);
  scene.showVehicle(column(log.z), column(log.u), column(log.zDes));
  scene.showTrail(log, i + 1);
  // The live run's plan in force at that step; a saved run holds no plans.
  shownPlan = state.source === 'live' ? deps.planAt(log.n[i]) : null;
  scene.showPlanPath(shownPlan?.z ?? null);
  plots.setCursorTime(log.t[i]);
  scene.showGhosts(log.t[i]); // every pinned run at the same t
}

function show() {
  const log = shownLog();
  timeline.show({ ...state, ...replay.shownStep(state, log), length: log.length, name: saved?.name });
  deps.fileShown(showingFile() ? saved.name : null);
}

/** What the timeline shows, for tests: the state and the shown run's length. */
export const debug = () => ({
  ...state, length: shownLog().length, file: saved?.name ?? null,
  plan: state.mode === 'replay' && shownPlan ? { revision: shownPlan.revision, from: shownPlan.from } : null,
});
