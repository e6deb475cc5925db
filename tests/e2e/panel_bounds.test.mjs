// Issue 30, defect 6: a value typed into a slider's box that the server would not take is refused
// with a toast naming the field, sends nothing, and the box shows the value in force again; a value
// the server takes is sent exactly (no clamp to the slider's ends, no snap to its step).
import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { controller, debug, inTab, screenshotPath, sessionView, useServerAndBrowser } from './harness.mjs';
import { BOUNDS } from '../../web/src/panel/field_bounds.js';

const env = useServerAndBrowser();
const mpcHover = `#scenario=hover&spec=${encodeURIComponent(JSON.stringify({ controller: { type: 'mpc' } }))}`;

async function typeBox(page, label, text) {
  const box = controller(page, label).locator('input').first();
  await box.scrollIntoViewIfNeeded();
  await box.fill(text);
  await box.press('Enter');
}

const boxValue = (page, label) => controller(page, label).locator('input').first().inputValue();

/** Waits until the server's spec satisfies `ok` (a PATCH landed). */
async function serverSpec(page, ok, what) {
  const deadline = Date.now() + 10_000;
  for (;;) {
    const { spec } = await sessionView(env.server.url, page);
    if (ok(spec)) return spec;
    if (Date.now() > deadline) assert.fail(`${what}: the server's spec is ${JSON.stringify({ disturbance: spec.disturbance, mpc: spec.controller.mpc })}`);
    await new Promise((r) => setTimeout(r, 100));
  }
}

describe('typed values outside what the server takes (issue 30, defect 6)', () => {
  test('the panel\'s bounds are the OpenAPI document\'s (minimum, maximum where it has one, integer)', async () => {
    const { components: { schemas } } = await (await fetch(`${env.server.url}/api/openapi.json`)).json();
    const where = {
      magnitude: ['Disturbance', 'magnitude'], period: ['Disturbance', 'period_steps'], seed: ['Disturbance', 'seed'],
      mpc_horizon: ['MpcSettings', 'horizon'], mpc_replan_every: ['MpcSettings', 'replan_every'],
      mpc_max_iterations: ['MpcSettings', 'max_iterations'], mpc_delay_steps: ['MpcSettings', 'delay_steps'],
    };
    for (const [key, [schema, field]] of Object.entries(where)) {
      const doc = schemas[schema].properties[field];
      const bound = BOUNDS[key];
      assert.equal(bound.min, doc.minimum, `${key}: minimum`);
      if (doc.maximum !== undefined) assert.equal(bound.max, doc.maximum, `${key}: maximum`);
      assert.equal(Boolean(bound.integer), doc.type === 'integer', `${key}: integer`);
    }
  });

  test('each is a toast naming its field, sends nothing, and the box returns to the value in force', async () => {
    await inTab(env.browser, `${env.server.url}/${mpcHover}`, async (page) => {
      await page.waitForFunction(() => window.__quadlab.app.spec?.controller.type === 'mpc', null, { timeout: 20_000 });
      const patches = [];
      page.on('request', (r) => r.method() === 'PATCH' && patches.push(r.postDataJSON()));
      const refused = [
        // [label, typed, field named in the toast, the box afterwards]
        ['magnitude', '-1', 'disturbance.magnitude', '1.00'],
        ['period (steps)', '0', 'disturbance.period_steps', '100'],
        ['seed', '1.5', 'disturbance.seed', '1'],
        ['horizon (steps', '1e9', 'controller.mpc.horizon', '100'],
        ['x (m)', 'NaN', 'target x', '0.00'],
        ['u min (N)', '8', 'controller.u_min', '0.00'], // u max is 6, limits off
      ];
      for (const [label, typed, field, shown] of refused) {
        await typeBox(page, label, typed);
        await page.locator('#toasts .toast-error', { hasText: field }).first().waitFor({ timeout: 5000 });
        assert.equal(await boxValue(page, label), shown, `${label} "${typed}": the box shows the value in force`);
      }
      await page.screenshot({ path: screenshotPath('panel-refused') });
      await new Promise((r) => setTimeout(r, 300));
      assert.deepEqual(patches, [], 'a refused value sends no PATCH');
      const { spec } = await sessionView(env.server.url, page);
      assert.deepEqual([spec.disturbance.magnitude, spec.disturbance.period_steps, spec.disturbance.seed], [1, 100, 1]);
      assert.equal(spec.controller.mpc.horizon, 100);
      assert.equal(await debug(page, () => window.__quadlab.params.uMin), 0);
    });
  });

  test('what the server takes goes exactly, past the slider\'s ends and between its steps', async () => {
    await inTab(env.browser, `${env.server.url}/${mpcHover}`, async (page) => {
      await page.waitForFunction(() => window.__quadlab.app.spec?.controller.type === 'mpc', null, { timeout: 20_000 });
      await typeBox(page, 'period (steps)', '7');
      await serverSpec(page, (s) => s.disturbance.period_steps === 7, 'period 7 (below the old slider\'s 10)');
      await typeBox(page, 'seed', '20000');
      await serverSpec(page, (s) => s.disturbance.seed === 20000, 'seed 20000 (past the slider\'s 9999)');
      await typeBox(page, 'magnitude', '12.5');
      await serverSpec(page, (s) => s.disturbance.magnitude === 12.5, 'magnitude 12.5 (past the slider\'s 5)');
      await typeBox(page, 'horizon (steps', '35');
      await serverSpec(page, (s) => s.controller.mpc.horizon === 35, 'mpc horizon 35 (between the slider\'s steps of 10)');
      assert.equal(await boxValue(page, 'period (steps)'), '7');
      assert.equal(await boxValue(page, 'seed'), '20000');
    });
  });
});
