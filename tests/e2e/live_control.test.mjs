// Issue 9, "live control that never flies blind", in real Chromium against the real server:
// dragging a target re-plans, the arrow toward an off-screen vehicle, the tracking pill and its
// "lost" toast, mpc in the controller picker, and the re-plan chart. Tests that need a field
// today's server does not send yet (tracking, holding, controller mpc) skip with a message.
import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import {
  PNG, clickButton, clickSlider, controller, debug, screenshotPath, selectOption, sessionView, sleep, inTab,
  useServerAndBrowser,
} from './harness.mjs';
import { matches } from './pixels.mjs';

const env = useServerAndBrowser();
const REFERENCE = [0xc7, 0x7d, 0xff]; // scene.js COLORS.reference: the target's pose marker
const ARROW = [0xff, 0xd5, 0x4a]; // style.css #offscreen

const withPage = (hash, body, options = {}) => inTab(env.browser, `${env.server.url}/${hash}`, body, options);
const lastState = (page) => debug(page, () => window.__quadlab.log.last);
const toClient = (page, x, y) => debug(page, ([wx, wy]) => window.__quadlab.worldToClient(wx, wy), [x, y]);

/** Every PATCH body the page sends and the revision its answer carries, and every push command. */
function watchRequests(page) {
  const seen = { patches: [], pushes: [] };
  page.on('request', (req) => {
    if (req.method() === 'PATCH') seen.patches.push({ body: req.postDataJSON(), req });
    if (req.url().endsWith('/commands') && req.postDataJSON()?.action === 'push') seen.pushes.push(req.postDataJSON());
  });
  return seen;
}

async function post(path, body) {
  const res = await fetch(`${env.server.url}${path}`, {
    method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(body),
  });
  const text = await res.text();
  assert.equal(res.status, 200, `${path}: ${text}`);
  return JSON.parse(text);
}

const push = async (page, impulse) => {
  const id = await debug(page, () => window.__quadlab.sessionId);
  return post(`/api/sessions/${id}/commands`, { action: 'push', impulse });
};

/** The run's first status carrying `tracking`, or null if the server sends none within 3 s. */
async function trackingSupported(page) {
  try {
    await page.waitForFunction(() => window.__quadlab.app.run && 'tracking' in window.__quadlab.app.run, null, { timeout: 3000 });
    return true;
  } catch {
    return false;
  }
}

const overlaps = (a, b) => a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;

describe('live control (issue 9)', () => {
  test('dragging the target marker PATCHes reference.target, pushes nothing, and the plan follows', async () => {
    await withPage('#scenario=hover', async (page) => {
      const seen = watchRequests(page);
      const before = await debug(page, () => ({ spec: window.__quadlab.app.spec, plan: window.__quadlab.app.plan }));
      const [tx, , ty] = before.spec.reference.target;
      const from = await toClient(page, tx, ty);

      // A plain click on the marker: neither an edit nor a push.
      await page.mouse.click(from.x, from.y);
      await sleep(400);
      assert.deepEqual([seen.patches.length, seen.pushes.length], [0, 0], 'a click on the marker sends nothing');

      const goal = { x: 1, y: 1 };
      const to = await toClient(page, goal.x, goal.y);
      await page.mouse.move(from.x, from.y);
      await page.mouse.down();
      await page.mouse.move(to.x, to.y, { steps: 12 });
      await page.mouse.up();
      await page.waitForFunction(() => window.__quadlab.app.overrides.reference?.target, null, { timeout: 5000 });
      await sleep(300); // the last PATCH of the drag lands
      assert.ok(seen.patches.length >= 1, 'the drag sent PATCHes');
      assert.equal(seen.pushes.length, 0, 'a drag on the marker does not push the vehicle');
      const last = seen.patches.at(-1);
      const target = last.body.spec.reference.target;
      assert.ok(Math.abs(target[0] - goal.x) < 0.05 && Math.abs(target[2] - goal.y) < 0.05, `PATCH target ${target}`);
      assert.deepEqual([target[1], target[3], target[4], target[5]], [0, 0, 0, 0], 'θ and velocities kept');
      const answer = await (await last.req.response()).json();
      const view = await sessionView(env.server.url, page);
      assert.deepEqual(view.spec.reference.target, target, 'the server holds the dropped target');

      // A new plan for that revision, flying to the new target: the frames' reference and the plan's end.
      await page.waitForFunction((rev) => window.__quadlab.app.plan.revision >= rev, answer.revision, { timeout: 10_000 });
      await page.waitForFunction(([x, y]) => {
        const z = window.__quadlab.log.last.zDes;
        return Math.abs(z[0] - x) < 1e-9 && Math.abs(z[2] - y) < 1e-9;
      }, [target[0], target[2]], { timeout: 5000 });
      const plan = await debug(page, () => window.__quadlab.app.plan);
      assert.notDeepEqual(plan.z, before.plan.z, 'the new plan differs');
      const end = plan.z.at(-1);
      assert.ok(Math.hypot(end[0] - target[0], end[2] - target[2]) < 0.3, `the plan ends near the target: (${end[0]}, ${end[2]})`);

      // On screen: the pose marker is drawn at the new target and no longer at the old one.
      await sleep(200);
      const canvas = page.locator('#scene canvas');
      const box = await canvas.boundingBox();
      const png = PNG.sync.read(await canvas.screenshot({ path: screenshotPath('target-dragged') }));
      const now = await toClient(page, target[0], target[2]);
      const old = await toClient(page, tx, ty);
      const at = (c) => matches(png, REFERENCE, c.x - box.x, c.y - box.y, 12, 30).length;
      assert.ok(at(now) > 10, `marker pixels at the new target: ${at(now)}`);
      assert.ok(at(old) < 5, `marker pixels left at the old target: ${at(old)}`);
    });
  });

  test('flip: dragging the final marker moves the last segment\'s target and iLQR re-plans to it', async () => {
    await withPage('#scenario=flip', async (page) => {
      const seen = watchRequests(page);
      const before = await debug(page, () => window.__quadlab.app.spec.controller.schedule);
      const [tx, , ty] = before.at(-1).target; // (3, 0), θ = 2π
      const from = await toClient(page, tx, ty);
      const to = await toClient(page, tx, ty + 1);
      await page.mouse.move(from.x, from.y);
      await page.mouse.down();
      await page.mouse.move(to.x, to.y, { steps: 6 });
      await page.mouse.up();
      await page.waitForFunction(() => window.__quadlab.app.overrides.controller?.schedule, null, { timeout: 5000 });
      await sleep(300);
      assert.equal(seen.pushes.length, 0, 'no push');
      const last = seen.patches.at(-1);
      const schedule = last.body.spec.controller.schedule;
      assert.equal(schedule.length, before.length, 'the whole schedule is sent (arrays replace)');
      assert.deepEqual(schedule.slice(0, -1), before.slice(0, -1), 'the other segments are unchanged');
      const target = schedule.at(-1).target;
      assert.ok(Math.abs(target[0] - tx) < 0.05 && Math.abs(target[2] - (ty + 1)) < 0.05, `final target ${target}`);
      assert.equal(target[4], before.at(-1).target[4], 'θ = 2π kept');
      const answer = await (await last.req.response()).json();
      await page.waitForFunction((rev) => window.__quadlab.app.plan.revision >= rev, answer.revision, { timeout: 30_000 });
      const end = (await debug(page, () => window.__quadlab.app.plan)).z.at(-1);
      assert.ok(Math.hypot(end[0] - target[0], end[2] - target[2]) < 0.3, `the new plan ends at (${end[0]}, ${end[2]})`);
      await page.screenshot({ path: screenshotPath('flip-target-dragged') });
    });
  });

  test('a vehicle pushed off screen gets an arrow at the edge pointing at it, with its distance', async () => {
    await withPage('#scenario=hover', async (page) => {
      assert.equal(await page.locator('#offscreen').isVisible(), false, 'no arrow while the vehicle is in view');
      await push(page, [40, 0, 0]); // 40 m/s to the right
      const sceneBox = await page.locator('#scene').boundingBox();
      await page.waitForFunction((right) => {
        const q = window.__quadlab;
        const z = q.log.last.z;
        return q.worldToClient(z[0], z[2]).x > right + 100;
      }, sceneBox.x + sceneBox.width, { timeout: 10_000, polling: 20 });
      await clickButton(page, 'pause');
      await page.waitForFunction(() => window.__quadlab.app.run?.status === 'paused');
      await sleep(300);
      const arrow = page.locator('#offscreen');
      assert.ok(await arrow.isVisible(), 'the arrow shows');
      const [x, , y] = (await lastState(page)).z;
      const vehicle = await toClient(page, x, y);
      const centre = { x: sceneBox.x + sceneBox.width / 2, y: sceneBox.y + sceneBox.height / 2 };
      const want = Math.atan2(vehicle.y - centre.y, vehicle.x - centre.x);
      const angle = Number(await arrow.getAttribute('data-angle'));
      assert.ok(Math.abs(angle - want) < 0.05, `arrow angle ${angle} vs the vehicle's direction ${want}`);
      assert.ok(Math.abs(want) < 0.5, `pushed right, the vehicle is to the right: ${want}`);
      const box = await arrow.locator('svg').boundingBox();
      const head = { x: box.x + box.width / 2, y: box.y + box.height / 2 };
      assert.ok(head.x > sceneBox.x + sceneBox.width - 40, `at the right edge: ${JSON.stringify(box)}`);
      // On the line from the view's centre to the vehicle: the cross product is ~0.
      const [ux, uy] = [vehicle.x - centre.x, vehicle.y - centre.y];
      const off = Math.abs(ux * (head.y - centre.y) - uy * (head.x - centre.x)) / Math.hypot(ux, uy);
      assert.ok(off < 3, `the head is ${off.toFixed(1)} px off the line to the vehicle`);
      const shown = Number((await arrow.locator('.offscreen-distance').textContent()).replace(/ m$/, ''));
      const pxPerM = (await toClient(page, 1, 0)).x - (await toClient(page, 0, 0)).x;
      const metres = Math.hypot(vehicle.x - centre.x, vehicle.y - centre.y) / pxPerM;
      assert.ok(Math.abs(shown - metres) < Math.max(0.6, 0.05 * metres), `label ${shown} m vs ${metres.toFixed(1)} m`);

      // The pixels: the arrow's yellow, and its tip (the right end) on the vehicle's side.
      const png = PNG.sync.read(await page.locator('#scene').screenshot({ path: screenshotPath('offscreen-arrow') }));
      const [hx, hy] = [head.x - sceneBox.x, head.y - sceneBox.y];
      const yellow = matches(png, ARROW, hx, hy, box.width / 2, 20);
      assert.ok(yellow.length > 40, `arrow pixels: ${yellow.length}`);
      // The head's tip reaches further from its centre than its tail, and the tail half is the taller.
      const xs = yellow.map(([px]) => px);
      const [tip, tail] = [Math.max(...xs) - hx, hx - Math.min(...xs)];
      const spread = (half) => { const ys = half.map(([, py]) => py); return Math.max(...ys) - Math.min(...ys); };
      const [front, rear] = [spread(yellow.filter(([px]) => px > hx + 1)), spread(yellow.filter(([px]) => px < hx - 1))];
      assert.ok(tip > tail && rear > 1.5 * front, `an arrowhead pointing right: reaches ${tip} px ahead, ${tail} px behind; heights ${front} / ${rear} px`);

      // Clicking it brings the vehicle into view.
      await arrow.click();
      await sleep(300);
      assert.equal(await arrow.isVisible(), false, 'the arrow hides once the vehicle is in view');
      const back = await toClient(page, x, y);
      assert.ok(Math.hypot(back.x - centre.x, back.y - centre.y) < 5, 'the view is centred on the vehicle');
    });
  });

  test('the tracking pill turns from on plan to off plan or lost, and lost shows one toast clear of the charts', async (t) => {
    await withPage('#scenario=hover', async (page) => {
      if (!await trackingSupported(page)) {
        t.skip('the server sends no "tracking" in status events yet (issue 9 server part)');
        return;
      }
      const pill = page.locator('#status-run');
      await page.waitForFunction(() => document.querySelector('#status-run').dataset.tracking === 'on_plan', null, { timeout: 5000 });
      assert.match(await pill.textContent(), /on plan \d/);
      const tint = async (name) => {
        const png = PNG.sync.read(await pill.screenshot({ path: screenshotPath(name) }));
        const i = (Math.floor(png.height / 2) * png.width + 4) * 4; // inside the pill, left of the text
        return [png.data[i], png.data[i + 1], png.data[i + 2]];
      };
      const green = await tint('pill-on-plan');
      assert.ok(green[1] > green[0] && green[1] > green[2], `on plan is green-tinted: ${green}`);

      await push(page, [60, 60, 0]);
      await page.waitForFunction(() => ['off_plan', 'lost'].includes(window.__quadlab.app.run.tracking), null, { timeout: 10_000 });
      await page.waitForFunction(() => window.__quadlab.app.run.tracking === 'lost', null, { timeout: 10_000 }).catch(() => {});
      const run = await debug(page, () => window.__quadlab.app.run);
      await sleep(200);
      const [r, g, b] = await tint(`pill-${run.tracking}`);
      assert.ok(r > g && r > b, `${run.tracking} is amber or red: ${[r, g, b]}`);
      assert.match(await pill.textContent(), run.tracking === 'lost' ? /lost \d/ : /off plan \d/);
      if (run.tracking !== 'lost') {
        t.diagnostic(`the push left the vehicle ${run.tracking} (error ${run.tracking_error} m), not lost: no toast to check`);
        return;
      }
      const toast = page.locator('#toasts .toast-lost');
      await toast.waitFor({ state: 'visible', timeout: 5000 });
      assert.match(await toast.textContent(), /^The vehicle left its plan by \d+(\.\d+)? m: LQR cannot fly this reference; try iLQR or MPC, or reset/);
      const box = await toast.boundingBox();
      for (const chart of ['#chart-position', '#chart-attitude']) {
        assert.ok(!overlaps(box, await page.locator(chart).boundingBox()), `the toast does not cover ${chart}`);
      }
      await page.screenshot({ path: screenshotPath('lost-toast') });
      await sleep(2500); // more status events, still lost: no second toast
      assert.equal(await page.locator('#toasts .toast-lost').count(), 1, 'one toast per episode');
    });
  });

  test('after the horizon the pill says holding', async (t) => {
    const spec = encodeURIComponent(JSON.stringify({ horizon: 100 })); // 1 s
    await withPage(`#scenario=hover&spec=${spec}`, async (page) => {
      await page.waitForFunction(() => window.__quadlab.app.run?.step > 100, null, { timeout: 10_000 });
      await sleep(1200); // a status event after the horizon
      const status = await debug(page, () => window.__quadlab.app.run.status);
      if (status === 'finished') {
        t.skip('the server still says "finished" past the horizon (issue 9 renames it "holding")');
        return;
      }
      assert.equal(status, 'holding');
      assert.match(await page.locator('#status-run').textContent(), /^holding/);
      const n0 = (await lastState(page)).n;
      await sleep(500);
      assert.ok((await lastState(page)).n > n0 + 10, 'the hold law flies on: steps keep coming');
    });
  });

  test('mpc in the controller picker: its settings PATCH controller.mpc and re-plans stream cheaply', async (t) => {
    await withPage('#scenario=circle', async (page) => {
      const seen = watchRequests(page);
      const options = await controller(page, 'controller').locator('option').allTextContents();
      assert.deepEqual(options, ['lqr', 'tvlqr', 'ilqr', 'mpc']);
      const answered = page.waitForResponse((res) => res.request().method() === 'PATCH');
      await selectOption(page, 'controller', 'mpc');
      const res = await answered;
      if (res.status() === 422) {
        // Today's server: the page falls back to what the server flies and says why.
        await page.locator('#toasts .toast-error', { hasText: 'mpc' }).first().waitFor({ timeout: 5000 });
        await page.waitForFunction(() => window.__quadlab.params.controller === 'tvlqr', null, { timeout: 5000 });
        assert.equal(await page.locator('#controls .lil-title', { hasText: /^MPC$/ }).isVisible(), false, 'no MPC folder');
        t.skip('the server rejects controller type "mpc" with 422 (issue 9 server part)');
        return;
      }
      assert.equal(res.status(), 200);
      assert.deepEqual(seen.patches[0].body, { spec: { controller: { type: 'mpc' } } });
      assert.ok(await controller(page, 'horizon').isVisible(), 'the MPC folder shows its settings');
      await page.waitForFunction(() => window.__quadlab.app.plan.controller === 'mpc', null, { timeout: 10_000 });

      await clickSlider(page, 'horizon', 0.2);
      await page.waitForFunction(() => window.__quadlab.app.overrides.controller?.mpc?.horizon != null, null, { timeout: 5000 });
      const sent = seen.patches.at(-1).body.spec.controller.mpc;
      assert.deepEqual(Object.keys(sent), ['horizon']);
      const wanted = await debug(page, () => window.__quadlab.params.mpc_horizon);
      assert.equal(sent.horizon, wanted);
      await sleep(500);
      assert.equal((await sessionView(env.server.url, page)).spec.controller.mpc.horizon, wanted, 'the server holds it');

      // Re-plans: many plan events over a moving window, drawn into one reused buffer.
      const before = await debug(page, () => ({ stats: window.__quadlab.sceneStats(), solves: window.__quadlab.app.solves.n.length, start: window.__quadlab.app.plan.start_step }));
      await sleep(3000);
      const after = await debug(page, () => ({ stats: window.__quadlab.sceneStats(), solves: window.__quadlab.app.solves.n.length, start: window.__quadlab.app.plan.start_step }));
      const plans = after.stats.plans - before.stats.plans;
      console.log(`mpc: ${plans} plans in 3 s, ${after.stats.planAllocations} plan buffers in all`);
      assert.ok(plans >= 5, `re-plans arrive continuously: ${plans} in 3 s`);
      assert.ok(after.start > before.start, `the window moves: start step ${before.start} → ${after.start}`);
      assert.ok(after.solves > before.solves, 'the re-plan chart grows');
      assert.ok(after.stats.planAllocations <= 4, `plan buffers reused: ${after.stats.planAllocations} allocated`);
      await page.screenshot({ path: screenshotPath('mpc') });
    }, { expectedErrors: [/status of 422/] });
  });

  test('the re-plan chart: axis titles, and a point with solve time and iterations per re-solve', async () => {
    await withPage('#scenario=flip', async (page) => {
      const labels = await page.locator('#chart-solves .u-label').allTextContents();
      assert.deepEqual(labels.map((l) => l.trim()).filter(Boolean).sort(), ['iterations', 're-plan', 'solve (ms)']);
      const first = await debug(page, () => window.__quadlab.app.solves);
      assert.equal(first.n.length, 1);
      const plan = await debug(page, () => window.__quadlab.app.plan);
      assert.deepEqual([first.ms[0], first.iterations[0]], [plan.solver.solve_ms, plan.solver.iterations]);
      await clickSlider(page, 'Q θ', 0.7);
      await page.waitForFunction(() => window.__quadlab.app.solves.n.length === 2, null, { timeout: 30_000 });
      // Drawn at the next animation frame; a loaded machine (CI under a parallel build) delays it.
      await page.waitForFunction(() => window.__quadlab.plotLengths().solves === 2, null, { timeout: 10_000 });
      const png = PNG.sync.read(await page.locator('#chart-solves').screenshot({ path: screenshotPath('replan-chart') }));
      const ms = matches(png, ARROW, png.width / 2, png.height / 2, png.width, 40); // the solve-time line: #ffd54a
      const it = matches(png, [0x4f, 0xc3, 0xf7], png.width / 2, png.height / 2, png.width, 40);
      assert.ok(ms.length > 10 && it.length > 10, `the two series drawn: ${ms.length} and ${it.length} px`);
    });
  });
});
