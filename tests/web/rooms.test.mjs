// The folders of web/src (README, "Dashboard"): imports between them run one way, with no circle,
// and every file stays short enough to read in one go. A folder is a promise only if a test keeps it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const SRC = fileURLToPath(new URL('../../web/src/', import.meta.url));
const MAX_LINES = 400; // STYLE.md: split before ~400 lines

function filesUnder(dir) {
  return fs.readdirSync(dir, { withFileTypes: true }).flatMap((e) => {
    const full = path.join(dir, e.name);
    return e.isDirectory() ? filesUnder(full) : [full];
  });
}

const sources = filesUnder(SRC).filter((f) => /\.(js|css)$/.test(f));
// A file's folder under web/src ('.' for main.js).
const roomOf = (file) => path.dirname(path.relative(SRC, file)).split(path.sep)[0];

// room → the other rooms its files import from (relative imports only; packages are not rooms).
function arrows() {
  const out = new Map();
  for (const file of sources.filter((f) => f.endsWith('.js'))) {
    const text = fs.readFileSync(file, 'utf8');
    for (const [, spec] of text.matchAll(/(?:from|import)\s*\(?\s*'(\.[^']+)'/g)) {
      const target = path.resolve(path.dirname(file), spec);
      assert.ok(fs.existsSync(target), `${path.relative(SRC, file)} imports ${spec}, which does not exist`);
      const [from, to] = [roomOf(file), roomOf(target)];
      if (from === to) continue;
      if (!out.has(from)) out.set(from, new Set());
      out.get(from).add(to);
    }
  }
  return out;
}

test('no folder of web/src imports main.js, and the folders import one another without a circle', () => {
  const graph = arrows();
  for (const [from, tos] of graph) assert.ok(!tos.has('.'), `${from}/ imports main.js`);
  const state = new Map(); // room → 'open' while on the path, 'done' after
  const visit = (room, trail) => {
    if (state.get(room) === 'done') return;
    assert.notEqual(state.get(room), 'open', `a circle of imports: ${[...trail, room].join(' → ')}`);
    state.set(room, 'open');
    for (const next of graph.get(room) ?? []) visit(next, [...trail, room]);
    state.set(room, 'done');
  };
  for (const room of graph.keys()) visit(room, []);
});

test('main.js is the only file at the top of web/src', () => {
  const top = fs.readdirSync(SRC, { withFileTypes: true }).filter((e) => e.isFile()).map((e) => e.name);
  assert.deepEqual(top, ['main.js']);
});

test(`every file of web/src has at most ${MAX_LINES} lines`, () => {
  for (const file of sources) {
    const lines = fs.readFileSync(file, 'utf8').split('\n').length - 1;
    assert.ok(lines <= MAX_LINES, `${path.relative(SRC, file)} has ${lines} lines`);
  }
});
