// The Sweep tab (in place of the charts): pick one or two spec paths with their ranges and the
// seeds, run the sweep on the server, watch its progress, read the results as a heat map (2-D) or
// a p50/p95 band (1-D) with a histogram of one cell's seeds, and open a cell + seed in the live view.
//
// Progress is POLLED (GET /api/sweeps/{id} every 250 ms) rather than streamed: a page may hold one
// EventSource only, and the live session's stream already is that one.
import uPlot from 'uplot';
import * as api from '../core/api.js';
import {
  METRICS, PARAMETERS, STATS, autoLog, axesOf, cellAt, cellIndices, cellRows, cellValues, defaultRange, figure, histogram,
  matrix, progressText, rowFigure, runOverrides, short, sizeOf, sweepDocument,
} from './sweep_grid.js';
import { cellCentre, cellUnder, drawHeatmap, drawHistogram } from './sweep_draw.js';

const POLL_MS = 250;
const MAX_ROWS = 200_000; // more rows than this are not fetched (the histogram needs them)
const TERMINAL = new Set(['done', 'cancelled', 'failed']);
const AXIS = { stroke: '#8a9aa9', grid: { stroke: '#1e2731', width: 1 }, ticks: { stroke: '#2a3643', width: 1 } };

let el = {};
let handlers = {};
// The sweep on screen: {id, doc, base, spec, axes, view (the latest GET), rows, cell (selected), layout}.
let sweep = null;
let band = null; // the 1-D uPlot
let timer = null;

const labelOf = (path) => PARAMETERS.find((p) => p.path === path)?.label ?? path;
const h = (tag, props = {}, ...children) => {
  const node = Object.assign(document.createElement(tag), props);
  node.append(...children);
  return node;
};
const select = (options, value) => h('select', {}, ...options.map(([v, text]) => h('option', { value: v, textContent: text, selected: v === value })));
const number = (value, step = 'any') => h('input', { type: 'number', value, step });

function axisRow(name, optional) {
  const options = PARAMETERS.map((p) => [p.path, `${p.label} — ${p.path}`]);
  const path = select(optional ? [['', '(none: a 1-D sweep)'], ...options] : options, optional ? 'model.mass' : 'controller.R[0]');
  const row = {
    path, from: number(0), to: number(0), count: number(optional ? 2 : 3, 1),
    spacing: select([['linear', 'linear'], ['log', 'log']], 'linear'),
  };
  row.element = h('div', { className: 'sweep-axis' }, h('span', { textContent: name }), path,
    'from', row.from, 'to', row.to, 'values', row.count, row.spacing);
  path.addEventListener('change', () => fillRange(row));
  return row;
}

// A new parameter starts on a range around its value in the live spec.
function fillRange(row) {
  const on = Boolean(row.path.value);
  for (const k of ['from', 'to', 'count', 'spacing']) row[k].disabled = !on;
  if (!on) return;
  const r = defaultRange(row.path.value, handlers.base().spec);
  [row.from.value, row.to.value, row.spacing.value] = [r.from, r.to, r.spacing];
}

/** handlers: base() → {scenario, overrides, spec, speed} of the live view; open(scenario, overrides); toast(kind, msg). */
export function init(root, sweepHandlers) {
  handlers = sweepHandlers;
  el.axes = [axisRow('A', false), axisRow('B', true)];
  el.seeds = number(8, 1);
  el.seeds.classList.add('sweep-seed-count'); // wide enough for the server's 100000
  el.pushes = h('input', { type: 'checkbox', checked: true });
  el.run = h('button', { type: 'button', className: 'sweep-run', textContent: 'Run sweep' });
  el.cancel = h('button', { type: 'button', className: 'sweep-cancel', textContent: 'Cancel', disabled: true });
  el.size = h('span', { className: 'sweep-size' });
  el.bar = h('i');
  el.progressText = h('span', { className: 'sweep-progress-text', textContent: 'no sweep yet' });
  el.progress = h('div', { className: 'sweep-progress' }, h('div', { className: 'sweep-bar' }, el.bar), el.progressText);
  el.metric = select(METRICS.map((m) => [m, m]), 'max_position_error');
  el.stat = select(STATS.map((s) => [s, s]), 'p95');
  el.log = select([['auto', 'auto'], ['linear', 'linear'], ['log', 'log']], 'auto');
  el.heat = h('canvas', { className: 'sweep-heat' });
  el.band = h('div', { className: 'sweep-band' });
  el.hist = h('canvas', { className: 'sweep-hist' });
  el.cellTitle = h('div', { className: 'sweep-cell-title', textContent: 'click a cell for its seeds' });
  el.seedList = h('div', { className: 'sweep-seeds' });
  root.append(
    h('div', { className: 'sweep-setup' }, ...el.axes.map((a) => a.element),
      h('div', { className: 'sweep-axis' }, 'seeds', el.seeds, h('label', {}, el.pushes, 'pushes on'),
        el.run, el.cancel, el.size)),
    el.progress,
    h('div', { className: 'sweep-view' }, 'metric', el.metric, el.stat, 'colour', el.log),
    el.heat, el.band,
    h('div', { className: 'sweep-cell' }, el.cellTitle, h('div', { className: 'sweep-cell-body' }, el.hist, el.seedList)),
  );
  el.root = root;
  el.run.addEventListener('click', run);
  el.cancel.addEventListener('click', cancel);
  for (const c of [el.metric, el.stat, el.log]) c.addEventListener('change', () => { draw(); showCell(); });
  root.querySelector('.sweep-setup').addEventListener('input', showSize);
  root.querySelector('.sweep-setup').addEventListener('change', showSize);
  el.heat.addEventListener('click', (e) => {
    const r = el.heat.getBoundingClientRect();
    const at = cellUnder(sweep?.layout, e.clientX - r.left, e.clientY - r.top);
    if (at) pick(cellAt(sweep.axes, sweep.axes.length === 2 ? at : [at[1]]));
  });
  const resized = new ResizeObserver(() => draw());
  resized.observe(el.heat);
  resized.observe(el.band);
  showResults(false);
}

/** Called when the tab opens: ranges around the live spec's values, once it is known. */
export function shown() {
  if (!el.filled && handlers.base().spec) {
    el.axes.forEach(fillRange);
    el.filled = true;
  }
  showSize();
  draw();
}

function choice() {
  const axes = el.axes.filter((a) => a.path.value).map((a) => ({
    path: a.path.value, from: Number(a.from.value), to: Number(a.to.value), count: Number(a.count.value), spacing: a.spacing.value,
  }));
  const { scenario, overrides } = handlers.base();
  return { base: { scenario, ...overrides }, axes, seeds: Number(el.seeds.value), pushes: el.pushes.checked };
}

function showSize() {
  try {
    const { cells, runs } = sizeOf(sweepDocument(choice()));
    el.size.textContent = `${cells} cells × ${el.seeds.value} seeds = ${runs} runs on ${handlers.base().scenario}`;
    el.size.classList.remove('sweep-error');
  } catch (err) {
    el.size.textContent = err.message;
    el.size.classList.add('sweep-error');
  }
}

async function run() {
  let doc;
  try {
    const c = choice();
    doc = sweepDocument(c);
    doc.logAxes = new Set(c.axes.filter((a) => a.spacing === 'log').map((a) => a.path));
  } catch (err) {
    handlers.toast('error', `Sweep: ${err.message}`);
    return;
  }
  if (sweep && !TERMINAL.has(sweep.view?.state)) await cancel();
  const { spec } = handlers.base();
  el.run.disabled = true;
  try {
    const { logAxes, ...body } = doc;
    const created = await api.createSweep(body);
    sweep = { id: created.id, doc: body, logAxes, spec, axes: axesOf(doc.grid), view: created, rows: null, cell: null, layout: null };
    showProgress({ done: 0, total: created.runs, state: created.state });
    el.cancel.disabled = false;
    showResults(true);
    draw();
    poll(created.id);
  } catch (err) {
    const field = err.field ? ` (${err.field})` : '';
    handlers.toast('error', `Sweep rejected: ${err.message}${field}`);
  } finally {
    el.run.disabled = false;
  }
}

async function poll(id) {
  clearTimeout(timer);
  if (sweep?.id !== id || sweep.gone) return;
  try {
    const view = await api.getSweep(id);
    if (sweep?.id !== id || sweep.gone) return;
    sweep.view = view;
    if (view.axes?.length) sweep.axes = view.axes;
    showProgress(view);
    draw();
    if (TERMINAL.has(view.state)) {
      el.cancel.disabled = true;
      await loadRows();
      if (view.state === 'failed') handlers.toast('error', `The sweep failed: ${typeof view.error === 'string' ? view.error : view.error?.message ?? 'see the server log'}`);
      return;
    }
  } catch (err) {
    if (sweep?.id !== id || sweep.gone) return; // cancelled meanwhile: the server forgot it
    handlers.toast('error', `Sweep progress: ${err.message}`);
    if (err.code === 'not_found') return;
  }
  timer = setTimeout(() => poll(id), POLL_MS);
}

// DELETE cancels the sweep and the server forgets it with its rows: what stays on screen is the
// aggregates of the last poll.
async function cancel() {
  if (!sweep || TERMINAL.has(sweep.view?.state)) return;
  const current = sweep;
  el.cancel.disabled = true;
  clearTimeout(timer);
  try {
    await api.cancelSweep(current.id);
  } catch (err) {
    if (err.code !== 'not_found') handlers.toast('error', `Cancel: ${err.message}`);
  }
  current.view = { ...current.view, state: 'cancelled', eta_s: null };
  current.gone = true;
  if (sweep === current) {
    showProgress(current.view);
    showCell();
  }
}

/** The page is going away: a sweep nobody watches should not keep the server's cores busy. */
export function stop() {
  if (sweep && !TERMINAL.has(sweep.view?.state)) api.cancelSweep(sweep.id).catch(() => {});
}

async function loadRows() {
  if (!sweep || sweep.gone || (sweep.view?.done ?? 0) > MAX_ROWS) return;
  const id = sweep.id;
  const complete = TERMINAL.has(sweep.view?.state); // rows fetched while running are those so far
  try {
    const rows = await api.sweepRows(id);
    if (sweep?.id !== id) return;
    sweep.rows = rows;
    sweep.rowsComplete = complete;
    showCell();
  } catch (err) {
    handlers.toast('error', `Sweep rows: ${err.message}`);
  }
}

function showProgress(view) {
  const f = view.total ? view.done / view.total : 0;
  el.bar.style.width = `${(100 * f).toFixed(1)}%`;
  el.progress.dataset.state = view.state ?? '';
  el.progressText.textContent = progressText(view);
}

function showResults(on) {
  el.root.classList.toggle('sweep-empty', !on);
}

function pick(cell) {
  sweep.cell = cell;
  draw();
  if (!sweep.rowsComplete) loadRows();
  showCell();
}

// The heat map (2-D) or the band (1-D) of the chosen metric over the cells finished so far.
function draw() {
  if (!sweep || !el.heat.isConnected) return;
  const { axes } = sweep;
  const metric = el.metric.value;
  const stat = el.stat.value;
  const cells = sweep.view?.aggregates?.cells ?? [];
  const two = axes.length === 2;
  el.heat.hidden = !two;
  el.band.hidden = two;
  const name = metric === 'success_rate' ? metric : `${metric} ${stat}`;
  if (two) {
    const z = matrix(axes, cells, metric, stat);
    const [rowAxis, colAxis] = axes.map((a) => ({ label: labelOf(a.path), values: a.values }));
    const selected = sweep.cell === null ? null : cellIndices(axes, sweep.cell);
    const log = el.log.value === 'log' || (el.log.value === 'auto' && autoLog(z));
    sweep.layout = drawHeatmap(el.heat, { z, rowAxis, colAxis, log, selected, title: `${name} over ${cells.length} of ${z.length * z[0].length} cells` });
  } else {
    drawBand(axes[0], cells, metric);
  }
}

function drawBand(axis, cells, metric) {
  const byCell = new Map(cells.map((c) => [c.cell, c]));
  const at = (stat) => axis.values.map((_, k) => {
    const v = figure(byCell.get(k), metric, stat);
    return Number.isFinite(v) ? v : null;
  });
  const data = metric === 'success_rate'
    ? [axis.values, at(), at()]
    : [axis.values, at('p50'), at('p95')];
  const log = sweep.logAxes.has(axis.path) && axis.values.every((v) => v > 0);
  const width = el.band.clientWidth || 400;
  const height = el.band.clientHeight || 240;
  const key = `${axis.path}|${metric}|${log}`;
  if (!band || band.key !== key) {
    band?.destroy();
    band = new uPlot({
      width, height,
      scales: { x: { time: false, distr: log ? 3 : 1 } },
      axes: [{ ...AXIS, label: labelOf(axis.path), labelSize: 14 }, { ...AXIS, size: 50 }],
      series: [
        { label: labelOf(axis.path) },
        { label: metric === 'success_rate' ? metric : `${metric} p50`, stroke: '#4fc3f7', width: 2, points: { show: true } },
        { label: metric === 'success_rate' ? '' : 'p95', stroke: '#ffb74d', width: 1.5, points: { show: true } },
      ],
      bands: [{ series: [2, 1], fill: 'rgb(79 195 247 / 18%)' }],
      hooks: { ready: [(u) => u.over.addEventListener('click', () => u.cursor.idx != null && pick(u.cursor.idx))] },
    }, data, el.band);
    band.key = key;
  } else {
    band.setData(data);
  }
  // uPlot's height is its plot's: the legend below it takes part of the box, not the cell title's place.
  const legend = band.root.querySelector('.u-legend')?.offsetHeight ?? 0;
  band.setSize({ width, height: Math.max(120, height - legend) });
}

// The selected cell: its values, a histogram of its seeds' metric and the seeds, worst first.
function showCell() {
  el.seedList.replaceChildren();
  if (!sweep || sweep.cell === null) return;
  const metric = el.metric.value;
  const values = cellValues(sweep.axes, sweep.cell);
  const agg = (sweep.view?.aggregates?.cells ?? []).find((c) => c.cell === sweep.cell);
  const what = Object.entries(values).map(([p, v]) => `${labelOf(p)} = ${short(v)}`).join(', ');
  const rate = agg ? ` · ${agg.successes}/${agg.runs} succeeded, ${agg.lost} lost` : '';
  el.cellTitle.textContent = `cell ${sweep.cell}: ${what}${rate}`;
  if (!sweep.rows) {
    const why = sweep.gone ? 'the seeds went with the cancelled sweep'
      : sweep.view?.done > MAX_ROWS ? 'too many rows to fetch' : 'loading the seeds…';
    el.seedList.append(h('p', { textContent: why }));
    return;
  }
  const rows = cellRows(sweep.rows, sweep.cell, metric);
  drawHistogram(el.hist, histogram(rows.map((r) => rowFigure(r, metric)), Math.min(12, Math.max(3, Math.ceil(Math.sqrt(rows.length))))), metric);
  for (const r of rows) {
    const b = h('button', {
      type: 'button', className: r.success ? 'ok' : 'bad',
      textContent: `seed ${r.seed} · ${short(rowFigure(r, metric))} ${r.lost ? 'lost' : r.success ? '✓' : '✗'}`,
      title: 'fly this run in the live view',
    });
    b.dataset.seed = r.seed;
    b.addEventListener('click', () => open(sweep.cell, r.seed));
    el.seedList.append(b);
  }
}

/** Flies cell `cell` with disturbance.seed = `seed` in the live view. */
function open(cell, seed) {
  const { base } = sweep.doc;
  handlers.open(base.scenario, runOverrides(base, sweep.spec, cellValues(sweep.axes, cell), seed));
}

/** For tests: the sweep on screen and where a cell is drawn (client pixels). */
export const debug = {
  get sweep() { return sweep && { id: sweep.id, state: sweep.view?.state, done: sweep.view?.done, total: sweep.view?.total, axes: sweep.axes, cell: sweep.cell, rows: sweep.rows?.length ?? 0 }; },
  cellClient(cell) {
    if (!sweep?.layout) return null;
    const r = el.heat.getBoundingClientRect();
    const c = cellCentre(sweep.layout, cellIndices(sweep.axes, cell));
    return { x: r.left + c.x, y: r.top + c.y };
  },
};
