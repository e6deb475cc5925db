// The sweep panel's arithmetic, free of the DOM: the sweep document built from the panel's
// choices, a cell's spec paths written into a spec, the aggregates laid out as a matrix over the
// grid, the colour scale, histogram bins and the progress line. docs/README "Sweeps": cells are
// the grid's combinations in row-major order over the paths sorted by name, the last fastest.
import { mergeSpec } from '../core/spec.js';

/** The parameters offered, as spec paths: a default range and spacing for each. */
export const PARAMETERS = [
  ...['x', 'vx', 'y', 'vy', 'θ', 'ω'].map((name, i) => ({
    path: `controller.Q[${i}]`, label: `Q ${name}`, from: 0.1, to: 100, spacing: 'log',
  })),
  { path: 'controller.R[0]', label: 'R u1', from: 0.01, to: 10, spacing: 'log' },
  { path: 'controller.R[1]', label: 'R u2', from: 0.01, to: 10, spacing: 'log' },
  { path: 'disturbance.magnitude', label: 'push magnitude (m/s)', from: 0.5, to: 3, spacing: 'linear' },
  { path: 'disturbance.period_steps', label: 'push period (steps)', from: 50, to: 200, spacing: 'linear', integer: true },
  { path: 'model.mass', label: 'mass (kg)', from: 0.3, to: 1.2, spacing: 'linear' },
  { path: 'model.inertia', label: 'inertia (kg m²)', from: 0.05, to: 0.3, spacing: 'linear' },
];

export const METRICS = [
  'cost', 'max_position_error', 'rms_position_error', 'max_abs_u', 'saturated_steps', 'final_error', 'iterations',
  'success_rate',
];
export const STATS = ['p50', 'p95', 'mean', 'max'];

const parameter = (path) => PARAMETERS.find((p) => p.path === path);
const round = (v) => Number(v.toPrecision(4)); // short in the document, exact enough for a grid

/** The value at `path` in `spec`, or undefined. */
export const valueAt = (spec, path) => parsePath(path).reduce((node, key) => node?.[key], spec);

/**
 * A first range for a parameter around its value in the spec: ÷10…×10 for a log one, ±50 % for a
 * linear one; the parameter's own default when the spec has no positive value there.
 */
export function defaultRange(path, spec) {
  const p = parameter(path) ?? { from: 1, to: 10, spacing: 'linear' };
  const v = valueAt(spec, path);
  if (!(typeof v === 'number' && v > 0)) return { from: p.from, to: p.to, spacing: p.spacing };
  const [from, to] = p.spacing === 'log' ? [v / 10, v * 10] : [v * 0.5, v * 1.5];
  const fix = (x) => (p.integer ? Math.round(x) : round(x));
  return { from: fix(from), to: fix(to), spacing: p.spacing };
}

/** `count` values from `from` to `to`, evenly spaced (or evenly in log10 for 'log'). */
export function spaced(from, to, count, spacing = 'linear', integer = false) {
  if (!Number.isInteger(count) || count < 1) throw new Error(`the number of values must be a whole number ≥ 1 (got ${count})`);
  if (!Number.isFinite(from) || !Number.isFinite(to)) throw new Error('from and to must be numbers');
  if (spacing === 'log' && (from <= 0 || to <= 0)) throw new Error('a log range needs from and to > 0');
  const at = (k) => {
    const f = count === 1 ? 0 : k / (count - 1);
    return spacing === 'log' ? 10 ** (Math.log10(from) + f * (Math.log10(to) - Math.log10(from))) : from + f * (to - from);
  };
  const values = Array.from({ length: count }, (_, k) => (integer ? Math.round(at(k)) : round(at(k))));
  return [...new Set(values)]; // rounding may merge neighbours of a narrow integer range
}

/**
 * The POST /api/sweeps document. choice: {base (partial spec), axes: [{path, from, to, count,
 * spacing}], seeds (count), pushes (turn base.disturbance on)}. Throws an Error naming the mistake.
 */
export function sweepDocument({ base, axes, seeds, pushes = true }) {
  if (axes.length < 1 || axes.length > 2) throw new Error('pick one or two parameters');
  if (axes.length === 2 && axes[0].path === axes[1].path) throw new Error(`${axes[0].path} is picked twice`);
  if (!Number.isInteger(seeds) || seeds < 1) throw new Error(`seeds must be a whole number ≥ 1 (got ${seeds})`);
  const grid = {};
  for (const a of axes) grid[a.path] = spaced(a.from, a.to, a.count, a.spacing, parameter(a.path)?.integer);
  return { base: pushes ? mergeSpec(base, { disturbance: { enabled: true } }) : base, grid, seeds };
}

/** The number of cells (the grid's product) and runs of a document. */
export const sizeOf = (doc) => {
  const cells = Object.values(doc.grid).reduce((n, v) => n * v.length, 1);
  return { cells, runs: cells * doc.seeds };
};

/** The grid's axes as the server orders them: [{path, values}] sorted by path. */
export const axesOf = (grid) => Object.keys(grid).sort().map((path) => ({ path, values: grid[path] }));

/** Cell c's value index on each axis (row-major, the last axis fastest). */
export function cellIndices(axes, cell) {
  const out = new Array(axes.length);
  for (let a = axes.length - 1; a >= 0; a--) {
    out[a] = cell % axes[a].values.length;
    cell = Math.floor(cell / axes[a].values.length);
  }
  return out;
}

/** The cell at value indices `indices` (the inverse of cellIndices). */
export const cellAt = (axes, indices) => indices.reduce((c, i, a) => c * axes[a].values.length + i, 0);

/** {path: value} of cell c. */
export const cellValues = (axes, cell) =>
  Object.fromEntries(cellIndices(axes, cell).map((i, a) => [axes[a].path, axes[a].values[i]]));

/** "controller.Q[0]" → ['controller', 'Q', 0]. */
export function parsePath(path) {
  const keys = [];
  for (const part of path.split('.')) {
    const m = /^([^[\]]+)((?:\[\d+\])*)$/.exec(part);
    if (!m) throw new Error(`not a spec path: ${path}`);
    keys.push(m[1], ...[...m[2].matchAll(/\[(\d+)\]/g)].map((x) => Number(x[1])));
  }
  return keys;
}

/**
 * A partial spec that writes `values` ({path: v}) at their paths. Arrays replace when merged, so an
 * indexed path carries its whole array, copied from the resolved `spec` (or an earlier path's).
 */
export function cellPatch(spec, values) {
  const patch = {};
  for (const [path, value] of Object.entries(values)) {
    const keys = parsePath(path);
    let node = patch;
    let source = spec;
    keys.forEach((key, k) => {
      source = source?.[key];
      if (k === keys.length - 1) {
        node[key] = value;
      } else if (node[key] === undefined) {
        node[key] = typeof keys[k + 1] === 'number' ? [...(source ?? [])] : {};
      }
      node = node[key];
    });
  }
  return patch;
}

/**
 * The overrides that fly one run of a sweep live: the sweep's base (over its scenario), the cell's
 * values, and disturbance.seed = seed. `spec` is the resolved spec the sweep started from.
 */
export function runOverrides(base, spec, values, seed) {
  const { scenario, ...overrides } = base;
  return mergeSpec(mergeSpec(overrides, cellPatch(mergeSpec(spec, overrides), values)), { disturbance: { seed } });
}

/** A cell aggregate's figure: success_rate as it is, else the stat of the metric; +∞ for null. */
export function figure(cell, metric, stat = 'p50') {
  if (!cell) return undefined;
  const v = metric === 'success_rate' ? cell.success_rate : cell[metric]?.[stat];
  return v === null ? Infinity : v;
}

/**
 * The aggregates over the grid: z[i][j] is the cell at value i of the first axis and j of the
 * second (one row for a 1-D grid); undefined for a cell not finished yet, Infinity for +∞.
 */
export function matrix(axes, cells, metric, stat = 'p50') {
  const rows = axes.length === 2 ? axes[0].values.length : 1;
  const cols = axes[axes.length - 1].values.length;
  const z = Array.from({ length: rows }, () => new Array(cols).fill(undefined));
  for (const c of cells ?? []) {
    const [i, j] = axes.length === 2 ? cellIndices(axes, c.cell) : [0, c.cell];
    if (i < rows && j < cols) z[i][j] = figure(c, metric, stat);
  }
  return z;
}

/** [min, max] of the finite figures (positive ones only for a log scale); null when there are none. */
export function domain(values, log = false) {
  const ok = values.flat().filter((v) => Number.isFinite(v) && (!log || v > 0));
  if (!ok.length) return null;
  return [Math.min(...ok), Math.max(...ok)];
}

/** Whether a log colour scale reads better: every finite figure positive, spanning 100× or more. */
export function autoLog(values) {
  const ok = values.flat().filter(Number.isFinite);
  return ok.length > 1 && ok.every((v) => v > 0) && Math.max(...ok) >= 100 * Math.min(...ok);
}

// Viridis at nine stops: dark violet (low) → teal → yellow (high), readable on the dark page.
const STOPS = [
  [68, 1, 84], [71, 44, 122], [59, 81, 139], [44, 113, 142], [33, 144, 141],
  [39, 173, 129], [92, 200, 99], [170, 220, 50], [253, 231, 37],
];
export const INFINITE_COLOUR = [239, 83, 80]; // +∞ (a lost run's metric): the page's "bad" red

/** Position 0…1 → [r, g, b] along the palette. */
export function palette(f) {
  const x = Math.min(1, Math.max(0, f)) * (STOPS.length - 1);
  const k = Math.min(STOPS.length - 2, Math.floor(x));
  const t = x - k;
  return STOPS[k].map((c, n) => Math.round(c + t * (STOPS[k + 1][n] - c)));
}

/** v → its position 0…1 in [min, max] (log10 when `log`); a flat domain maps to 0.5. */
export function scaleOf([min, max], log = false) {
  const f = log ? Math.log10 : (v) => v;
  const [a, b] = [f(min), f(max)];
  return (v) => (b === a ? 0.5 : (f(v) - a) / (b - a));
}

/** v → [r, g, b]: +∞ red, undefined (not finished) null. */
export function colourOf(v, dom, log = false) {
  if (v === undefined || v === null || Number.isNaN(v)) return null;
  if (v === Infinity) return INFINITE_COLOUR;
  if (!dom) return palette(0.5);
  return palette(scaleOf(dom, log)(log && v <= 0 ? dom[0] : v));
}

/**
 * `bins` equal bins over the finite values: {edges (bins + 1), counts, infinite (how many were +∞
 * or null)}. Equal values share one bin centred on them.
 */
export function histogram(values, bins = 10) {
  const finite = values.filter((v) => v !== null && Number.isFinite(v));
  const infinite = values.length - finite.length;
  if (!finite.length) return { edges: [], counts: [], infinite };
  let [lo, hi] = [Math.min(...finite), Math.max(...finite)];
  if (lo === hi) [lo, hi, bins] = [lo - 0.5, hi + 0.5, 1];
  const width = (hi - lo) / bins;
  const edges = Array.from({ length: bins + 1 }, (_, k) => lo + k * width);
  const counts = new Array(bins).fill(0);
  for (const v of finite) counts[Math.min(bins - 1, Math.floor((v - lo) / width))]++;
  return { edges, counts, infinite };
}

/** A row's figure for the metric: success_rate is a run's success (1 or 0); null is +∞. */
export const rowFigure = (row, metric) => {
  if (metric === 'success_rate') return row.success ? 1 : 0;
  return row[metric] === null ? Infinity : row[metric];
};

/** One cell's rows, worst first: the highest figure (for success_rate, the failures), then by seed. */
export function cellRows(rows, cell, metric) {
  const bad = (r) => (metric === 'success_rate' ? -rowFigure(r, metric) : rowFigure(r, metric));
  const mine = rows.filter((r) => r.cell === cell);
  return mine.sort((a, b) => bad(b) - bad(a) || a.seed - b.seed);
}

/** A short number for labels: 3 significant digits, exponent beyond 10⁵ or below 10⁻³. */
export function short(v) {
  if (v === Infinity) return '∞';
  if (v === undefined || v === null || Number.isNaN(v)) return '–';
  if (v === 0) return '0';
  const a = Math.abs(v);
  if (a >= 1e5 || a < 1e-3) return v.toExponential(1);
  return String(Number(v.toPrecision(3)));
}

const clock = (s) => (s >= 60 ? `${Math.floor(s / 60)} min ${Math.round(s % 60)} s` : `${s.toFixed(1)} s`);

/** "12/24 runs (50 %) · 1.2 s elapsed · ETA 1.2 s" from a progress or sweep view. */
export function progressText({ done, total, elapsed_s: elapsed, eta_s: eta, state }) {
  const pct = total ? Math.floor((100 * done) / total) : 0;
  const parts = [`${done}/${total} runs (${pct} %)`];
  if (Number.isFinite(elapsed)) parts.push(`${clock(elapsed)} elapsed`);
  if (state === 'running' && Number.isFinite(eta)) parts.push(`ETA ${clock(eta)}`);
  if (state && state !== 'running') parts.push(state);
  return parts.join(' · ');
}
