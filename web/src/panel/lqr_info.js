// The LQR controller's numbers in the panel: the gain K flying (ERRATA: u = u* + K (z − z*)),
// the closed-loop eigenvalues of A + BK and their spectral radius, so a weight change shows
// what it does to the poles and not only to the curves. The eigenvalues come from POST /api/lqr
// for the session's model and weights (the same DARE about hover the session's LQR solves).
import * as api from '../core/api.js';

const STATES = ['x', 'vx', 'y', 'vy', 'θ', 'ω'];
let folder, body;
let asked = 0; // the newest request: an older answer is dropped

const num = (v, digits = 3) => (Math.abs(v) < 5e-13 ? '0' : Number(v.toPrecision(digits)).toString());

/** λ as text: "0.9871" or "0.9871 ± 0.0123i" for the first of a conjugate pair (the second is skipped). */
export function eigenText(eigenvalues) {
  const out = [];
  for (let i = 0; i < eigenvalues.length; i++) {
    const [re, im] = eigenvalues[i];
    const next = eigenvalues[i + 1];
    if (im !== 0 && next && Math.abs(next[0] - re) < 1e-12 * Math.max(1, Math.abs(re)) && Math.abs(next[1] + im) < 1e-12 * Math.max(1, Math.abs(im))) {
      out.push(`${num(re, 6)} ± ${num(Math.abs(im), 4)}i`);
      i++;
    } else {
      out.push(im === 0 ? num(re, 6) : `${num(re, 6)} ${im < 0 ? '−' : '+'} ${num(Math.abs(im), 4)}i`);
    }
  }
  return out;
}

/** Do two 2×6 gains agree to round-off? */
export function sameGain(a, b) {
  return a.length === b.length && a.every((row, i) => row.every((v, j) => Math.abs(v - b[i][j]) <= 1e-9 * (1 + Math.abs(v))));
}

/** Adds the folder (closed, hidden until an LQR plan arrives) under the panel's Weights. */
export function init(gui) {
  folder = gui.addFolder('LQR gain').close();
  gui.folders.find((f) => f._title === 'Weights')?.domElement.after(folder.domElement);
  body = document.createElement('div');
  body.className = 'lqr-info';
  folder.$children.append(body);
  folder.hide();
}

function table(K) {
  const head = `<tr><th></th>${STATES.map((s) => `<th>${s}</th>`).join('')}</tr>`;
  const rows = K.map((row, i) => `<tr><th>u${i + 1}</th>${row.map((v) => `<td>${num(v)}</td>`).join('')}</tr>`);
  return `<table class="lqr-K" aria-label="LQR gain K">${head}${rows.join('')}</table>`;
}

function render(K, lqr) {
  const radius = lqr?.spectral_radius;
  const verdict = radius === undefined ? '' : radius < 1 ? 'stable (< 1)' : 'not stable (≥ 1)';
  // The closed folder's title still tells the one number that says whether the loop is stable.
  folder.title(radius === undefined ? 'LQR gain' : `LQR gain · ρ = ${num(radius, 4)}`);
  body.innerHTML = `
    <p class="lqr-caption">K, with u = u* + K (z − z*)</p>
    ${table(K)}
    <p class="lqr-caption">closed-loop eigenvalues of A + BK</p>
    <ul class="lqr-eigenvalues" aria-label="closed-loop eigenvalues">${lqr ? eigenText(lqr.eigenvalues).map((e) => `<li>${e}</li>`).join('') : '<li>…</li>'}</ul>
    <p class="lqr-radius">spectral radius <output>${radius === undefined ? '…' : num(radius, 6)}</output> ${verdict}</p>`;
}

/** Shows the plan's gain when the controller is LQR (the folder hides otherwise). */
export async function show(spec, plan) {
  const K = plan?.gains?.K;
  const on = spec?.controller?.type === 'lqr' && plan?.controller === 'lqr' && Array.isArray(K);
  folder.show(on);
  if (!on) return;
  render(K, null);
  const id = ++asked;
  try {
    const lqr = await api.lqr({ model: spec.model, Q: spec.controller.Q, R: spec.controller.R });
    // The spec may already be a newer edit than the plan: show only poles that belong to the K shown.
    if (id === asked && sameGain(K, lqr.K)) render(K, lqr);
  } catch (err) {
    if (id === asked) body.querySelector('.lqr-eigenvalues').innerHTML = `<li>unavailable: ${err.message}</li>`;
  }
}

export const debug = () => ({ shown: !folder._hidden, text: body.textContent });
