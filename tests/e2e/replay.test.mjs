// Issue 10, item 3, "replay", in real Chromium against the real server: the timeline under the
// scene shows the recorded pose at a step (checked against GET .../recording), every time chart
// draws a cursor there and hovering a chart moves the scrubber, playback runs at a speed while
// recording goes on, "Back to live" follows frames again, and saved runs (a POST /api/runs
// result by the file picker, the dashboard's own export by drag-and-drop) replay, while a bad
// file gets an error toast.
import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { OUTPUT, PNG, REPO, clickButton, debug, inTab, screenshotPath, sleep, useServerAndBrowser } from './harness.mjs';
import { matches } from './pixels.mjs';

const env = useServerAndBrowser();
const CURSOR = [0xff, 0xff, 0xff]; // plots.js CURSOR
const TIME_CHARTS = ['position', 'attitude', 'velocity', 'thrust'];
const ARROW_M_PER_N = 0.1; // scene.js

const withPage = (hash, body, options) => inTab(env.browser, `${env.server.url}/${hash}`, body, options);
const replayState = (page) => debug(page, () => window.__quadlab.replay());
const scrubber = (page) => page.getByRole('slider', { name: 'timeline' });

async function recording(page) {
  const id = await debug(page, () => window.__quadlab.sessionId);
  const res = await fetch(`${env.server.url}/api/sessions/${id}/recording?format=json`);
  assert.equal(res.status, 200);
  return res.json();
}

async function postRun(spec) {
  const res = await fetch(`${env.server.url}/api/runs`, {
    method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(spec),
  });
  assert.equal(res.status, 200, await res.clone().text());
  return res.json();
}

/**
 * The drawn vehicle is at state z with thrusts u: position and θ exactly, arrows |u|·0.1 m long,
 * u1's arrow based at body +r and u2's at −r (the default arm, r = 0.2 m).
 */
function assertPose(pose, z, u, what) {
  assert.deepEqual([pose.x, pose.y, pose.theta], [z[0], z[2], z[4]], `${what}: the drawn pose is the recorded one`);
  assert.deepEqual(pose.arrowBases, [0.2, -0.2], `${what}: u1's arrow at +r, u2's at −r`);
  u?.forEach((thrust, k) => {
    if (thrust !== null) assert.ok(Math.abs(pose.arrows[k] - Math.max(Math.abs(thrust) * ARROW_M_PER_N, 1e-3)) < 1e-9, `${what}: arrow ${k + 1}`);
  });
}

/** Rows of the chart's pixels with the cursor's white within `half` px of column x. */
function cursorRows(png, x, half) {
  let rows = 0;
  for (let y = 0; y < png.height; y++) if (matches(png, CURSOR, x, y + 0.5, half, 30).length) rows++;
  return rows;
}

/** Waits until the live log holds at least `steps` steps. */
const waitForSteps = (page, steps) => page.waitForFunction((k) => window.__quadlab.log.length >= k, steps, { timeout: 20_000 });

/** Drops a file with `text` on the page, as a file dragged from the desktop would. */
function dropFile(page, name, text) {
  return page.evaluate(([fileName, body]) => {
    const data = new DataTransfer();
    data.items.add(new File([body], fileName, { type: 'application/json' }));
    for (const type of ['dragenter', 'dragover', 'drop']) {
      document.querySelector('#scene canvas').dispatchEvent(new DragEvent(type, { dataTransfer: data, bubbles: true, cancelable: true }));
    }
  }, [name, text]);
}

// The live run paused after `steps` steps, its charts settled.
async function pausedAfter(page, steps) {
  await waitForSteps(page, steps);
  await clickButton(page, 'pause');
  await page.waitForFunction(() => window.__quadlab.app.run?.status === 'paused');
  await sleep(300);
}

describe('replay', { concurrency: false }, () => {
  test('the scrubber shows the recorded pose, trail and thrust at a step; live frames do not move it', async () => {
    await withPage('#scenario=circle', async (page) => {
      await waitForSteps(page, 250);
      const slider = scrubber(page);
      await slider.fill('150');
      const state = await replayState(page);
      assert.equal(state.mode, 'replay');
      assert.equal(state.index, 150);
      const { n, pose } = await debug(page, () => ({ n: window.__quadlab.log.n[150], pose: window.__quadlab.vehiclePose() }));
      const rec = await recording(page);
      assertPose(pose, rec.z[n], rec.u[n], `step ${n}`);
      assert.equal(pose.trailPoints, 151, 'the trail ends at the shown step');
      assert.equal((await replayState(page)).plan?.revision, 0, 'the plan in force at step 150 is drawn');
      // A real drag to the slider's left end: step 0, the initial state.
      const box = await slider.boundingBox();
      await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
      await page.mouse.down();
      await page.mouse.move(box.x - 20, box.y + box.height / 2, { steps: 5 });
      await page.mouse.up();
      assert.equal(await slider.inputValue(), '0');
      const first = await debug(page, () => ({ n: window.__quadlab.log.n[0], pose: window.__quadlab.vehiclePose() }));
      assertPose(first.pose, rec.z[first.n], rec.u[first.n], `step ${first.n} (dragged)`);
      // Recording goes on: the log and the scrubber's range grow, the drawn pose stays.
      const max0 = Number(await slider.getAttribute('max'));
      await sleep(600);
      const later = await debug(page, () => ({
        length: window.__quadlab.log.length, pose: window.__quadlab.vehiclePose(),
        max: Number(document.querySelector('#replay-scrubber').max),
      }));
      assert.ok(later.max > max0, `the scrubber range grows with the recording: ${max0} → ${later.max}`);
      assert.equal(later.max, later.length - 1);
      assert.deepEqual(later.pose, first.pose, 'live frames do not move the replayed vehicle');
    });
  });

  test('every time chart draws a cursor at the shown t, and hovering a chart moves the scrubber', async () => {
    await withPage('#scenario=circle', async (page) => {
      await pausedAfter(page, 300); // paused, the charts' x range stops growing: the cursor stays where it was drawn
      await scrubber(page).fill('200');
      await page.waitForFunction((charts) => charts.every((id) => window.__quadlab.chartCursors()[id]), TIME_CHARTS);
      const { cursors, t } = await debug(page, () => ({ cursors: window.__quadlab.chartCursors(), t: window.__quadlab.log.t[200] }));
      for (const id of TIME_CHARTS) assert.equal(cursors[id].t, t, `${id} chart cursor at t = ${t}`);
      // Real pixels: a white column across the position chart's plotting area at the cursor's x.
      const canvas = page.locator('#chart-position canvas');
      const png = PNG.sync.read(await canvas.screenshot({ path: screenshotPath('replay-cursor') }));
      const scale = png.width / (await canvas.boundingBox()).width;
      const rows = cursorRows(png, cursors.position.x * scale, 2 * scale);
      assert.ok(rows > png.height * 0.5, `cursor pixels in ${rows} of ${png.height} rows at x = ${cursors.position.x}`);

      // Hover at 30 % of the position chart's plotting area: the scrubber moves to that t.
      const over = await page.locator('#chart-position .u-over').boundingBox();
      const [tMin, tMax] = (await debug(page, () => window.__quadlab.plotRanges())).position;
      await page.mouse.move(over.x + 0.3 * over.width, over.y + over.height / 2);
      await page.mouse.move(over.x + 0.3 * over.width + 1, over.y + over.height / 2);
      const expected = tMin + ((0.3 * over.width + 1) / over.width) * (tMax - tMin);
      const index = Number(await scrubber(page).inputValue());
      const shown = await debug(page, (i) => window.__quadlab.log.t[i], index);
      assert.notEqual(index, 200, 'the scrubber moved');
      assert.ok(Math.abs(shown - expected) < 0.03, `hovered t ≈ ${expected.toFixed(3)}, scrubber at t = ${shown}`);
      const after = await debug(page, () => window.__quadlab.chartCursors().attitude);
      await page.waitForFunction((ts) => window.__quadlab.chartCursors().attitude?.t === ts, shown);
      assert.ok(after, 'the other charts follow the hover');
    });
  });

  test('a replay of the live run draws the plan in force at the shown step, and live draws the newest again', async () => {
    await withPage('#scenario=circle', async (page) => {
      await waitForSteps(page, 100);
      const first = await debug(page, () => window.__quadlab.app.plan);
      assert.equal(first.revision, 0);
      // A weight edit: revision 1 flies from the step the server was at.
      const id = await debug(page, () => window.__quadlab.sessionId);
      const res = await fetch(`${env.server.url}/api/sessions/${id}`, {
        method: 'PATCH', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify({ spec: { controller: { R: [5, 5] } } }),
      });
      assert.equal(res.status, 200);
      await page.waitForFunction(() => window.__quadlab.app.plan?.revision === 1, null, { timeout: 10_000 });
      const second = await debug(page, () => window.__quadlab.app.plan);
      assert.ok(second.start_step > 50, `revision 1 starts at step ${second.start_step}`);
      await page.waitForFunction((n) => window.__quadlab.log.n.at(-1) > n + 60, second.start_step);
      await clickButton(page, 'pause');
      const drawnAt = async (n) => {
        const index = await debug(page, (k) => window.__quadlab.log.n.indexOf(k), n);
        assert.ok(index >= 0, `step ${n} is in the log`);
        await scrubber(page).fill(String(index));
        return debug(page, () => ({ plan: window.__quadlab.replay().plan, shown: window.__quadlab.planShown() }));
      };
      const near = (a, b) => Math.abs(a - b) < 1e-5; // float32 in the GPU buffer
      const before = await drawnAt(second.start_step - 30);
      assert.deepEqual(before.plan, { revision: 0, from: first.start_step });
      assert.ok(before.shown.visible && near(before.shown.first[0], first.z[0][0]) && near(before.shown.first[1], first.z[0][2]),
        `revision 0's path: ${before.shown.first} vs (${first.z[0][0]}, ${first.z[0][2]})`);
      const after = await drawnAt(second.start_step + 30);
      assert.deepEqual(after.plan, { revision: 1, from: second.start_step });
      assert.ok(near(after.shown.first[0], second.z[0][0]) && near(after.shown.first[1], second.z[0][2]),
        `revision 1's path: ${after.shown.first} vs (${second.z[0][0]}, ${second.z[0][2]})`);
      await page.getByRole('button', { name: 'Back to live' }).click();
      const live = await debug(page, () => ({ shown: window.__quadlab.planShown(), plan: window.__quadlab.app.plan }));
      assert.ok(live.shown.visible && near(live.shown.first[0], live.plan.z[0][0]), 'live: the newest plan');
    });
  });

  test('from live, a click on a chart replays from its t; a drag-zoom or a double-click does not', async () => {
    await withPage('#scenario=circle', async (page) => {
      await pausedAfter(page, 300);
      const over = await page.locator('#chart-velocity .u-over').boundingBox();
      const y = over.y + over.height / 2;
      // A drag zooms and a double-click undoes it: neither leaves live.
      await page.mouse.move(over.x + 0.2 * over.width, y);
      await page.mouse.down();
      await page.mouse.move(over.x + 0.6 * over.width, y, { steps: 5 });
      await page.mouse.up();
      await page.waitForFunction(() => window.__quadlab.chartZoom() !== null);
      await page.mouse.dblclick(over.x + 0.5 * over.width, y);
      await page.waitForFunction(() => window.__quadlab.chartZoom() === null);
      await sleep(500); // past the click's wait for a second one
      assert.equal((await replayState(page)).mode, 'live', 'a drag and a double-click stay live');
      // Hovering alone stays live too.
      await page.mouse.move(over.x + 0.45 * over.width, y);
      await sleep(400);
      assert.equal((await replayState(page)).mode, 'live', 'a hover stays live');
      const [tMin, tMax] = (await debug(page, () => window.__quadlab.plotRanges())).velocity;
      await page.mouse.click(over.x + 0.4 * over.width, y);
      await page.waitForFunction(() => window.__quadlab.replay().mode === 'replay');
      const state = await replayState(page);
      assert.equal(state.source, 'live');
      const expected = tMin + 0.4 * (tMax - tMin);
      const shown = await debug(page, (i) => window.__quadlab.log.t[i], state.index);
      assert.ok(Math.abs(shown - expected) < 0.03, `clicked t ≈ ${expected.toFixed(3)}, scrubber at t = ${shown}`);
      const { n, pose } = await debug(page, (i) => ({ n: window.__quadlab.log.n[i], pose: window.__quadlab.vehiclePose() }), state.index);
      const rec = await recording(page);
      assertPose(pose, rec.z[n], rec.u[n], `clicked step ${n}`);
      assert.equal(await page.locator('#status-scope').isVisible(), false, 'replaying the live run: the pills are its own');
    });
  });

  test('playback advances the scrubber at the chosen speed; "Back to live" follows frames again', async () => {
    await withPage('#scenario=circle', async (page) => {
      await waitForSteps(page, 400); // more than the 2 s played: playback must not reach the end
      await scrubber(page).fill('0');
      await page.getByLabel('replay speed').selectOption('2');
      const t0 = Date.now();
      await page.getByRole('button', { name: 'play replay' }).click();
      await sleep(1000);
      await page.getByRole('button', { name: 'pause replay' }).click();
      const wall = (Date.now() - t0) / 1000;
      const paused = await replayState(page);
      assert.equal(paused.playing, false);
      const tShown = await debug(page, (i) => window.__quadlab.log.t[i], paused.index);
      // 2×: at least the 1 s between the clicks, at most the wall time between them, twice over.
      assert.ok(tShown >= 1.8 && tShown <= 2 * wall + 0.05, `after ${wall.toFixed(2)} s at 2× the replay shows t = ${tShown}`);
      const pose = await debug(page, () => window.__quadlab.vehiclePose());
      const n = await debug(page, (i) => window.__quadlab.log.n[i], paused.index);
      const rec = await recording(page);
      assertPose(pose, rec.z[n], rec.u[n], `paused playback at step ${n}`);
      await sleep(300);
      assert.equal((await replayState(page)).index, paused.index, 'paused, the scrubber stays');

      // Space plays the replay while replaying (and pauses it again).
      await page.keyboard.press(' ');
      await page.waitForFunction((i) => window.__quadlab.replay().index > i + 10, paused.index);
      await page.keyboard.press(' ');
      assert.equal((await replayState(page)).playing, false);
      assert.equal((await debug(page, () => window.__quadlab.app.run.status)), 'running', 'space did not pause the live run');

      await page.getByRole('button', { name: 'Back to live' }).click();
      assert.equal((await replayState(page)).mode, 'live');
      assert.equal((await debug(page, () => window.__quadlab.sceneStats())).planVisible, true, 'the live plan is back');
      const steps = await debug(page, () => window.__quadlab.log.length);
      await page.waitForFunction((k) => window.__quadlab.log.length > k + 20, steps);
      const live = await debug(page, () => ({
        pose: window.__quadlab.vehiclePose(), last: window.__quadlab.log.last, length: window.__quadlab.log.length,
        value: Number(document.querySelector('#replay-scrubber').value),
      }));
      assertPose(live.pose, live.last.z, live.last.u, 'live again');
      assert.equal(live.value, live.length - 1, 'the scrubber follows the live run');
      await page.waitForFunction(() => Object.keys(window.__quadlab.chartCursors()).length === 0);
    });
  });

  test('a POST /api/runs result opened by the file picker replays over its own steps', async () => {
    const run = await postRun({ scenario: 'flip' });
    const file = path.join(OUTPUT, 'flip-run.json');
    fs.writeFileSync(file, JSON.stringify(run));
    await withPage('#scenario=hover', async (page) => {
      await page.getByLabel('open run file').setInputFiles(file);
      await page.waitForFunction(() => window.__quadlab.replay().source === 'file');
      const state = await replayState(page);
      assert.equal(state.length, run.t.length, 'the scrubber spans the run');
      assert.equal(await scrubber(page).getAttribute('max'), String(run.t.length - 1));
      const middle = Math.floor(run.t.length / 2);
      await scrubber(page).fill(String(middle));
      assertPose(await debug(page, () => window.__quadlab.vehiclePose()), run.z[middle], run.u[middle], `flip step ${middle}`);
      await page.waitForFunction(([a, b]) => {
        const [min, max] = window.__quadlab.plotRanges().position;
        return min <= a && max >= b;
      }, [run.t[0], run.t.at(-1)]);
      // The charts redraw on their next frame: under load the cursor lands a moment after the pose.
      await page.waitForFunction((t) => window.__quadlab.chartCursors().position?.t === t, run.t[middle], { timeout: 5000 })
        .catch(() => {});
      assert.equal((await debug(page, () => window.__quadlab.chartCursors())).position.t, run.t[middle]);
      await page.locator('#timeline').getByText(/replay of flip-run\.json · t = /).waitFor();
      // The pills still describe the live session (hover), and say so.
      const scope = page.locator('#status-scope');
      assert.equal(await scope.isVisible(), true, 'the status bar says its pills are the live session\'s');
      assert.equal(await scope.textContent(), 'live session:');
      assert.equal(await page.locator('#statusbar').getAttribute('data-replaying'), 'file');
      await sleep(200);
      await page.screenshot({ path: screenshotPath('replay') });
      // The README's picture of replay: only when asked, so a test run leaves the tree clean.
      if (process.env.QUADLAB_UPDATE_DOCS === '1') fs.copyFileSync(screenshotPath('replay'), path.join(REPO, 'docs/replay.png'));
      // Shift+click over the replayed vehicle pushes nothing (it is not the live one).
      const pushes = [];
      page.on('request', (req) => req.url().endsWith('/commands') && pushes.push(req.postDataJSON()));
      const at = await debug(page, ([x, y]) => window.__quadlab.worldToClient(x + 1, y), [run.z[middle][0], run.z[middle][2]]);
      await page.keyboard.down('Shift');
      await page.mouse.click(at.x, at.y);
      await page.keyboard.up('Shift');
      await page.locator('#toasts .toast', { hasText: 'Pushes act on the live run' }).waitFor({ timeout: 5000 });
      assert.deepEqual(pushes, [], 'no command sent');
      // The last step of a finite run has no control: the scrubber reaches it all the same.
      await scrubber(page).fill(String(run.t.length - 1));
      assertPose(await debug(page, () => window.__quadlab.vehiclePose()), run.z.at(-1), null, 'the last step');
      await page.getByRole('button', { name: 'Back to live' }).click();
      const live = await debug(page, () => ({ pose: window.__quadlab.vehiclePose(), last: window.__quadlab.log.last }));
      assertPose(live.pose, live.last.z, live.last.u, 'back from the saved run');
      assert.equal(await page.locator('#status-scope').isVisible(), false, 'live again: no scope label');
    });
  });

  test('the dashboard\'s own JSON export dropped on the page replays', async () => {
    await withPage('#scenario=circle', async (page) => {
      await waitForSteps(page, 150);
      const download = page.waitForEvent('download');
      await clickButton(page, 'download JSON');
      const text = fs.readFileSync(await (await download).path(), 'utf8');
      const saved = JSON.parse(text);
      await dropFile(page, 'export.json', text);
      await page.waitForFunction(() => window.__quadlab.replay().source === 'file');
      assert.equal((await replayState(page)).length, saved.t.length);
      await scrubber(page).fill('100');
      assertPose(await debug(page, () => window.__quadlab.vehiclePose()), saved.z[100], saved.u[100], 'exported step 100');
      assert.match(await page.locator('#replay-time').textContent(), new RegExp(`step ${saved.n[100]}$`));
    });
  });

  test('a malformed or foreign file gets an error toast naming what is wrong, and nothing else changes', async () => {
    await withPage('#scenario=hover', async (page) => {
      const input = page.getByLabel('open run file');
      const cases = [
        ['broken.json', '{"t": [0, 0.01], "z": [[0, 0', /broken\.json is not JSON/],
        ['rows.json', JSON.stringify({ t: [0, 0.01], z: [[0, 0, 0, 0, 0, 0], [1, 2, 3]] }), /rows\.json: z\[1\] is not a row of 6 numbers/],
        ['other.json', JSON.stringify({ hello: 'world' }), /other\.json: it has no t and z/],
      ];
      for (const [name, body, expected] of cases) {
        await input.setInputFiles({ name, mimeType: 'application/json', buffer: Buffer.from(body) });
        await page.locator('#toasts .toast-error', { hasText: expected }).waitFor({ timeout: 5000 });
        assert.equal((await replayState(page)).mode, 'live', `${name} opened no replay`);
      }
      await dropFile(page, 'dropped.json', '[1, 2]');
      await page.locator('#toasts .toast-error', { hasText: /dropped\.json: it is not a quadlab run/ }).waitFor({ timeout: 5000 });
      // Live still: the vehicle follows the frames.
      const steps = await debug(page, () => window.__quadlab.log.length);
      await page.waitForFunction((k) => window.__quadlab.log.length > k + 5, steps);
      const live = await debug(page, () => ({ pose: window.__quadlab.vehiclePose(), last: window.__quadlab.log.last }));
      assertPose(live.pose, live.last.z, live.last.u, 'live after the bad files');
    });
  });
});
