// The event stream as the page receives it, on the wire (DevTools protocol), against the steps
// the server recorded (its ring, read back with Last-Event-ID): reconnects, exports, resets.
import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import {
  clickButton, debug, sessionView, sleep, startRelay, inTab, useServerAndBrowser,
} from './harness.mjs';
import { serverSteps, watchEventSources } from './wire.mjs';

// The relay below serves the page from another port of 127.0.0.1, a proxy the server must be told of.
const env = useServerAndBrowser({ allowHosts: ['127.0.0.1'] });

/** A fresh tab per test, its event streams watched from the first message. */
const withPage = (hash, body, { base = env.server.url, expectedErrors } = {}) =>
  inTab(env.browser, `${base}/${hash}`, body, { expectedErrors, beforeGoto: async (p) => { p.wire = await watchEventSources(p); } });

const lastState = (page) => debug(page, () => window.__quadlab.log.last);

describe('the stream on the wire', () => {
  test('CSV and JSON export: the API header, and the server\'s recorded steps cell by cell', async () => {
    await withPage('#scenario=hover', async (page) => {
      await clickButton(page, 'pause');
      await page.waitForFunction(() => window.__quadlab.app.run?.status === 'paused');
      await sleep(500); // frames already on the wire arrive
      const download = page.waitForEvent('download');
      await clickButton(page, 'download CSV');
      const file = await (await download).path();
      const lines = fs.readFileSync(file, 'utf8').trim().split('\n');
      const n = await debug(page, () => window.__quadlab.log.n);
      const sessionId = await debug(page, () => window.__quadlab.sessionId);
      // The oracle: the same steps as the server recorded them, read on a stream of our own
      // (from step 1: Last-Event-ID cannot ask for step 0, which is the spec's initial state).
      const skip = n[0] === 0 ? 1 : 0;
      const recorded = await serverSteps(env.server.url, sessionId, n[skip] - 1, n.at(-1));
      assert.ok(recorded.length > 20, `${recorded.length} steps recorded`);
      assert.deepEqual(n.slice(skip), recorded.map((s) => s.n), 'the page holds the recorded steps');
      assert.equal(lines[0], 't,x,vx,y,vy,theta,omega,u1,u2,x_des,vx_des,y_des,vy_des,theta_des,omega_des');
      assert.equal(lines.length - 1, n.length, 'one row per step');
      if (skip) {
        const { spec } = await sessionView(env.server.url, page);
        assert.deepEqual(lines[1].split(',').slice(0, 7).map(Number), [0, ...spec.initial_state], 'row 1: step 0');
      }
      recorded.forEach((s, i) => {
        const cells = lines[i + 1 + skip].split(',');
        const expected = [s.t, ...s.z, ...s.u, ...s.z_des];
        assert.equal(cells.length, 15);
        assert.deepEqual(cells.map(Number), expected, `CSV row ${i + 1} (step ${s.n}): ${lines[i + 1]}`);
      });
      const json = page.waitForEvent('download');
      await clickButton(page, 'download JSON');
      const run = JSON.parse(fs.readFileSync(await (await json).path(), 'utf8'));
      assert.deepEqual(run.n.slice(skip), recorded.map((s) => s.n));
      assert.deepEqual(run.t.slice(skip), recorded.map((s) => s.t));
      assert.deepEqual(run.z.slice(skip), recorded.map((s) => s.z));
      assert.deepEqual(run.u.slice(skip), recorded.map((s) => s.u));
      assert.deepEqual(run.z_des.slice(skip), recorded.map((s) => s.z_des));
    });
  });

  test('a dropped connection reconnects without duplicating frames', async () => {
    const relay = await startRelay(env.server.url);
    try {
      await withPage('#scenario=hover', async (page) => {
        const streams = [];
        page.on('request', (req) => req.url().endsWith('/events') && streams.push(req.url()));
        const { wire } = page;
        await sleep(500);
        const before = (await lastState(page)).n;
        relay.dropAll();
        await page.waitForFunction(() => document.querySelector('#status-connection').dataset.state === 'reconnecting', null, { timeout: 5000 });
        await page.waitForFunction(() => document.querySelector('#status-connection').dataset.state === 'open', null, { timeout: 15_000 });
        await page.waitForFunction((n0) => window.__quadlab.log.last.n > n0 + 100, before, { timeout: 10_000 });
        const sessionId = await debug(page, () => window.__quadlab.sessionId);
        // Step 0 cannot be replayed by Last-Event-ID; compare from step 1 on.
        const received = wire.steps().filter((st) => st.n >= 1);
        const first = received[0].n;
        const last = received.at(-1).n;
        const recorded = await serverSteps(env.server.url, sessionId, first - 1, last);

        // On the wire, over both connections: every step the server recorded from the first to
        // the last one received, exactly once each, in order, with the server's values.
        assert.equal(wire.streams().size, 2, 'the frames came on two connections');
        assert.ok(received.some((s) => s.n <= before) && received.some((s) => s.n > before + 100));
        const counts = new Map();
        for (const s of received) counts.set(s.n, (counts.get(s.n) ?? 0) + 1);
        const twice = [...counts].filter(([, c]) => c > 1).map(([n]) => n);
        assert.deepEqual(twice, [], 'steps received twice on the wire');
        assert.deepEqual(received.map((s) => s.n), recorded.map((s) => s.n), 'steps missing on the wire');
        received.forEach((s, i) => assert.deepEqual([s.t, s.z, s.u], [recorded[i].t, recorded[i].z, recorded[i].u], `step ${s.n}`));
        const log = await debug(page, () => ({ n: window.__quadlab.log.n, duplicates: window.__quadlab.log.duplicates }));
        assert.deepEqual(log.n.filter((n) => n >= first && n <= last), recorded.map((s) => s.n), 'the page log is the recording');
        console.log(`reconnect: ${streams.length} new stream(s), ${received.length} steps on the wire, ${log.duplicates} replayed steps ignored by the page`);
        assert.equal(streams.length, 1, 'one new EventSource after the drop');
      }, { base: relay.url, expectedErrors: [/ERR_CONNECTION|net::ERR_/]});
    } finally {
      await relay.close();
    }
  });

  test('pause, single step and reset', async () => {
    await withPage('#scenario=circle', async (page) => {
      await sleep(800);
      await clickButton(page, 'pause');
      await page.waitForFunction(() => window.__quadlab.app.run?.status === 'paused');
      await sleep(400);
      const n0 = (await lastState(page)).n;
      await clickButton(page, 'single step');
      await page.waitForFunction((n) => window.__quadlab.log.last.n === n + 1, n0, { timeout: 5000 });
      await sleep(400);
      assert.equal((await lastState(page)).n, n0 + 1, 'one step, then still paused');
      const { wire } = page;
      await clickButton(page, 'reset');
      await page.waitForFunction((n) => !window.__quadlab.log.last || window.__quadlab.log.last.n < n, n0, { timeout: 5000 });
      const view = await sessionView(env.server.url, page);
      assert.equal(view.step, 0);
      await clickButton(page, 'play');
      await page.waitForFunction(() => window.__quadlab.log.length > 30, null, { timeout: 5000 });
      const log = await debug(page, () => ({ n: window.__quadlab.log.n, x: window.__quadlab.log.z[0] }));
      assert.ok(log.n[0] <= 5, `the log restarts with the run (first n ${log.n[0]})`);
      // On the wire after the reset: step 0 once, then every step once in order, and the page's
      // log is exactly what came after the last step 0.
      const received = wire.steps().map((st) => st.n);
      const restart = received.lastIndexOf(0);
      assert.ok(restart >= 0, `step 0 came on the wire after the reset: ${received.slice(0, 10)}`);
      const after = received.slice(restart);
      assert.ok(after.every((n, i) => n === i), `steps after the reset: ${after.slice(0, 20)}`);
      assert.deepEqual(log.n.slice(0, after.length), after.slice(0, log.n.length));
      assert.ok(Math.abs(log.x[0] - view.spec.initial_state[0]) < 0.05, 'back at the initial state');
    });
  });
});
