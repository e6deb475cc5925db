// The settings that reproduce a run live in the URL hash, so a shared link opens the same run:
//   #scenario=flip&speed=1&spec={"controller":{"Q":[...]}}
// `spec` holds only the edits made on top of the scenario's defaults (the server merges them back).
// `pins` lists the pinned runs as {name, scenario, overrides} (their link form is pins.js's): a
// link flies them again.
import { fromLink } from '../pins/pins.js';

export function readUrlState(hash = window.location.hash) {
  const params = new URLSearchParams(hash.replace(/^#/, ''));
  let overrides = {};
  try {
    overrides = JSON.parse(params.get('spec') ?? '{}') ?? {};
  } catch {
    throw new Error('the link\'s "spec" is not valid JSON; using the scenario defaults');
  }
  const speed = Number(params.get('speed'));
  return {
    scenario: params.get('scenario') ?? null,
    speed: Number.isFinite(speed) && speed > 0 ? speed : 1,
    overrides,
    pins: fromLink(params.get('pins')),
  };
}

export function urlFor({ scenario, speed, overrides, pins = [] }) {
  const params = new URLSearchParams({ scenario, speed: String(speed) });
  if (Object.keys(overrides).length) params.set('spec', JSON.stringify(overrides));
  if (pins.length) params.set('pins', JSON.stringify(pins));
  const url = new URL(window.location.href);
  url.hash = params.toString();
  return url.toString();
}

export function writeUrlState(settings) {
  // replaceState: slider drags should not flood the back button.
  window.history.replaceState(null, '', urlFor(settings));
}

/**
 * What to start for the settings a link asked for, given the server's scenario names: the linked
 * scenario if it exists, else hover (or the first). Returns {scenario, overrides, speed, warning}.
 */
export function linkedStart(wanted, names) {
  const fallback = names.includes('hover') ? 'hover' : names[0];
  if (!wanted.scenario) return { ...wanted, scenario: fallback, warning: null };
  if (names.includes(wanted.scenario)) return { ...wanted, warning: null };
  // A link from another server version: its overrides may not fit the scenario shown instead.
  const warning = `Unknown scenario "${wanted.scenario}" in the link; showing ${fallback}.`;
  return { ...wanted, scenario: fallback, overrides: {}, warning };
}

/** Copies the page's link to the clipboard; resolves to what to tell the user. */
export async function copyLink(href = window.location.href) {
  try {
    await navigator.clipboard.writeText(href);
    return 'Link copied: it reopens this run with these settings.';
  } catch {
    return `Copy this link: ${href}`;
  }
}
