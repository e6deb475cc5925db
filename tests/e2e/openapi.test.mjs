// The OpenAPI document against what the server really sends: every documented operation is called,
// and each response (success and error bodies) is validated with ajv against the schema the
// document gives for its status and content type. Object schemas are closed (openapi_schema.mjs),
// so a field the server sends but the document leaves out fails. Request schemas are held to the
// server's own validation: a body the server refuses with 422 must be refused by the schema too.
import { after, before, describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { startServer } from './harness.mjs';
import { documentErrors, openapiValidator } from './openapi_schema.mjs';

let server;
let doc;
let schema;

before(async () => {
  server = await startServer();
  doc = await (await fetch(`${server.url}/api/openapi.json`)).json();
  schema = openapiValidator(doc);
});

after(async () => {
  await server?.stop();
});

// The documented operation a concrete request hits: "/api/sessions/abc" matches "/api/sessions/{id}".
function operationOf(method, path) {
  for (const [template, ops] of Object.entries(doc.paths)) {
    const re = new RegExp(`^${template.replace(/\{[^}]+\}/g, '[^/]+')}$`);
    if (re.test(path) && ops[method.toLowerCase()]) return { template, op: ops[method.toLowerCase()] };
  }
  return null;
}

const exercised = new Set(); // "get /api/health 200": documented operations seen answering with success

/**
 * Sends one request and checks the response against the document: the status is documented (or
 * falls under "default"), the content type is one the document lists for it, and the body
 * validates against that content's schema. Returns {status, body}.
 */
async function call(method, path, { body, headers = {}, raw } = {}) {
  const init = { method, headers: { ...headers } };
  if (raw !== undefined) init.body = raw;
  else if (body !== undefined) {
    init.body = JSON.stringify(body);
    init.headers['Content-Type'] = 'application/json';
  }
  const res = await fetch(`${server.url}${path}`, init);
  const text = await res.text();
  const what = `${method} ${path.length > 80 ? `${path.slice(0, 80)}…` : path} → ${res.status}`;
  const found = operationOf(method, path.split('?')[0]);
  // An undocumented path (the 404 of "no route") still answers in the documented error shape.
  const response = found ? (found.op.responses[String(res.status)] ?? found.op.responses.default) : { content: { 'application/json': { schema: { $ref: '#/components/schemas/Error' } } } };
  assert.ok(response, `${what}: status not documented`);
  if (found && res.status < 300) exercised.add(`${method.toLowerCase()} ${found.template}`);
  if (!response.content) {
    assert.equal(text, '', `${what}: the document says no body`);
    return { status: res.status, body: null };
  }
  const type = (res.headers.get('content-type') ?? '').split(';')[0].trim();
  const media = response.content[type];
  assert.ok(media, `${what}: content type ${type} not in ${Object.keys(response.content)}`);
  const value = type.endsWith('json') ? JSON.parse(text) : text;
  const errors = schema.validateInline(media.schema, value);
  assert.deepEqual(errors, [], `${what}: the body does not match ${JSON.stringify(media.schema)}: ${text.slice(0, 300)}`);
  return { status: res.status, body: value };
}

/** The request schema of an operation accepts `body` exactly when the server does (2xx vs 422). */
async function agree(method, path, body) {
  const { op } = operationOf(method, path);
  const ref = op.requestBody.content['application/json'].schema.$ref;
  const schemaErrors = schema.validate(ref, body);
  const { status, body: answer } = await call(method, path, { body });
  assert.ok(status < 300 || status === 422, `${method} ${path} ${JSON.stringify(body)} → ${status}`);
  assert.equal(schemaErrors.length === 0, status < 300,
    `${method} ${path} ${JSON.stringify(body)}: server ${status}${status === 422 ? ` (${answer.error.field})` : ''}, schema ${schemaErrors.length ? `refuses: ${schemaErrors[0]}` : 'accepts'}`);
  return answer;
}

describe('OpenAPI document against real responses', () => {
  test('the document itself is valid OpenAPI 3.1', async () => {
    assert.equal(doc.openapi, '3.1.0');
    assert.deepEqual(await documentErrors(doc), []);
  });

  test('the REST routes, success and error bodies', async () => {
    await call('GET', '/api/health');
    await call('GET', '/api/scenarios');
    for (const name of ['hover', 'circle', 'flip']) await call('GET', `/api/scenarios/${name}`);
    await call('GET', '/api/scenarios/nope');
    await call('GET', '/api/openapi.json');
    await call('POST', '/api/runs', { body: { horizon: 20 } });
    await call('POST', '/api/runs', { body: { scenario: 'flip', horizon: 30, controller: { max_iterations: 2 } } });
    await call('POST', '/api/runs', { body: { scenario: 'circle', horizon: 30, controller: { type: 'mpc', mpc: { horizon: 10 } } } });
    await call('POST', '/api/runs?format=csv', { body: { horizon: 5 } });
    await call('POST', '/api/runs', { body: { horizon: -1 } });
    await call('POST', '/api/runs', { raw: '{', headers: { 'Content-Type': 'application/json' } });
    await call('POST', '/api/runs', { raw: 'x=1', headers: { 'Content-Type': 'text/plain' } });
    await call('POST', '/api/runs', { raw: `{"pad":"${'x'.repeat(2 << 20)}"}`, headers: { 'Content-Type': 'application/json' } });
    await call('POST', '/api/runs?format=xml', { body: {} });
    await call('POST', '/api/linearize', { body: { z: [0, 0, 1, 0, 0.2, 0] } });
    await call('POST', '/api/linearize', { body: { z: [0, 0] } });
    await call('POST', '/api/lqr', { body: { Q: [10, 1, 10, 1, 1, 1] } });
    await call('POST', '/api/lqr', { body: { R: [1, -1] } });
    await call('POST', '/api/compare', {
      body: {
        base: { horizon: 30, disturbance: { enabled: true, period_steps: 10 } },
        variants: [{ name: 'LQR', patch: { controller: { type: 'lqr' } } }, { name: 'iLQR', patch: { controller: { type: 'ilqr' } } }],
      },
    });
    await call('POST', '/api/compare', { body: { variants: [{ name: 'x', patch: { horizon: 7 } }] } });
    await call('DELETE', '/api/health');
    await call('GET', '/api/nope');
    await call('GET', `/api/scenarios/${'x'.repeat(20000)}`);
  });

  test('the session routes, success and error bodies', async () => {
    const created = (await call('POST', '/api/sessions', { body: { spec: { scenario: 'hover' }, speed: 2 } })).body;
    const path = `/api/sessions/${created.id}`;
    await call('GET', path);
    await call('PATCH', path, { body: { speed: 1, spec: { controller: { Q: [5, 1, 5, 1, 1, 1] } } } });
    await call('PATCH', path, { body: { spec: { horizon: 0 } } });
    for (const action of ['pause', 'step', 'resume', 'reset']) await call('POST', `${path}/commands`, { body: { action } });
    await call('POST', `${path}/commands`, { body: { action: 'push', impulse: [0.1, 0.2, 0] } });
    await call('POST', `${path}/commands`, { body: { action: 'fly' } });
    await call('GET', `${path}/recording`);
    await call('GET', `${path}/recording?format=csv`);
    await call('GET', `${path}/recording?format=xml`);
    await call('GET', `${path}/metrics`);
    await call('GET', `${path}/metrics?steps=3`);
    await call('GET', `${path}/metrics?steps=0`);
    // The stream: its status and type, then the connection is dropped.
    const controller = new AbortController();
    const res = await fetch(`${server.url}${path}/events`, { signal: controller.signal });
    assert.equal(res.status, 200);
    assert.ok(operationOf('GET', `${path}/events`).op.responses['200'].content[res.headers.get('content-type').split(';')[0]]);
    exercised.add('get /api/sessions/{id}/events');
    controller.abort();
    await call('PUT', path);
    await call('DELETE', path);
    await call('GET', path);
    await call('DELETE', path);
    await call('PATCH', path, { body: { speed: 2 } });
    await call('POST', `${path}/commands`, { body: { action: 'pause' } });
    await call('GET', `${path}/recording`);
    await call('POST', '/api/sessions', { body: { spec: { controller: { R: [1, 0] } } } });
  });

  test('the sweep routes, success and error bodies', async () => {
    const doc = { base: { scenario: 'hover', horizon: 50, disturbance: { enabled: true } }, grid: { 'model.mass': [0.5, 1] }, seeds: 3 };
    const created = (await call('POST', '/api/sweeps', { body: doc })).body;
    const path = `/api/sweeps/${created.id}`;
    for (let i = 0; i < 500 && (await call('GET', path)).body.state !== 'done'; ++i) await new Promise((r) => setTimeout(r, 20));
    await call('GET', `${path}/rows`);
    await call('GET', `${path}/rows?format=csv`);
    await call('GET', `${path}/rows?format=xml`);
    // A finished sweep's stream sends its cells and the end, then closes by itself.
    const res = await fetch(`${server.url}${path}/events`);
    assert.equal(res.status, 200);
    assert.ok(operationOf('GET', `${path}/events`).op.responses['200'].content[res.headers.get('content-type').split(';')[0]]);
    assert.match(await res.text(), /event: end/);
    exercised.add('get /api/sweeps/{id}/events');
    await call('POST', '/api/sweeps', { body: { base: {}, seeds: 0 } });
    await call('DELETE', path);
    await call('GET', path);
    await call('DELETE', path);
    await call('GET', `${path}/rows`);
  });

  test('request schemas refuse what the server refuses', async () => {
    const ids = [];
    for (const speed of [0.05, 0.1, 1, 10, 11, 50, 'fast']) {
      const answer = await agree('POST', '/api/sessions', { spec: {}, speed });
      if (answer?.id) ids.push(answer.id);
    }
    await agree('POST', '/api/sessions', { spec: { scenario: 'hover' }, bogus: 1 });
    const path = `/api/sessions/${ids[0]}`;
    for (const speed of [0.01, 0.1, 5, 10, 10.5]) await agree('PATCH', path, { speed });
    await agree('PATCH', path, { spec: { horizon: 100001 } });
    await agree('POST', `${path}/commands`, { action: 'fly' });
    await agree('POST', `${path}/commands`, { action: 'push', impulse: [1, 2] });
    await agree('POST', '/api/runs', { horizon: 10, zz: 1 });
    await agree('POST', '/api/runs', { horizon: 0 });
    await agree('POST', '/api/runs', { controller: { mpc: { replan_every: 0 } } });
    await agree('POST', '/api/runs', { controller: { mpc: { delay: 1 } } });
    await agree('POST', '/api/linearize', { z: [0, 0, 0] });
    const sweeps = [];
    for (const body of [{ base: {}, seeds: 2 }, { base: {}, seeds: 0 }, { base: {}, seeds: [4, 4] }, { seeds: 2 },
      { base: {}, seeds: 2, bogus: 1 }, { base: { horizon: 0 }, seeds: 2 }, { base: { horizon: 20 }, seeds: [1, 5], success_tolerance: 0 }]) {
      const answer = await agree('POST', '/api/sweeps', body);
      if (answer?.id) sweeps.push(answer.id);
    }
    for (const id of sweeps) await call('DELETE', `/api/sweeps/${id}`);
    for (const id of ids) await call('DELETE', `/api/sessions/${id}`);
  });

  test('every documented operation was seen to succeed', () => {
    const documented = Object.entries(doc.paths).flatMap(([p, ops]) => Object.keys(ops).map((m) => `${m} ${p}`));
    assert.deepEqual(documented.filter((op) => !exercised.has(op)), []);
  });
});
