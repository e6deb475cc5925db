// The panel's typed entries against the real server: a weight typed exactly and reset to the
// scenario's default, the solver and model settings, and the LQR folder's K and poles checked
// against the model's own A, B (POST /api/linearize) by invariants of A + BK.
import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { clickButton, clickSlider, controller, debug, inTab, selectOption, sessionView, useServerAndBrowser } from './harness.mjs';

const env = useServerAndBrowser();
const withPage = (hash, body, options = {}) => inTab(env.browser, `${env.server.url}/${hash}`, body, options);

const post = async (path, body) => (await fetch(`${env.server.url}${path}`, {
  method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body),
})).json();

async function typeInto(page, label, text) {
  const box = page.locator(`input[aria-label="${label}"]`);
  await box.scrollIntoViewIfNeeded();
  await box.fill(text);
  await box.press('Enter');
}

async function openFolder(page, title) {
  const t = page.locator('#controls .lil-title', { hasText: title }).first();
  await t.scrollIntoViewIfNeeded();
  if ((await t.getAttribute('aria-expanded')) === 'false') await t.click();
}

// A row of the "Solver & model" folder (the MPC folder has a "max iterations" too).
const setting = (page, label) => page.locator('#controls .lil-gui:has(> .lil-title:text-is("Solver & model")) .lil-controller')
  .filter({ has: page.locator('.lil-name', { hasText: new RegExp(`^${label.replace(/[()]/g, '\\$&')}$`) }) }).first();

/** A lil-gui number box by its label: fill, then leave it (the edit is sent on finish). */
async function typeSetting(page, label, text) {
  const box = setting(page, label).locator('input');
  await box.scrollIntoViewIfNeeded();
  await box.fill(text);
  await box.press('Enter');
}

const waitForPlanAfter = (page, revision) => page.waitForFunction(
  (rev) => window.__quadlab.app.plan?.revision > rev, revision, { timeout: 15_000 });
const planRevision = (page) => debug(page, () => window.__quadlab.app.plan.revision);

// Real 6×6 determinant by elimination with partial pivoting.
function det(M) {
  const a = M.map((row) => [...row]);
  let d = 1;
  for (let c = 0; c < 6; c++) {
    let p = c;
    for (let r = c + 1; r < 6; r++) if (Math.abs(a[r][c]) > Math.abs(a[p][c])) p = r;
    if (p !== c) [a[p], a[c], d] = [a[c], a[p], -d];
    d *= a[c][c];
    for (let r = c + 1; r < 6; r++) {
      const f = a[r][c] / a[c][c];
      for (let k = c; k < 6; k++) a[r][k] -= f * a[c][k];
    }
  }
  return d;
}

// "a ± bi" is two eigenvalues, "a" one: as [re, im] pairs.
function parseEigenvalues(items) {
  return items.flatMap((text) => {
    const m = text.match(/^(-?[\d.e-]+)(?: ± ([\d.e-]+)i)?$/);
    assert.ok(m, `an eigenvalue as text: "${text}"`);
    const re = Number(m[1]);
    return m[2] ? [[re, Number(m[2])], [re, -Number(m[2])]] : [[re, 0]];
  });
}

describe('the panel: typed weights, settings and the LQR folder', () => {
  test('a typed Q is sent exactly, a refused R sends nothing, and ↺ returns to the scenario default', async () => {
    await withPage('#scenario=hover', async (page) => {
      let patches = 0;
      page.on('request', (r) => r.method() === 'PATCH' && patches++);
      let rev = await planRevision(page);
      await typeInto(page, 'Q x value', '123.456');
      await waitForPlanAfter(page, rev);
      assert.equal((await sessionView(env.server.url, page)).spec.controller.Q[0], 123.456, 'every digit reaches the server');
      const log10 = await debug(page, () => window.__quadlab.params.q0);
      assert.ok(Math.abs(log10 - Math.log10(123.456)) < 1e-9, `the slider moved to log10(123.456): ${log10}`);

      const before = patches;
      await typeInto(page, 'R u1 value', '-2');
      await page.locator('#toasts .toast-error', { hasText: 'R u1: must be > 0' }).waitFor({ timeout: 5000 });
      assert.equal(patches, before, 'a refused entry sends no PATCH');
      assert.equal(await page.locator('input[aria-label="R u1 value"]').inputValue(), '1', 'the box shows the weight in force');

      // Q = 0 is allowed (positive semi-definite), though the slider cannot show it.
      rev = await planRevision(page);
      await typeInto(page, 'Q ω value', '0');
      await waitForPlanAfter(page, rev);
      assert.equal((await sessionView(env.server.url, page)).spec.controller.Q[5], 0);

      const defaults = await (await fetch(`${env.server.url}/api/scenarios/hover`)).json();
      rev = await planRevision(page);
      await page.locator('button[aria-label="reset Q x"]').click();
      await waitForPlanAfter(page, rev);
      const view = await sessionView(env.server.url, page);
      assert.equal(view.spec.controller.Q[0], defaults.controller.Q[0], 'Q x back to the scenario default');
      assert.equal(view.spec.controller.Q[5], 0, 'the other weights keep their edits');
      assert.equal(await page.locator('input[aria-label="Q x value"]').inputValue(), String(defaults.controller.Q[0]));
    });
  });

  test('solver and model settings: mass changes the hover thrust to m·g/2, the initial state flies after a reset', async () => {
    await withPage('#scenario=hover', async (page) => {
      await openFolder(page, 'Solver & model');
      let rev = await planRevision(page);
      await typeSetting(page, 'mass (kg)', '0.8');
      await waitForPlanAfter(page, rev);
      const view = await sessionView(env.server.url, page);
      assert.equal(view.spec.model.mass, 0.8);
      // At rest each rotor carries half the weight: u = m g / 2 (ERRATA, "Model").
      const hover = (0.8 * view.spec.model.gravity) / 2;
      await page.waitForFunction((u) => {
        const last = window.__quadlab.log.last;
        return last && Math.abs(last.u[0] - u) < 1e-3 && Math.abs(last.u[1] - u) < 1e-3;
      }, hover, { timeout: 15_000 });

      for (const [label, text, read, want] of [
        ['max iterations', '20', (s) => s.controller.max_iterations, 20],
        ['tolerance (relative)', '0.0001', (s) => s.controller.tolerance, 1e-4],
        ['horizon (steps)', '1500', (s) => s.horizon, 1500],
        ['inertia (kg·m²)', '0.2', (s) => s.model.inertia, 0.2],
        ['arm (m)', '0.25', (s) => s.model.arm, 0.25],
      ]) {
        rev = await planRevision(page);
        await typeSetting(page, label, text);
        await waitForPlanAfter(page, rev);
        assert.equal(read((await sessionView(env.server.url, page)).spec), want, label);
      }
      rev = await planRevision(page);
      await setting(page, 'integrator').locator('select').selectOption('rk4');
      await waitForPlanAfter(page, rev);
      assert.equal((await sessionView(env.server.url, page)).spec.model.integrator, 'rk4');

      await openFolder(page, 'Initial state');
      rev = await planRevision(page);
      await typeSetting(page, 'x (m)', '1.5');
      await waitForPlanAfter(page, rev);
      assert.deepEqual((await sessionView(env.server.url, page)).spec.initial_state, [1.5, 0, 0, 0, 0, 0]);
      await clickButton(page, '⟲ reset');
      await page.waitForFunction(() => {
        const log = window.__quadlab.log;
        return log.length > 0 && log.n[0] === 0 && !log.restartPending;
      }, null, { timeout: 10_000 });
      assert.equal(await debug(page, () => window.__quadlab.log.z[0][0]), 1.5, 'step 0 of the new run starts at x = 1.5');
    });
  });

  test('a setting the server refuses is a toast naming the field, and the box shows the spec in force', async () => {
    await withPage('#scenario=hover', async (page) => {
      await openFolder(page, 'Solver & model');
      await typeSetting(page, 'mass (kg)', '-1');
      await page.locator('#toasts .toast-error', { hasText: 'model.mass' }).waitFor({ timeout: 5000 });
      await page.waitForFunction(() => window.__quadlab.app.spec.model.mass === 0.6, null, { timeout: 5000 });
      assert.equal(await setting(page, 'mass (kg)').locator('input').inputValue(), '0.6');
      assert.equal((await sessionView(env.server.url, page)).spec.model.mass, 0.6);
    }, { expectedErrors: [/status of 422/] });
  });

  test('LQR: the folder shows the flying K, and poles whose sum and product are the trace and det of A + BK', async () => {
    await withPage('#scenario=hover', async (page) => {
      await openFolder(page, 'LQR gain');
      const check = async () => {
        const { model } = (await sessionView(env.server.url, page)).spec;
        const K = await debug(page, () => window.__quadlab.app.plan.gains.K);
        await page.locator('.lqr-eigenvalues li', { hasNotText: '…' }).first().waitFor({ timeout: 10_000 });
        const shownK = await page.locator('.lqr-K td').allTextContents();
        assert.equal(shownK.length, 12);
        shownK.forEach((text, i) => {
          const k = K[Math.floor(i / 6)][i % 6];
          assert.ok(Math.abs(Number(text) - k) <= 5e-3 * Math.abs(k) + 1e-12, `K entry ${i}: ${text} vs ${k}`);
        });
        const { A, B } = await post('/api/linearize', { model });
        const M = A.map((row, i) => row.map((a, j) => a + B[i][0] * K[0][j] + B[i][1] * K[1][j]));
        const eig = parseEigenvalues(await page.locator('.lqr-eigenvalues li').allTextContents());
        assert.equal(eig.length, 6, 'six poles');
        const trace = M.reduce((s, row, i) => s + row[i], 0);
        const sum = eig.reduce((s, [re]) => s + re, 0);
        assert.ok(Math.abs(sum - trace) < 1e-5, `Σλ ${sum} vs trace ${trace}`);
        const prod = eig.reduce(([pr, pi], [re, im]) => [pr * re - pi * im, pr * im + pi * re], [1, 0]);
        const d = det(M);
        assert.ok(Math.abs(prod[0] - d) < 1e-4 * Math.abs(d) && Math.abs(prod[1]) < 1e-4 * Math.abs(d), `Πλ ${prod} vs det ${d}`);
        const radius = Number(await page.locator('.lqr-radius output').textContent());
        const largest = Math.max(...eig.map(([re, im]) => Math.hypot(re, im)));
        assert.ok(Math.abs(radius - largest) < 1e-5, `spectral radius ${radius} vs max |λ| ${largest}`);
        assert.match(await page.locator('.lqr-radius').textContent(), /stable \(< 1\)/);
        return K;
      };
      const K0 = await check();
      const rev = await planRevision(page);
      await clickSlider(page, 'Q x', 0.95);
      await waitForPlanAfter(page, rev);
      await page.waitForFunction((k) => {
        const td = document.querySelectorAll('.lqr-K td');
        return td.length === 12 && Number(td[0].textContent) !== Number(k[0][0].toPrecision(3));
      }, K0, { timeout: 10_000 });
      const K1 = await check();
      assert.ok(Math.abs(K1[0][0]) > Math.abs(K0[0][0]), 'a heavier Q x gives a stiffer x gain');

      await selectOption(page, 'controller', 'ilqr');
      await page.waitForFunction(() => !window.__quadlab.lqrInfo().shown, null, { timeout: 10_000 });
    });
  });
});
