// The settings that reproduce a run live in the URL hash, so a shared link opens the same run:
//   #scenario=flip&speed=1&spec={"controller":{"Q":[...]}}
// `spec` holds only the edits made on top of the scenario's defaults (the server merges them back).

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
  };
}

export function urlFor({ scenario, speed, overrides }) {
  const params = new URLSearchParams({ scenario, speed: String(speed) });
  if (Object.keys(overrides).length) params.set('spec', JSON.stringify(overrides));
  const url = new URL(window.location.href);
  url.hash = params.toString();
  return url.toString();
}

export function writeUrlState(settings) {
  // replaceState: slider drags should not flood the back button.
  window.history.replaceState(null, '', urlFor(settings));
}
