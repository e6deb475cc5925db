// Deep-freezes plain test inputs, so a transition that writes into its input throws (modules are
// strict mode) instead of passing by accident. Maps and Sets cannot be frozen: tests compare those.
export function deepFreeze(value) {
  if (value === null || typeof value !== 'object' || value instanceof Map || value instanceof Set) return value;
  for (const v of Object.values(value)) deepFreeze(v);
  return Object.freeze(value);
}
