// How the page writes a distance: the status pill's tracking error, the lost notice and the
// off-screen arrow all say metres the same way.

/** "12 m", "3.4 m", "0.05 m": fewer decimals as the distance grows. */
export function formatMetres(m) {
  return m >= 10 ? `${m.toFixed(0)} m` : m >= 1 ? `${m.toFixed(1)} m` : `${m.toFixed(2)} m`;
}
