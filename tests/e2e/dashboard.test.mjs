// The dashboard against the real server in real Chromium: pixels, edits, links. The stream on the
// wire (reconnects, exports, resets) is stream.test.mjs.
import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import {
  PNG, clickButton, clickSlider, controller, debug, screenshotPath,
  selectOption, sessionView, setCheckbox, sleep, waitForRun, inTab, useServerAndBrowser,
} from './harness.mjs';
import { COLOURS, angleDiff, colourExtent, columnCount, drawnAngle, matches } from './pixels.mjs';

const TWO_PI = 2 * Math.PI;
const env = useServerAndBrowser();

/** A fresh tab per test (one EventSource each). */
const withPage = (hash, body, { base = env.server.url, expectedErrors } = {}) =>
  inTab(env.browser, `${base}/${hash}`, body, { expectedErrors });

const lastState = (page) => debug(page, () => window.__quadlab.log.last);

/** The scene canvas as pixels, with the client → canvas offset and the metres-to-pixels scale. */
async function sceneShot(page, name) {
  const canvas = page.locator('#scene canvas');
  const box = await canvas.boundingBox();
  const png = PNG.sync.read(await canvas.screenshot({ path: screenshotPath(name) }));
  const toCanvas = async (x, y) => {
    const c = await debug(page, ([wx, wy]) => window.__quadlab.worldToClient(wx, wy), [x, y]);
    return [c.x - box.x, c.y - box.y];
  };
  const [x0] = await toCanvas(0, 0);
  const [x1] = await toCanvas(1, 0);
  return { png, toCanvas, pxPerM: x1 - x0 };
}

describe('quadlab dashboard', () => {
  test('loads without console errors and draws the vehicle with u1 at body +x', async () => {
    await withPage('#scenario=hover', async (page) => {
      await clickButton(page, 'pause');
      await page.waitForFunction(() => window.__quadlab.app.run?.status === 'paused');
      await sleep(300); // let the last frame render
      const state = await lastState(page);
      const [x, , y, , theta] = state.z;
      const canvas = page.locator('#scene canvas');
      const box = await canvas.boundingBox();
      const png = PNG.sync.read(await canvas.screenshot({ path: screenshotPath('vehicle') }));
      const centre = await debug(page, ([wx, wy]) => window.__quadlab.worldToClient(wx, wy), [x, y]);
      const right = await debug(page, ([wx, wy]) => window.__quadlab.worldToClient(wx, wy), [x + 1, y]);
      const pxPerM = right.x - centre.x;
      const [cx, cy] = [centre.x - box.x, centre.y - box.y];

      const body = matches(png, [0xe6, 0xed, 0xf3], cx, cy, 0.25 * pxPerM);
      assert.ok(body.length >= 10, `vehicle body pixels near (${cx.toFixed(0)}, ${cy.toFixed(0)}): ${body.length}`);
      assert.equal(matches(png, [0xe6, 0xed, 0xf3], cx - 2 * pxPerM, cy, 0.25 * pxPerM).length, 0, 'no vehicle 2 m away');

      // Near θ = 0 rotor 1 (orange) sits right of the centre, rotor 2 (blue) left of it.
      assert.ok(Math.abs(theta) < 0.3, `hover θ = ${theta}`);
      const meanX = (pts) => pts.reduce((s, p) => s + p[0], 0) / pts.length;
      const rotor1 = matches(png, [0xff, 0x8a, 0x3d], cx, cy, 0.35 * pxPerM);
      const rotor2 = matches(png, [0x3d, 0xb8, 0xff], cx, cy, 0.35 * pxPerM);
      assert.ok(rotor1.length > 5 && rotor2.length > 5, `rotor pixels: u1 ${rotor1.length}, u2 ${rotor2.length}`);
      assert.ok(meanX(rotor1) > cx && meanX(rotor2) < cx, 'u1 at body +x');
      // Paused, the charts show the whole run rather than the rolling window.
      const [steps, lengths] = await debug(page, () => [window.__quadlab.log.length, window.__quadlab.plotLengths()]);
      assert.equal(lengths.position, steps);
      await page.screenshot({ path: screenshotPath('hover-paused') });
    });
  });

  test('frames arrive and the plots grow', async () => {
    await withPage('#scenario=hover', async (page) => {
      const chart = page.locator('.chart canvas').first(); // the position chart: x (m) and y (m)
      const shot = async (name) => PNG.sync.read(await chart.screenshot({ path: screenshotPath(name) }));
      const before = await debug(page, () => ({ steps: window.__quadlab.log.length, plots: window.__quadlab.plotLengths() }));
      const first = await shot('chart-before');
      await sleep(1500);
      const later = await debug(page, () => ({ steps: window.__quadlab.log.length, plots: window.__quadlab.plotLengths() }));
      const second = await shot('chart-after');
      assert.ok(later.steps > before.steps + 50, `steps ${before.steps} → ${later.steps}`);
      assert.ok(later.plots.position > before.plots.position, `chart points ${before.plots.position} → ${later.plots.position}`);
      // The x and y lines are drawn: their colours run across most of the plot's width, in both pictures,
      // and the picture changed as the data grew.
      for (const [png, when] of [[first, 'before'], [second, 'after']]) {
        const line = colourExtent(png, [COLOURS.chartX, COLOURS.chartY], 20);
        assert.ok(line.span > 0.6 * png.width && line.count > 0.6 * png.width,
          `x/y lines ${when}: ${line.count} px over ${line.span} of ${png.width} columns`);
      }
      assert.ok(!first.data.equals(second.data), 'the chart was redrawn');
    });
  });

  test('moving a Q slider re-plans without a reload', async () => {
    await withPage('#scenario=hover', async (page) => {
      const old = await debug(page, () => window.__quadlab.app.plan);
      await clickSlider(page, 'Q x', 0.9);
      await page.waitForFunction((rev) => window.__quadlab.app.plan.revision > rev, old.revision, { timeout: 10_000 });
      const plan = await debug(page, () => window.__quadlab.app.plan);
      const view = await sessionView(env.server.url, page);
      const shownQx = await debug(page, () => 10 ** window.__quadlab.params.q0);
      assert.ok(Math.abs(view.spec.controller.Q[0] - shownQx) / shownQx < 0.01, `server Qx ${view.spec.controller.Q[0]} vs slider ${shownQx}`);
      assert.ok(view.spec.controller.Q[0] > 100, 'Q x moved up the log scale');
      const gainsDiffer = JSON.stringify(plan.gains?.K) !== JSON.stringify(old.gains?.K);
      const pathDiffers = JSON.stringify(plan.z) !== JSON.stringify(old.z);
      assert.ok(gainsDiffer || pathDiffers, 'the new plan differs from the old one');
      const shown = Number(await page.locator('input[aria-label="Q x value"]').inputValue());
      assert.equal(shown, view.spec.controller.Q[0], 'the entry box beside the slider shows the real weight');
    });
  });

  test('the wheel over a slider scrolls the panel and sends no PATCH unless the control is focused', async () => {
    await withPage('#scenario=hover', async (page) => {
      let patches = 0;
      page.on('request', (req) => { if (req.method() === 'PATCH') patches++; });
      const slider = controller(page, 'R u1').locator('.lil-slider');
      await slider.scrollIntoViewIfNeeded();
      // How far every ancestor of the slider is scrolled, the page included.
      const scrolled = () => slider.evaluate((el) => {
        let sum = window.scrollY;
        for (let a = el.parentElement; a; a = a.parentElement) sum += a.scrollTop;
        return sum;
      });
      const before = await scrolled();
      const r1 = await debug(page, () => window.__quadlab.params.r0);
      const box = await slider.boundingBox();
      await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
      for (let i = 0; i < 5; i++) await page.mouse.wheel(0, 100);
      await sleep(800); // past lil-gui's 400 ms wheel debounce
      assert.equal(patches, 0, 'a wheel over an unfocused slider sent PATCHes');
      assert.equal(await debug(page, () => window.__quadlab.params.r0), r1, 'the weight changed');
      assert.ok((await scrolled()) > before, 'the panel did not scroll');

      // Focused, the wheel tunes the value (lil-gui's own behaviour): the target's typed box. The
      // weights have no typed entry yet, so their sliders never take the wheel.
      const input = controller(page, 'x (m)').locator('input');
      await input.scrollIntoViewIfNeeded();
      const x0 = await debug(page, () => window.__quadlab.params.targetX);
      await input.focus();
      const ibox = await input.boundingBox();
      await page.mouse.move(ibox.x + ibox.width / 2, ibox.y + ibox.height / 2);
      await page.mouse.wheel(0, -100);
      await page.waitForFunction((v) => window.__quadlab.params.targetX !== v, x0, { timeout: 3000 });
      await page.waitForFunction(() => window.__quadlab.app.overrides.reference?.target, null, { timeout: 5000 });
    });
  });

  test('dragging a slider: at most one PATCH in flight, and the newest value wins', async () => {
    await withPage('#scenario=hover', async (page) => {
      let inFlight = 0;
      let maxInFlight = 0;
      let patches = 0;
      const isPatch = (req) => req.method() === 'PATCH';
      page.on('request', (req) => {
        if (!isPatch(req)) return;
        patches++;
        maxInFlight = Math.max(maxInFlight, ++inFlight);
      });
      const done = (req) => isPatch(req) && inFlight--;
      page.on('requestfinished', done);
      page.on('requestfailed', done);

      const slider = controller(page, 'Q θ').locator('.lil-slider');
      await slider.scrollIntoViewIfNeeded();
      const box = await slider.boundingBox();
      const y = box.y + box.height / 2;
      await page.mouse.move(box.x + 0.2 * box.width, y);
      await page.mouse.down();
      for (let i = 1; i <= 30; i++) await page.mouse.move(box.x + (0.2 + 0.02 * i) * box.width, y);
      await page.mouse.up();
      const wanted = await debug(page, () => Number((10 ** window.__quadlab.params.q4).toPrecision(3)));
      await page.waitForFunction(() => window.__quadlab.app.overrides.controller?.Q, null, { timeout: 5000 });
      await sleep(1000);
      const view = await sessionView(env.server.url, page);
      console.log(`slider drag: ${patches} PATCHes for 31 slider positions`);
      assert.equal(maxInFlight, 1, 'PATCHes overlap');
      assert.ok(patches >= 1, 'the drag sent its edits');
      assert.equal(view.spec.controller.Q[4], wanted, 'the server holds the last value');
    });
  });

  test('flip: a converged iLQR plan whose θ reaches 2π', async () => {
    await withPage('#scenario=hover', async (page) => {
      await selectOption(page, 'scenario', 'flip');
      await waitForRun(page, 'flip');
      await page.waitForFunction(() => window.__quadlab.app.plan.controller === 'ilqr', null, { timeout: 30_000 });
      const plan = await debug(page, () => window.__quadlab.app.plan);
      assert.equal(plan.solver.status, 'converged');
      const thetaEnd = plan.z.at(-1)[4];
      const thetaMax = Math.max(...plan.z.map((z) => z[4]));
      assert.ok(Math.abs(thetaEnd - TWO_PI) < 0.2, `final planned θ = ${thetaEnd}`);
      assert.ok(thetaMax > TWO_PI - 0.2, `max planned θ = ${thetaMax}`);
      const costPoints = await debug(page, () => window.__quadlab.plotLengths().cost);
      assert.ok(costPoints > 1, 'the cost chart shows the iterations');
      // The vehicle as drawn mid-flip, against the state it was drawn from: paused while θ is
      // well away from 0 (mod 2π), its body's axis on screen is θ.
      await page.waitForFunction(() => {
        const th = window.__quadlab.log.last.z[4];
        return th > 1.5 && th < 4.8;
      }, null, { timeout: 30_000, polling: 10 });
      await clickButton(page, 'pause');
      await page.waitForFunction(() => window.__quadlab.app.run?.status === 'paused');
      await sleep(300);
      const state = await lastState(page);
      const scene = await sceneShot(page, 'flip-pose');
      const [cx, cy] = await scene.toCanvas(state.z[0], state.z[2]);
      const drawn = drawnAngle(scene.png, cx, cy, 0.3 * scene.pxPerM);
      assert.ok(drawn, `no vehicle drawn at (${cx.toFixed(0)}, ${cy.toFixed(0)})`);
      assert.ok(Math.abs(angleDiff(drawn.angle, state.z[4])) < 0.15,
        `drawn angle ${drawn.angle.toFixed(3)} vs θ = ${state.z[4].toFixed(3)} (${drawn.bodyPixels} body px)`);
      await clickButton(page, 'play');

      const segment = await controller(page, 'segment').isVisible();
      assert.ok(segment, 'a scheduled scenario offers the segment picker');

      // A weight change re-solves; iLQR streams its iterations while it works.
      const events = await debug(page, () => window.__quadlab.app.metrics.solverEvents);
      await clickSlider(page, 'Q θ', 0.7);
      await page.waitForFunction((rev) => window.__quadlab.app.plan.revision > rev, plan.revision, { timeout: 30_000 });
      const after = await debug(page, () => ({ events: window.__quadlab.app.metrics.solverEvents, plan: window.__quadlab.app.plan }));
      assert.ok(after.events > events, 'solver events arrived during the re-solve');
      const view = await sessionView(env.server.url, page);
      assert.ok(view.spec.controller.schedule[0].Q[4] > 10, `segment 1 Q θ = ${view.spec.controller.schedule[0].Q[4]}`);
      await sleep(1500);
      await page.screenshot({ path: screenshotPath('flip') });
    });
  });

  test('the disturbance pushes the vehicle at its period', async () => {
    await withPage('#scenario=hover', async (page) => {
      await setCheckbox(page, 'Disturbance', true);
      await page.waitForFunction(() => window.__quadlab.app.overrides.disturbance?.enabled === true, null, { timeout: 5000 });
      const view = await sessionView(env.server.url, page);
      assert.equal(view.spec.disturbance.enabled, true);
      const period = view.spec.disturbance.period_steps;
      const from = (await lastState(page)).n;
      await page.waitForFunction(([n0, p]) => window.__quadlab.log.last.n > n0 + 3.5 * p, [from, period], { timeout: 20_000 });
      const { n, vx, vy } = await debug(page, () => ({ n: window.__quadlab.log.n, vx: window.__quadlab.log.z[1], vy: window.__quadlab.log.z[3] }));
      const jumps = [];
      for (let i = 1; i < n.length; i++) {
        if (n[i] <= from || n[i] !== n[i - 1] + 1) continue; // only consecutive steps after the change
        jumps.push({ n: n[i], dv: Math.hypot(vx[i] - vx[i - 1], vy[i] - vy[i - 1]) });
      }
      const sorted = jumps.map((j) => j.dv).sort((a, b) => a - b);
      const median = sorted[sorted.length >> 1];
      const peaks = jumps.filter((j) => j.dv > Math.max(0.05, 10 * median));
      assert.ok(peaks.length >= 2, `velocity jumps: ${JSON.stringify(peaks)} (median step change ${median})`);
      for (const peak of peaks) {
        const phase = peak.n % period;
        assert.ok(phase <= 1 || phase === period - 1, `jump at step ${peak.n} is off the ${period}-step period`);
      }
    });
  });

  test('a plain click or drag in the scene pushes nothing; shift+click pushes toward the click', async () => {
    await withPage('#scenario=hover', async (page) => {
      const pushes = [];
      page.on('request', (req) => {
        if (req.url().endsWith('/commands') && req.postDataJSON()?.action === 'push') pushes.push(req);
      });
      await sleep(500);
      const [x, , y] = (await lastState(page)).z;
      const target = await debug(page, ([wx, wy]) => window.__quadlab.worldToClient(wx, wy), [x + 1.5, y]);
      await page.mouse.click(target.x, target.y); // e.g. to focus the page
      await page.mouse.move(target.x, target.y + 40);
      await page.mouse.down();
      await page.mouse.move(target.x + 60, target.y + 40, { steps: 5 });
      await page.mouse.up();
      await sleep(500);
      assert.equal(pushes.length, 0, 'a plain click or drag sent a push');
      assert.match(await page.locator('.hint').textContent(), /shift\+click: push/);

      const pushed = page.waitForRequest((req) => req.url().endsWith('/commands') && req.postDataJSON()?.action === 'push');
      const from = (await lastState(page)).n;
      await page.keyboard.down('Shift');
      await page.mouse.click(target.x, target.y);
      await page.keyboard.up('Shift');
      const impulse = (await pushed).postDataJSON().impulse;
      assert.ok(impulse[0] > 0.5 && Math.abs(impulse[1]) < 0.2 * impulse[0], `impulse ${impulse}`);
      await page.waitForFunction((n0) => window.__quadlab.log.last.n > n0 + 30, from, { timeout: 10_000 });
      const vxAfter = await debug(page, (n0) => {
        const log = window.__quadlab.log;
        return Math.max(...log.z[1].filter((_, i) => log.n[i] > n0));
      }, from);
      assert.ok(vxAfter > 0.5 * impulse[0], `vx after the push: ${vxAfter}`);
    });
  });

  test('keyboard: space pauses and resumes, → steps when paused, r resets; not while typing', async () => {
    await withPage('#scenario=hover', async (page) => {
      const commands = [];
      page.on('request', (req) => { if (req.url().endsWith('/commands')) commands.push(req.postDataJSON().action); });
      const status = (s) => page.waitForFunction((want) => window.__quadlab.app.run?.status === want, s, { timeout: 5000 });
      await page.locator('#scene canvas').click({ position: { x: 5, y: 5 } }); // focus the page (pushes nothing)
      await page.keyboard.press(' ');
      await status('paused');
      const n0 = (await lastState(page)).n;
      await page.keyboard.press('ArrowRight');
      await page.waitForFunction((n) => window.__quadlab.log.last.n > n, n0, { timeout: 5000 });
      await page.keyboard.press('r');
      await page.waitForFunction(() => (window.__quadlab.log.last?.n ?? 0) <= 1, null, { timeout: 5000 });
      await page.keyboard.press(' ');
      await status('running');
      assert.deepEqual(commands, ['pause', 'step', 'reset', 'resume']);

      const input = controller(page, 'x (m)').locator('input');
      await input.scrollIntoViewIfNeeded();
      await input.focus();
      await page.keyboard.press('r');
      await page.keyboard.press(' ');
      await sleep(300);
      assert.deepEqual(commands, ['pause', 'step', 'reset', 'resume'], 'keys typed into a box are no shortcuts');

      // A focused panel button (just clicked) does not also take the space: one command per key.
      await clickButton(page, 'pause');
      await status('paused');
      await sleep(500); // a status event sent before the pause may still be on its way
      await page.keyboard.press(' ');
      await status('running');
      await sleep(300);
      assert.deepEqual(commands.slice(4), ['pause', 'resume'], 'space on a focused button');
    });
  });

  test('after a speed change and a reset the run pill\'s speed and real-time factor agree', async () => {
    await withPage('#scenario=hover', async (page) => {
      const pill = page.locator('#status-run');
      await selectOption(page, 'speed', '0.25×');
      await page.waitForFunction(() => /0\.25× · real-time ×0\.2/.test(document.querySelector('#status-run').textContent), null, { timeout: 8000 });
      await selectOption(page, 'speed', '1×');
      await clickButton(page, 'reset');
      const seen = [];
      for (let i = 0; i < 70; i++) {
        const text = await pill.textContent();
        const speed = Number(text.match(/ ([\d.]+)× /)?.[1] ?? text.match(/ ([\d.]+)×$/)?.[1]);
        const rt = text.match(/real-time ×([\d.]+)/);
        if (rt) {
          seen.push(text);
          assert.ok(Math.abs(Number(rt[1]) - speed) <= 0.25 * speed, `the pill reads "${text}"`);
        }
        await sleep(100);
      }
      assert.ok(seen.length > 0 && / 1× · real-time ×/.test(seen.at(-1)), `the factor came back at 1×: ${seen.at(-1)}`);
    });
  });

  test('flip without limits: a warning names the negative thrust, and its button turns on u min 0', async () => {
    await withPage('#scenario=flip', async (page) => {
      const warning = page.locator('#thrust-warning');
      await warning.waitFor({ state: 'visible', timeout: 10_000 });
      assert.match(await warning.textContent(), /Rotors cannot push down: \d+ steps? of this plan ask for negative thrust \(down to -\d[\d.]* N\)\.\s*turn on thrust limits \(u min 0\)/);
      await page.screenshot({ path: screenshotPath('negative-thrust-warning') });
      const patched = page.waitForRequest((req) => req.method() === 'PATCH');
      await warning.locator('button').click();
      const body = (await patched).postDataJSON();
      assert.equal(body.spec.controller.u_min, 0, `PATCH ${JSON.stringify(body)}`);
      await warning.waitFor({ state: 'hidden', timeout: 20_000 });
      const plan = await debug(page, () => window.__quadlab.app.plan);
      assert.ok(plan.u.every((u) => u.every((v) => v >= 0)), 'the limited plan asks for no negative thrust');
      assert.equal(await debug(page, () => window.__quadlab.params.limits), true, 'the panel shows the limits on');
    });
  });

  test('number boxes show a sensible precision: the flip\'s θ target is not a cut-off 3.14159…', async () => {
    await withPage('#scenario=flip', async (page) => {
      await controller(page, 'segment').locator('select').selectOption({ label: '2: steps 400–500' });
      const theta = await debug(page, () => window.__quadlab.params.targetTheta);
      assert.ok(Math.abs(theta * 1000 - Math.round(theta * 1000)) > 1e-6, `the target θ ${theta} has more than 3 decimals`);
      const shown = await controller(page, 'θ (rad)').locator('input').inputValue();
      assert.equal(shown, theta.toFixed(3), `the θ box reads "${shown}"`);
      for (const label of ['x (m)', 'y (m)', 'u min (N)', 'u max (N)']) {
        const value = await controller(page, label).locator('input').inputValue();
        assert.match(value, /^-?\d+(\.\d{1,2})?$/, `${label} reads "${value}"`);
      }
    });
  });

  test('charts: y-axis titles with units; LQR\'s cost panel says why it is empty; one re-plan is not 0…100', async () => {
    await withPage('#scenario=hover', async (page) => {
      const titles = async (id) => (await debug(page, () => window.__quadlab.axisTitles()))[id];
      assert.deepEqual(await titles('position'), [null, 'position (m)']);
      assert.deepEqual(await titles('attitude'), [null, 'θ (rad)']);
      assert.deepEqual(await titles('velocity'), [null, 'm/s, rad/s']);
      assert.deepEqual(await titles('thrust'), [null, 'thrust (N)']);
      const note = page.locator('#chart-cost .chart-note');
      await note.waitFor({ state: 'visible', timeout: 5000 });
      assert.match(await note.textContent(), /^No iterations: LQR is solved in closed form/);
      assert.equal(await page.locator('#chart-cost .uplot').isVisible(), false, 'the empty chart is hidden');
      await page.waitForFunction(() => window.__quadlab.plotLengths().solves === 1, null, { timeout: 5000 });
      const [x0, x1] = (await debug(page, () => window.__quadlab.plotRanges())).solves;
      assert.ok(x0 >= 0 && x0 < 1 && x1 > 1 && x1 <= 3, `one re-plan on an x axis ${x0}…${x1}`);
      await page.locator('#charts').screenshot({ path: screenshotPath('charts-lqr') });

      await selectOption(page, 'controller', 'ilqr');
      await note.waitFor({ state: 'hidden', timeout: 5000 });
      assert.ok(await page.locator('#chart-cost .uplot').isVisible(), 'iLQR shows its cost chart');
      assert.deepEqual(await titles('cost'), [null, 'cost']);
    });
  });

  test('the URL holds the settings and a shared link reproduces them', async () => {
    let link;
    let original;
    await withPage('#scenario=hover', async (page) => {
      await clickSlider(page, 'Q y', 0.8);
      await clickSlider(page, 'R u2', 0.3);
      await setCheckbox(page, 'Thrust limits', true);
      await setCheckbox(page, 'Disturbance', true);
      await selectOption(page, 'speed', '2×');
      await page.waitForFunction(() => {
        const o = window.__quadlab.app.overrides;
        return o.controller?.u_max != null && o.disturbance?.enabled && window.__quadlab.app.speed === 2;
      }, null, { timeout: 10_000 });
      await sleep(300); // the last PATCH's answer rewrites the URL
      link = page.url();
      original = await sessionView(env.server.url, page);
    });
    assert.match(link, /#.*scenario=hover/);
    await withPage(link.slice(env.server.url.length + 1), async (page) => {
      const copy = await sessionView(env.server.url, page);
      assert.notEqual(copy.id, original.id, 'a new session');
      for (const key of ['controller', 'disturbance', 'reference', 'initial_state']) {
        assert.deepEqual(copy.spec[key], original.spec[key], key);
      }
      assert.equal(copy.speed, 2);
      assert.equal(await debug(page, () => window.__quadlab.params.speed), 2);
      assert.equal(await debug(page, () => window.__quadlab.params.limits), true);
    });
  });

  test('a rejected spec is shown to the user, and the page falls back to the defaults', async () => {
    const bad = encodeURIComponent(JSON.stringify({ controller: { R: [-1, 1] } }));
    await withPage(`#scenario=hover&spec=${bad}`, async (page) => {
      const toast = page.locator('#toasts .toast-error').first();
      await toast.waitFor({ state: 'visible', timeout: 5000 });
      const text = await toast.textContent();
      assert.match(text, /invalid_field/, text);
      assert.match(text, /R/, 'names the field');
      const view = await sessionView(env.server.url, page);
      assert.ok(view.spec.controller.R.every((r) => r > 0), 'running on the defaults');
      await page.screenshot({ path: screenshotPath('error-toast') });
    }, { expectedErrors: [/status of 422/] });
  });

  test('a non-converging iLQR shows its status', async () => {
    const spec = encodeURIComponent(JSON.stringify({ controller: { max_iterations: 1 } }));
    await withPage(`#scenario=flip&spec=${spec}`, async (page) => {
      const plan = await debug(page, () => window.__quadlab.app.plan);
      assert.notEqual(plan.solver.status, 'converged');
      const pill = page.locator('#status-solver');
      assert.match(await pill.textContent(), new RegExp(plan.solver.status));
      await page.locator('#toasts .toast-warn', { hasText: 'did not converge' }).waitFor({ timeout: 5000 });
    });
  });

  test('at 1280×720 and 1024×768 the non-convergence toast and the thrust warning cover no chart and no control', async () => {
    const spec = encodeURIComponent(JSON.stringify({ controller: { max_iterations: 1 } }));
    await withPage(`#scenario=flip&spec=${spec}`, async (page) => {
      const toast = page.locator('#toasts .toast-warn', { hasText: 'did not converge' });
      await toast.waitFor({ timeout: 5000 });
      await page.locator('#thrust-warning').waitFor({ state: 'visible', timeout: 5000 });
      const overlap = (a, b) => a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height;
      for (const size of [{ width: 1280, height: 720 }, { width: 1024, height: 768 }]) {
        await page.setViewportSize(size);
        await sleep(300);
        await page.screenshot({ path: screenshotPath(`toast-${size.width}x${size.height}`) });
        const boxes = {};
        for (const sel of ['#toasts .toast-warn', '#thrust-warning', '#charts', '#controls', '#statusbar', '#scene']) {
          boxes[sel] = await page.locator(sel).first().boundingBox();
        }
        for (const note of ['#toasts .toast-warn', '#thrust-warning']) {
          for (const other of ['#charts', '#controls', '#statusbar']) {
            if (!boxes[other]) continue; // under 1100 px the panel is a drawer, shut (layout.test.mjs)
            assert.ok(!overlap(boxes[note], boxes[other]), `${size.width}×${size.height}: ${note} covers ${other}`);
          }
          const [b, sc] = [boxes[note], boxes['#scene']];
          assert.ok(b.x >= sc.x && b.x + b.width <= sc.x + sc.width + 1, `${size.width}×${size.height}: ${note} leaves the scene`);
        }
        assert.ok(!overlap(boxes['#toasts .toast-warn'], boxes['#thrust-warning']), 'the toast covers the warning');
      }
      await toast.locator('button').click();
      await toast.waitFor({ state: 'detached', timeout: 2000 });
    });
  });

  test('at 1024×768 and 1280×720 the hint still says shift+click pushes, and the run pill is whole', async () => {
    await withPage('#scenario=flip', async (page) => {
      for (const size of [{ width: 1024, height: 768 }, { width: 1280, height: 720 }]) {
        await page.setViewportSize(size);
        await sleep(300);
        const m = await debug(page, () => {
          const hint = document.querySelector('.hint');
          const probe = document.createElement('span');
          probe.style.cssText = 'position:absolute;visibility:hidden;white-space:nowrap;font:inherit';
          probe.textContent = 'shift+click: push';
          hint.append(probe);
          const need = probe.getBoundingClientRect().width;
          probe.remove();
          const run = document.querySelector('#status-run');
          const bar = document.querySelector('#statusbar').getBoundingClientRect();
          const h = hint.getBoundingClientRect();
          return { need, shown: Math.min(h.right, bar.right) - h.left, runCut: run.scrollWidth > run.clientWidth + 1 };
        });
        assert.ok(m.shown >= m.need, `${size.width}×${size.height}: the hint shows ${m.shown.toFixed(0)} of the ${m.need.toFixed(0)} px "shift+click: push" needs`);
        assert.equal(m.runCut, false, `${size.width}×${size.height}: the run pill is cut`);
        await page.locator('#statusbar').screenshot({ path: screenshotPath(`statusbar-${size.width}`) });
      }
      await page.setViewportSize({ width: 1280, height: 720 });
    });
  });

  test('the layout fills 1280×720 and larger windows; charts resize', async () => {
    await withPage('#scenario=hover', async (page) => {
      const measure = () => debug(page, () => ({
        overflow: document.documentElement.scrollWidth > innerWidth || document.documentElement.scrollHeight > innerHeight,
        // The cost chart is hidden for LQR (a note in its place): its box then.
        charts: [...document.querySelectorAll('.chart')].map((c) => (c.querySelector('.uplot:not([hidden]) canvas') ?? c).getBoundingClientRect().width),
        scene: document.querySelector('#scene canvas').getBoundingClientRect().width,
      }));
      const small = await measure();
      assert.equal(small.overflow, false, 'no scrollbars at 1280×720');
      await page.setViewportSize({ width: 1920, height: 1080 });
      await sleep(500);
      const large = await measure();
      assert.equal(large.overflow, false);
      assert.ok(large.scene > small.scene, 'the scene grows');
      large.charts.forEach((w, i) => assert.ok(w > small.charts[i], `chart ${i} grows: ${small.charts[i]} → ${w}`));
      await page.screenshot({ path: screenshotPath('layout-1920') });
      await page.setViewportSize({ width: 1280, height: 720 });
    });
  });

  test('the scene zooms with the wheel, pans with a right drag and can follow the vehicle', async () => {
    await withPage('#scenario=circle', async (page) => {
      const toClient = (x, y) => debug(page, ([wx, wy]) => window.__quadlab.worldToClient(wx, wy), [x, y]);
      const scale = async () => (await toClient(1, 0)).x - (await toClient(0, 0)).x;
      const box = await page.locator('#scene canvas').boundingBox();
      const [cx, cy] = [box.x + box.width / 2, box.y + box.height / 2];

      const before = await scale();
      await page.mouse.move(cx, cy);
      await page.mouse.wheel(0, -400);
      await page.waitForFunction((s) => {
        const q = window.__quadlab;
        return q.worldToClient(1, 0).x - q.worldToClient(0, 0).x > s * 1.1;
      }, before, { timeout: 5000 });

      // The grid on screen follows the zoom: lines 1 m apart at the new scale, around the
      // world x nearest the canvas centre (x = 0 is the brighter axis line).
      const zoomed = await sceneShot(page, 'zoomed');
      assert.ok(zoomed.pxPerM > before * 1.1, `scale ${before} → ${zoomed.pxPerM}`);
      const [x0] = await zoomed.toCanvas(0, 0);
      const gx = Math.round((zoomed.png.width / 2 - x0) / zoomed.pxPerM);
      const lineColour = (wx) => (wx === 0 ? COLOURS.axes : COLOURS.grid);
      for (const wx of [gx - 1, gx, gx + 1]) {
        const n = columnCount(zoomed.png, (await zoomed.toCanvas(wx, 0))[0], lineColour(wx));
        assert.ok(n > 0.5 * zoomed.png.height, `grid line x = ${wx} m drawn: ${n} of ${zoomed.png.height} px`);
      }

      const origin = await toClient(0, 0);
      const lineBefore = (await zoomed.toCanvas(gx, 0))[0];
      await page.mouse.move(cx, cy);
      await page.mouse.down({ button: 'right' });
      await page.mouse.move(cx + 120, cy + 60, { steps: 5 });
      await page.mouse.up({ button: 'right' });
      const moved = await toClient(0, 0);
      assert.ok(Math.abs(moved.x - origin.x - 120) < 15 && Math.abs(moved.y - origin.y - 60) < 15,
        `the origin followed the drag: (${origin.x}, ${origin.y}) → (${moved.x}, ${moved.y})`);
      // And on screen: the grid line moved right with the drag, and its old column is empty
      // (120 px is not a whole number of cells at this scale, checked below).
      await sleep(300);
      const panned = await sceneShot(page, 'panned');
      const lineAfter = (await panned.toCanvas(gx, 0))[0];
      const cellPhase = (120 / panned.pxPerM) % 1;
      assert.ok(cellPhase > 0.15 && cellPhase < 0.85, `a 120 px drag is ${cellPhase} of a cell`);
      assert.ok(Math.abs(lineAfter - lineBefore - 120) < 15, `grid column ${lineBefore} → ${lineAfter}`);
      const onLine = columnCount(panned.png, lineAfter, lineColour(gx));
      const offLine = columnCount(panned.png, lineBefore, COLOURS.axes); // any grey between the background and the axes
      assert.ok(onLine > 0.5 * panned.png.height, `the grid line is drawn at its new column: ${onLine} px`);
      assert.ok(offLine < 0.1 * panned.png.height, `no grid line is left at the old column: ${offLine} px`);

      await setCheckbox(page, 'Run', true); // "follow vehicle", the Run folder's one checkbox
      await sleep(500);
      const [x, , y] = (await lastState(page)).z;
      const vehicle = await toClient(x, y);
      assert.ok(Math.hypot(vehicle.x - cx, vehicle.y - cy) < 20, 'the camera follows the vehicle');
    });
  });
});
