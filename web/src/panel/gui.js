// The lil-gui panel: it binds one plain params object and turns edits into partial specs
// (docs/API.md merge rules: objects merge, arrays replace) handed to the `patch` handler.
import GUI from 'lil-gui';
import { mergeSpec } from '../core/spec.js';
import { firstValue } from '../scene/thrust.js';
import { guardWheel } from './wheel_guard.js';
import { attachEntry } from './weight_entry.js';
import { addSettings, loadSettings } from './gui_settings.js';
import { BOUNDS, limitsError } from './field_bounds.js';
import { strictEntry } from './strict_entry.js';

const Q_LABELS = ['x', 'vx', 'y', 'vy', 'θ', 'ω'];
const LOG_Q = [-2, 3]; // sliders move over log10 of the weight: 0.01 … 1000
const LOG_R = [-3, 2];
const DEFAULT_SEGMENT = -1; // "controller.Q": the weights used where no schedule segment applies
const SPEEDS = { '0.25×': 0.25, '0.5×': 0.5, '1×': 1, '2×': 2, '4×': 4 };
const CONTROLLERS = ['lqr', 'tvlqr', 'ilqr', 'mpc'];
// controller.mpc's settings (steps and iterations), with their slider ranges (inside the server's
// bounds, field_bounds.js; a typed value may go past a slider's end). Shown before the server's
// resolved values arrive, and for a server without MPC.
const MPC = {
  horizon: { min: 0, max: 1000, step: 10, label: 'horizon (steps, 0 = to the end)', fallback: 100 },
  replan_every: { min: 1, max: 100, step: 1, label: 'replan every (steps)', fallback: 5 },
  max_iterations: { min: 1, max: 50, step: 1, label: 'max iterations', fallback: 5 },
  delay_steps: { min: 0, max: 50, step: 1, label: 'delay (steps)', fallback: 0 },
};

const params = {
  scenario: 'hover',
  controller: 'lqr',
  segment: DEFAULT_SEGMENT,
  q0: 0, q1: 0, q2: 0, q3: 0, q4: 0, q5: 0, // log10 Q diagonal
  r0: 0, r1: 0, // log10 R diagonal
  targetX: 0, targetY: 0, targetTheta: 0,
  limits: false, uMin: 0, uMax: 6,
  disturbance: false, magnitude: 1, period: 100, seed: 1,
  speed: 1,
  follow: false,
  ...Object.fromEntries(Object.entries(MPC).map(([k, m]) => [`mpc_${k}`, m.fallback])),
};

let spec = null; // the session's resolved spec, kept in step with every edit we send
let handlers = {};
let gui, controls;
// The weights shown: exact (a typed weight keeps every digit; a slider move rounds to three).
const weights = { Q: [1, 1, 1, 1, 1, 1], R: [1, 1] };
let defaults = {}; // scenario name → its default spec, for the weights' reset buttons
let entries = [];

// Three significant digits: enough for a weight, and short in a shared URL.
const real = (log10) => Number((10 ** log10).toPrecision(3));
const clampLog = (v, [lo, hi]) => Math.min(hi, Math.max(lo, v > 0 ? Math.log10(v) : lo));

// The push button: 1 m/s in a random direction, enough to see the controller recover.
function randomImpulse() {
  const a = Math.random() * 2 * Math.PI;
  return [Math.cos(a), Math.sin(a), 0];
}

function logSlider(folder, key, range, label, onChange) {
  const c = folder.add(params, key, range[0], range[1], 0.01).onChange(onChange);
  c.domElement.classList.add('log-slider'); // its number box (log10) is hidden by CSS
  c.name(label);
  return c;
}

// Weight `i` of 'Q' or 'R': a log slider with a typed entry and a reset to the scenario's default.
function weightControl(folder, matrix, i, label) {
  const key = `${matrix.toLowerCase()}${i}`;
  const range = matrix === 'Q' ? LOG_Q : LOG_R;
  const c = logSlider(folder, key, range, label, () => {
    weights[matrix][i] = real(params[key]);
    onWeights();
  });
  const setWeight = (v) => {
    weights[matrix][i] = v;
    params[key] = clampLog(v, range);
    c.updateDisplay();
    onWeights();
  };
  entries.push(attachEntry(c, {
    label, allowZero: matrix === 'Q', get: () => weights[matrix][i], set: setWeight,
    defaultValue: () => defaultWeights()?.[matrix][i],
    reset: () => defaultWeights() && setWeight(defaultWeights()[matrix][i]),
    error: (message) => handlers.error(message),
  }));
  return c;
}

// The scenario's own weights for the segment shown (its default Q where it has no such segment).
function defaultWeights() {
  const ctl = defaults[params.scenario]?.controller;
  if (!ctl) return null;
  return { Q: ctl.schedule?.[params.segment]?.Q ?? ctl.Q, R: ctl.R };
}

// A slider's box: a typed value is taken exactly or refused with a toast (strict_entry.js).
const strict = (controller, key, check) => strictEntry(controller, BOUNDS[key], { refuse: (m) => handlers.error(m), check });

/** handlers: scenario(name), patch(partialSpec), speed(v), command(action), push(impulse), follow(on),
 *  exportRun('json'|'csv'), copyLink(), error(message). */
export function init(container, guiHandlers) {
  handlers = guiHandlers;
  gui = new GUI({ container, title: 'quadlab' });
  guardWheel(gui.domElement);
  controls = {};
  entries = [];

  const setup = gui.addFolder('Scenario');
  controls.scenario = setup.add(params, 'scenario', ['hover']).onChange((name) => handlers.scenario(name));
  controls.controller = setup.add(params, 'controller', CONTROLLERS)
    .onChange((type) => {
      controls.mpc.show(type === 'mpc');
      edit({ controller: { type } });
    });

  controls.mpc = gui.addFolder('MPC');
  for (const [key, m] of Object.entries(MPC)) {
    strict(controls.mpc.add(params, `mpc_${key}`, m.min, m.max, m.step).name(m.label)
      .onChange((value) => edit({ controller: { mpc: { [key]: value } } })), `mpc_${key}`);
  }

  const weightsFolder = gui.addFolder('Weights');
  controls.segment = weightsFolder.add(params, 'segment', { 'default Q': DEFAULT_SEGMENT }).name('segment')
    .onChange(() => load(spec));
  controls.q = Q_LABELS.map((label, i) => weightControl(weightsFolder, 'Q', i, `Q ${label}`));
  controls.r = [0, 1].map((i) => weightControl(weightsFolder, 'R', i, `R u${i + 1}`));

  // Number boxes show a few decimals (a spec's θ = π would not fit); the values keep full precision.
  controls.target = gui.addFolder('Target');
  strict(controls.target.add(params, 'targetX', -5, 5, 0.05).decimals(2).name('x (m)').onChange(onTarget), 'targetX');
  strict(controls.target.add(params, 'targetY', -5, 5, 0.05).decimals(2).name('y (m)').onChange(onTarget), 'targetY');
  strict(controls.target.add(params, 'targetTheta', -7, 7, 0.01).decimals(3).name('θ (rad)').onChange(onTarget), 'targetTheta');

  const limits = gui.addFolder('Thrust limits');
  limits.add(params, 'limits').name('on').onChange(onLimits);
  // u min ≤ u max holds even while the limits are off: turning them on must not be refused.
  strict(limits.add(params, 'uMin', -5, 10, 0.05).decimals(2).name('u min (N)').onChange(onLimits), 'uMin',
    (v) => limitsError(v, params.uMax));
  strict(limits.add(params, 'uMax', 0, 20, 0.05).decimals(2).name('u max (N)').onChange(onLimits), 'uMax',
    (v) => limitsError(params.uMin, v, 'u_max'));

  const disturbance = gui.addFolder('Disturbance');
  disturbance.add(params, 'disturbance').name('on').onChange(onDisturbance);
  strict(disturbance.add(params, 'magnitude', 0, 5, 0.1).decimals(2).name('magnitude').onChange(onDisturbance), 'magnitude');
  strict(disturbance.add(params, 'period', 1, 500, 1).name('period (steps)').onChange(onDisturbance), 'period');
  strict(disturbance.add(params, 'seed', 0, 9999, 1).name('seed').onChange(onDisturbance), 'seed');

  const run = gui.addFolder('Run');
  const actions = {
    play: () => handlers.command('resume'),
    pause: () => handlers.command('pause'),
    reset: () => handlers.command('reset'),
    step: () => handlers.command('step'),
    push: () => handlers.push(randomImpulse()),
    exportJson: () => handlers.exportRun('json'),
    exportCsv: () => handlers.exportRun('csv'),
    copyLink: () => handlers.copyLink(),
  };
  run.add(actions, 'play').name('▶ play');
  run.add(actions, 'pause').name('❚❚ pause');
  run.add(actions, 'step').name('→ single step');
  run.add(actions, 'reset').name('⟲ reset');
  run.add(actions, 'push').name('push');
  run.add(params, 'speed', SPEEDS).name('speed').onChange((v) => handlers.speed(v));
  run.add(params, 'follow').name('follow vehicle').onChange((on) => handlers.follow(on));

  addSettings(gui, edit);

  const share = gui.addFolder('Export');
  share.add(actions, 'exportJson').name('download JSON');
  share.add(actions, 'exportCsv').name('download CSV');
  share.add(actions, 'copyLink').name('copy link');
  return gui;
}

/** The lil-gui root, for folders other modules own (lqr_info.js). */
export const panel = () => gui;

/** scenarios: GET /api/scenarios's list ({name, spec}); the specs are the weights' defaults. */
export function setScenarios(scenarios) {
  defaults = Object.fromEntries(scenarios.map((s) => [s.name, s.spec]));
  controls.scenario.options(scenarios.map((s) => s.name));
}

function segments() {
  return spec?.controller?.schedule ?? [];
}

/** Shows a resolved spec in the panel (after a new session, a rejected edit, a shared link). */
export function load(nextSpec, { scenario, speed, fresh = false } = {}) {
  spec = nextSpec;
  if (scenario) params.scenario = scenario;
  if (speed) params.speed = speed;
  const ctl = spec.controller;
  params.controller = ctl.type;

  const options = { 'default Q': DEFAULT_SEGMENT };
  segments().forEach((s, i) => (options[`${i + 1}: steps ${s.from}–${s.to}`] = i));
  // A new session starts on its first segment; later loads keep the user's pick when it exists.
  if (fresh || params.segment >= segments().length) params.segment = segments().length ? 0 : DEFAULT_SEGMENT;
  controls.segment.options(options);
  controls.segment.show(segments().length > 0);

  const segment = segments()[params.segment];
  weights.Q = [...(segment?.Q ?? ctl.Q)];
  weights.R = [...ctl.R];
  weights.Q.forEach((v, i) => (params[`q${i}`] = clampLog(v, LOG_Q)));
  weights.R.forEach((v, i) => (params[`r${i}`] = clampLog(v, LOG_R)));
  showTarget();
  controls.mpc.show(ctl.type === 'mpc');
  for (const key of Object.keys(MPC)) {
    if (Number.isFinite(ctl.mpc?.[key])) params[`mpc_${key}`] = ctl.mpc[key];
  }

  params.limits = ctl.u_min !== null || ctl.u_max !== null;
  if (ctl.u_min !== null) params.uMin = firstValue(ctl.u_min);
  if (ctl.u_max !== null) params.uMax = firstValue(ctl.u_max);

  const d = spec.disturbance;
  Object.assign(params, { disturbance: d.enabled, magnitude: d.magnitude, period: d.period_steps, seed: d.seed });

  loadSettings(spec);
  gui.controllersRecursive().forEach((c) => c.updateDisplay());
  entries.forEach((e) => e.update());
}

// The Target folder shows the picked segment's target (or the setpoint), when there is one.
function showTarget() {
  const segment = segments()[params.segment];
  const target = segment?.target ?? spec.reference?.target;
  const editable = Boolean(segment) || spec.reference?.type === 'setpoint';
  controls.target.show(editable && Boolean(target));
  if (target) [params.targetX, params.targetY, params.targetTheta] = [target[0], target[2], target[4]];
}

/** An edit made in the scene (a dragged target): sent like the panel's, and the sliders follow it. */
export function editFromScene(patch) {
  edit(patch);
  showTarget();
  controls.target.controllers.forEach((c) => c.updateDisplay());
}

// The slider runs over log10; the entry box beside it shows the real weight.
function onWeights() {
  const Q = [...weights.Q];
  const R = [...weights.R];
  entries.forEach((e) => e.update());
  const i = params.segment;
  if (segments()[i]) {
    edit({ controller: { R, schedule: segments().map((s, k) => (k === i ? { ...s, Q } : s)) } });
  } else {
    edit({ controller: { Q, R } });
  }
}

function onTarget() {
  const withPose = (z) => z.map((v, k) => ({ 0: params.targetX, 2: params.targetY, 4: params.targetTheta })[k] ?? v);
  const i = params.segment;
  if (segments()[i]) {
    edit({ controller: { schedule: segments().map((s, k) => (k === i ? { ...s, target: withPose(s.target) } : s)) } });
  } else {
    edit({ reference: { target: withPose(spec.reference.target) } });
  }
}

/** Turns the thrust limits on with u min = uMin (N), as if set in the panel, and sends the edit. */
export function limitThrust(uMin = 0) {
  Object.assign(params, { limits: true, uMin });
  gui.controllersRecursive().forEach((c) => c.updateDisplay());
  onLimits();
}

function onLimits() {
  edit({ controller: { u_min: params.limits ? params.uMin : null, u_max: params.limits ? params.uMax : null } });
}

function onDisturbance() {
  edit({
    disturbance: { enabled: params.disturbance, magnitude: params.magnitude, period_steps: params.period, seed: params.seed },
  });
}

// Keep our copy of the spec current so the next edit (e.g. of another segment) builds on it.
function edit(patch) {
  spec = mergeSpec(spec, patch);
  handlers.patch(patch);
}

export { params };
