// The panel's "Solver & model" folder: the spec fields a tuning session rarely changes but a
// student wants to try (iteration cap, tolerance, horizon, initial state, the vehicle's constants
// and its integrator). Typed entry only: each edit is sent when it is finished (Enter or leaving
// the box), and the server validates it (a rejected value is a toast, and the panel shows the
// server's spec again).
const STATE_LABELS = ['x (m)', 'vx (m/s)', 'y (m)', 'vy (m/s)', 'θ (rad)', 'ω (rad/s)'];

// key → where it sits in the spec, its label, and an integer step where the field is a count.
const FIELDS = {
  max_iterations: { path: ['controller', 'max_iterations'], label: 'max iterations', step: 1 },
  tolerance: { path: ['controller', 'tolerance'], label: 'tolerance (relative)' },
  horizon: { path: ['horizon'], label: 'horizon (steps)', step: 1 },
  mass: { path: ['model', 'mass'], label: 'mass (kg)' },
  inertia: { path: ['model', 'inertia'], label: 'inertia (kg·m²)' },
  arm: { path: ['model', 'arm'], label: 'arm (m)' },
};

const values = {
  ...Object.fromEntries(Object.keys(FIELDS).map((k) => [k, 0])),
  integrator: 'euler',
  ...Object.fromEntries(STATE_LABELS.map((_, i) => [`z${i}`, 0])),
};
let folder;

// {a: {b: v}} from the path ['a', 'b'] and v: a partial spec (docs/API.md: objects merge).
function partial(path, value) {
  return path.reduceRight((inner, key) => ({ [key]: inner }), value);
}

/** Adds the folder (closed) to `gui`; `edit(partialSpec)` sends one change. */
export function addSettings(gui, edit) {
  folder = gui.addFolder('Solver & model').close();
  for (const [key, f] of Object.entries(FIELDS)) {
    const c = folder.add(values, key).name(f.label).onFinishChange((v) => edit(partial(f.path, v)));
    if (f.step) c.step(f.step);
  }
  folder.add(values, 'integrator', ['euler', 'rk4']).name('integrator')
    .onChange((v) => edit({ model: { integrator: v } }));
  const initial = folder.addFolder('Initial state').close();
  // Arrays replace (docs/API.md), so an edit sends the whole state.
  const state = () => STATE_LABELS.map((_, i) => values[`z${i}`]);
  STATE_LABELS.forEach((label, i) => {
    initial.add(values, `z${i}`).name(label).decimals(3).onFinishChange(() => edit({ initial_state: state() }));
  });
  return folder;
}

/** Shows a resolved spec's values. */
export function loadSettings(spec) {
  for (const [key, f] of Object.entries(FIELDS)) values[key] = f.path.reduce((o, k) => o?.[k], spec);
  values.integrator = spec.model.integrator;
  spec.initial_state.forEach((v, i) => (values[`z${i}`] = v));
  folder.controllersRecursive().forEach((c) => c.updateDisplay());
}
