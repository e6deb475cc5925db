// The server's merge rule for specs (docs/API.md), written once: the session coalesces edits
// with it, the panel keeps its copy of the spec current with it, the URL's overrides grow by it.

function isObject(v) {
  return v !== null && typeof v === 'object' && !Array.isArray(v);
}

/** Objects merge key by key, arrays and scalars replace. Returns a new object; inputs stay as they are. */
export function mergeSpec(base, patch) {
  const out = { ...base };
  for (const [key, value] of Object.entries(patch)) {
    out[key] = isObject(value) && isObject(base?.[key]) ? mergeSpec(base[key], value) : value;
  }
  return out;
}
