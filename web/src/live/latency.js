// Edit-to-screen latency: from a user's edit to the first render of a plan of its revision or a
// later one. The plan may be drawn before the PATCH's answer names the revision, so both orders count.

export const emptyLatency = () => ({ waiting: new Map(), drawn: { revision: -1, time: 0 } });

/**
 * A plan of `revision` was rendered at `time` (ms). Returns {latency, samples}: every waiting
 * edit of that revision or an earlier one is measured ({revision, ms}) and no longer waits.
 */
export function planDrawn(latency, revision, time) {
  const waiting = new Map();
  const samples = [];
  for (const [rev, editTime] of latency.waiting) {
    if (rev > revision) waiting.set(rev, editTime);
    else samples.push({ revision: rev, ms: time - editTime });
  }
  return { latency: { waiting, drawn: { revision, time } }, samples };
}

/** The PATCH of an edit made at `editTime` (ms) was answered with `revision`. Returns {latency, samples}. */
export function editAnswered(latency, revision, editTime) {
  if (latency.drawn.revision >= revision) {
    return { latency, samples: [{ revision, ms: latency.drawn.time - editTime }] };
  }
  return { latency: { ...latency, waiting: new Map(latency.waiting).set(revision, editTime) }, samples: [] };
}
