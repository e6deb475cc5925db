// The bar under the scene: play/pause and speed of a replay, the scrubber ("timeline"), the
// shown t and step, "Back to live", and "open run" (a file picker; a file dropped on the page
// opens too). It only shows what it is given and reports what the user did.
import { SPEEDS } from './replay.js';

let el = {};

/**
 * root: the document. on: scrub(index), toggle(), speed(x), live(), open(File) — a file picked
 * or dropped on the page.
 */
export function init(root, on) {
  const bar = root.querySelector('#timeline');
  el = {
    bar,
    play: bar.querySelector('#replay-play'),
    speed: bar.querySelector('#replay-speed'),
    scrubber: bar.querySelector('#replay-scrubber'),
    time: bar.querySelector('#replay-time'),
    live: bar.querySelector('#replay-live'),
    open: bar.querySelector('#replay-open'),
    file: bar.querySelector('#replay-file'),
  };
  el.speed.replaceChildren(...SPEEDS.map((s) => new Option(`${s}×`, String(s), s === 1, s === 1)));
  el.scrubber.addEventListener('input', () => on.scrub(Number(el.scrubber.value)));
  el.play.addEventListener('click', () => on.toggle());
  el.speed.addEventListener('change', () => on.speed(Number(el.speed.value)));
  el.live.addEventListener('click', () => on.live());
  el.open.addEventListener('click', () => el.file.click());
  el.file.addEventListener('change', () => {
    const [file] = el.file.files;
    el.file.value = ''; // the same file can be opened again
    if (file) on.open(file);
  });
  acceptDrops(root.defaultView, on.open);
}

// Only drags that carry files are taken; the page's other drags (targets, sliders) are not files.
function acceptDrops(win, open) {
  const carriesFiles = (e) => [...(e.dataTransfer?.types ?? [])].includes('Files');
  win.addEventListener('dragover', (e) => {
    if (!carriesFiles(e)) return;
    e.preventDefault();
    e.dataTransfer.dropEffect = 'copy';
  });
  win.addEventListener('drop', (e) => {
    if (!carriesFiles(e)) return;
    e.preventDefault(); // never navigate to the file
    const [file] = e.dataTransfer.files;
    if (file) open(file);
  });
}

/**
 * view: {mode 'live'|'replay', source 'live'|'file', name (of a file), index, length, t, n,
 * playing, speed}.
 */
export function show(view) {
  const replaying = view.mode === 'replay';
  el.bar.dataset.mode = view.mode;
  el.bar.dataset.source = view.source;
  el.scrubber.max = String(Math.max(0, view.length - 1));
  el.scrubber.value = String(view.index);
  el.scrubber.disabled = view.length === 0;
  el.play.textContent = view.playing ? '❚❚' : '▶';
  el.play.setAttribute('aria-label', view.playing ? 'pause replay' : 'play replay');
  el.play.setAttribute('aria-pressed', String(view.playing));
  el.speed.value = String(view.speed);
  el.live.disabled = !replaying;
  const where = view.t === undefined ? '' : `t = ${view.t.toFixed(2)} s · step ${view.n}`;
  const what = !replaying ? 'live' : view.source === 'file' ? `replay of ${view.name}` : 'replay';
  el.time.textContent = where ? `${what} · ${where}` : what;
  el.time.title = el.time.textContent; // a narrow scene cuts the text with an ellipsis
}
