// Issue 30, defects 1–3: a lost run's view, notices and distances. LQR on the flip flies off; the
// view that grew around it frames the run again after a reset or a controller change; the pill and
// the notice give the real distance (from the reference: LQR's plan is re-drawn from the vehicle,
// 0.00 m away); one notice per episode; a controller change past the horizon says that nothing
// re-plans; circle_pi4's pill gives its distance from the circle too.
import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { controller, debug, inTab, screenshotPath, selectOption, sleep, useServerAndBrowser } from './harness.mjs';

const env = useServerAndBrowser();
const hash = (scenario, speed, spec) => `#scenario=${scenario}&speed=${speed}&spec=${encodeURIComponent(JSON.stringify(spec))}`;
const withPage = (h, body, options = {}) => inTab(env.browser, `${env.server.url}/${h}`, body, options);

// The vehicle's distance from the reference at the newest step, as the frames say (m).
const referenceDistance = (page) => debug(page, () => {
  const { z, zDes } = window.__quadlab.log.last;
  return Math.hypot(z[0] - zDes[0], z[2] - zDes[2]);
});
const viewBox = (page) => debug(page, () => window.__quadlab.viewBox());
const covers = (view, [x0, y0, x1, y1]) => view[0] <= x0 && view[1] <= y0 && view[2] >= x1 && view[3] >= y1;
const metres = (text) => {
  const m = text.match(/(\d+(?:\.\d+)?) m/);
  return m ? Number(m[1]) : NaN;
};
const waitLost = (page, timeout = 30_000) => page.waitForFunction(() => window.__quadlab.app.run?.tracking === 'lost', null, { timeout, polling: 100 });
// The flip's reference: start (0, 0), its targets (1.5, 3) and (3, 0).
const FLIP_BOX = [0, 0, 3, 3];
const near = (a, b, rel = 0.25, abs = 1) => Math.abs(a - b) <= Math.max(abs, rel * b);

describe('a lost run (issue 30)', () => {
  test('LQR on the flip: the real distance on the pill and the notice; a reset and a new controller frame the run again', async () => {
    await withPage(hash('flip', 2, { controller: { type: 'lqr' } }), async (page) => {
      await waitLost(page);
      await sleep(2500); // let it fly off (and the view grow around it)
      const pill = await page.locator('#status-run').textContent();
      const far = await referenceDistance(page);
      assert.ok(far > 6, `the vehicle is far from the reference: ${far} m`);
      assert.match(pill, /lost \d/);
      assert.ok(near(metres(pill), far, 0.5, 2), `the pill "${pill}" gives the distance from the reference, ${far.toFixed(1)} m`);
      const notices = page.locator('#toasts .toast-lost');
      assert.equal(await notices.count(), 1, 'one notice');
      const notice = await notices.textContent();
      assert.doesNotMatch(notice, /0\.00 m/, notice);
      // Said when it turned lost: the distance then, past the server's 6 m from the reference.
      assert.ok(metres(notice) >= 4.8, `the notice gives the real distance: ${notice}`);
      const grown = await viewBox(page);
      await page.screenshot({ path: screenshotPath('lost-flip') });

      await page.locator('#scene canvas').click(); // focus the page (a plain click pushes nothing)
      await page.keyboard.press('r');
      await page.waitForFunction(() => window.__quadlab.log.last?.n < 50, null, { timeout: 10_000 });
      await sleep(300);
      const reset = await viewBox(page);
      assert.ok(covers(reset, FLIP_BOX), `after r the view shows the flip: ${reset}`);
      assert.ok(reset[2] - reset[0] < 20, `after r the view frames the flip again (was ${grown.map((v) => v.toFixed(0))}): ${reset.map((v) => v.toFixed(1))}`);
      assert.equal(await notices.count(), 0, 'the reset ends the episode: its notice goes');

      await waitLost(page);
      await sleep(1500);
      assert.equal(await notices.count(), 1, 'a new episode, one notice');
      const from = await debug(page, () => window.__quadlab.log.length);
      await selectOption(page, 'controller', 'ilqr');
      await page.waitForFunction(() => window.__quadlab.app.spec.controller.type === 'ilqr', null, { timeout: 10_000 });
      await sleep(300);
      // The view framed the flip and the vehicle where it was at the answer: somewhere on the
      // path flown since the switch (iLQR re-plans from there, and may bring it back).
      const { after, flown } = await debug(page, (k) => {
        const q = window.__quadlab;
        const xs = q.log.z[0].slice(k - 1);
        const ys = q.log.z[2].slice(k - 1);
        return { after: q.viewBox(), flown: [Math.min(...xs), Math.min(...ys), Math.max(...xs), Math.max(...ys)] };
      }, from);
      const wanted = [Math.min(0, flown[0]), Math.min(0, flown[1]), Math.max(3, flown[2]), Math.max(3, flown[3])];
      assert.ok(covers(after, FLIP_BOX), `after ilqr the view shows the flip: ${after}`);
      const size = Math.max(wanted[2] - wanted[0], wanted[3] - wanted[1]) + 2;
      const viewSize = Math.max(after[2] - after[0], after[3] - after[1]);
      assert.ok(viewSize <= 2 * size + 10, `no larger than the flip and the vehicle need (${wanted}): ${after}`);
      // Another controller ends the episode: LQR's notice goes (iLQR's own may follow, if still lost).
      assert.ok(await notices.count() <= 1, 'never two notices');
      if (await notices.count()) assert.doesNotMatch(await notices.textContent(), /LQR cannot fly/, 'LQR\'s notice went');
    });
  });

  test('past the horizon, a controller change says that nothing re-plans; the cost chart says why it is empty', async () => {
    await withPage(hash('flip', 4, { controller: { type: 'lqr' } }), async (page) => {
      await page.waitForFunction(() => window.__quadlab.app.run?.status === 'holding', null, { timeout: 30_000, polling: 100 });
      await selectOption(page, 'controller', 'mpc');
      const warn = page.locator('#toasts .toast-warn', { hasText: 're-plan needs a reset (r)' });
      await warn.waitFor({ timeout: 10_000 });
      assert.match(await warn.textContent(), /^mpc is set, but the run is past its horizon \(holding\): nothing re-plans/);
      // The hold law's re-tune is no MPC solve: the solver pill does not say "mpc: converged".
      await page.waitForFunction(() => /past the horizon/.test(document.querySelector('#status-solver').textContent), null, { timeout: 10_000 });
      assert.doesNotMatch(await page.locator('#status-solver').textContent(), /converged/);
      await sleep(500);
      const note = page.locator('#chart-cost .chart-note');
      assert.ok(await note.isVisible(), 'a note in the empty cost chart\'s place');
      assert.match(await note.textContent(), /past its horizon/);
      await page.screenshot({ path: screenshotPath('holding-mpc') });
      assert.ok((await page.locator('#toasts .toast-lost').count()) <= 1, 'never two lost notices');

      // Another scenario frames its own reference, however far the lost run took the view.
      await selectOption(page, 'scenario', 'hover');
      await page.waitForFunction(() => window.__quadlab.app.scenario === 'hover' && window.__quadlab.log.length > 5, null, { timeout: 20_000 });
      await sleep(300);
      const view = await viewBox(page);
      assert.ok(covers(view, [-0.5, -0.5, 0.5, 0.5]) && view[2] - view[0] < 20, `hover framed: ${view}`);
      assert.equal(await page.locator('#toasts .toast-lost').count(), 0, 'the lost notice went with the old session');
    });
  });

  test('circle_pi4: on plan, and the pill says how far the vehicle is from the circle', async () => {
    await withPage('#scenario=circle_pi4', async (page) => {
      await page.waitForFunction(() => window.__quadlab.log.length > 300 && window.__quadlab.app.run?.tracking, null, { timeout: 20_000 });
      // The pill and the newest frame read at once (the vehicle moves on between two reads).
      const { text, far } = await debug(page, () => {
        const { z, zDes } = window.__quadlab.log.last;
        return { text: document.querySelector('#status-run').textContent, far: Math.hypot(z[0] - zDes[0], z[2] - zDes[2]) };
      });
      const m = text.match(/ref (\d+\.\d+) m/);
      assert.ok(m, `the pill gives the distance from the reference: "${text}"`);
      assert.ok(Math.abs(Number(m[1]) - far) < 0.1, `"${text}" against ${far.toFixed(2)} m from the frames`);
      assert.ok(far > 0.1, `circle_pi4 cannot hold the circle: ${far} m off`);
    });
  });
});
