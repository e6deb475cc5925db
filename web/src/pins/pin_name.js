// A pin's name: the scenario and what changed from its defaults, short enough to read in the
// table and the legend: "flip · lqr · R=[3,1] · seg 3 target (4, 0)", "circle · pushes on".
// An edit equal to the default says nothing and is left out (the panel sends the whole
// disturbance object when one of its fields changes, and the whole schedule: arrays replace).

const short = (v) => (typeof v === 'number' ? String(Number(v.toPrecision(3))) : JSON.stringify(v));
const list = (a) => `[${a.map(short).join(',')}]`;
const same = (a, b) => JSON.stringify(a) === JSON.stringify(b);

// The disturbance's fields in words.
const PUSH_WORDS = {
  enabled: (v) => (v ? 'pushes on' : 'pushes off'),
  magnitude: (v) => `push ${short(v)}`,
  period_steps: (v) => `every ${short(v)} steps`,
  seed: (v) => `seed ${short(v)}`,
};

// A schedule segment's edits: its Q whole, its target as the pose (x, y) it flies to.
function segmentParts(segment, base, i) {
  const parts = [];
  for (const [key, v] of Object.entries(segment ?? {})) {
    if (base && same(v, base[key])) continue;
    const text = key === 'target' && Array.isArray(v) ? `(${short(v[0])}, ${short(v[2])})` : Array.isArray(v) ? list(v) : short(v);
    parts.push(`seg ${i + 1} ${key} ${text}`);
  }
  return parts;
}

// path=value for every edit that differs from `base` (the defaults at that place, or undefined).
function parts(value, base, key, out) {
  if (base !== undefined && same(value, base)) return out;
  if (key === 'schedule' && Array.isArray(value)) {
    // Without the defaults every segment would be listed whole: say only that it was edited.
    const edited = base === undefined ? [] : value.flatMap((s, i) => segmentParts(s, base[i], i));
    out.push(...(edited.length ? edited : ['schedule edited']));
  } else if (value && typeof value === 'object' && !Array.isArray(value)) {
    for (const [k, v] of Object.entries(value)) {
      if (key === 'disturbance' && PUSH_WORDS[k]) {
        if (base === undefined || !same(v, base?.[k])) out.push(PUSH_WORDS[k](v));
      } else {
        parts(v, base?.[k], k, out);
      }
    }
  } else {
    out.push(`${key}=${Array.isArray(value) ? list(value) : short(value)}`);
  }
  return out;
}

/**
 * A pin's name: the scenario and the edits on its defaults (its controller first), unique among
 * `taken`. defaults: the scenario's default spec, when known: edits equal to it are left out.
 */
export function pinName(scenario, overrides, taken = [], defaults = null) {
  const { controller: { type, ...controller } = {}, ...rest } = overrides ?? {};
  const base = defaults ?? undefined;
  const edits = parts({ ...controller, ...rest }, base && { ...base.controller, ...base }, '', []);
  const all = [type !== undefined && type !== base?.controller?.type ? type : null, ...edits].filter(Boolean);
  const stem = all.length ? `${scenario} · ${all.join(' · ')}` : `${scenario} (defaults)`;
  let name = stem;
  for (let k = 2; taken.includes(name); k++) name = `${stem} #${k}`;
  return name;
}
