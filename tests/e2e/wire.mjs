// What the page receives on the wire, and what the server recorded, independent of the page's own
// bookkeeping (RunLog drops repeated steps, so its log cannot show a duplicate).
//
//   const wire = await watchEventSources(page);      // every SSE message, per connection
//   ... wire.steps()                                  // the frame steps in arrival order
//   const recorded = await serverSteps(url, id, n0 - 1, n1);   // the server's ring, steps n0..n1

/** Records every EventSource message the page receives, through the DevTools protocol. */
export async function watchEventSources(page) {
  const cdp = await page.context().newCDPSession(page);
  const messages = [];
  cdp.on('Network.eventSourceMessageReceived', (m) => messages.push({ stream: m.requestId, event: m.eventName, id: m.eventId, data: m.data }));
  await cdp.send('Network.enable');
  return {
    messages,
    /** Frame steps in arrival order, each tagged with the connection it came on. */
    steps() {
      return messages.filter((m) => m.event === 'frame').flatMap((m) => JSON.parse(m.data).steps.map((s) => ({ ...s, stream: m.stream })));
    },
    streams: () => new Set(messages.map((m) => m.stream)),
    detach: () => cdp.detach(),
  };
}

/**
 * The steps after `afterN` up to `untilN`, as the server recorded them: a stream of our own that
 * resumes with Last-Event-ID (the session's bounded ring replays them). Fails if the server says
 * some were dropped from the ring. Last-Event-ID cannot name "before step 0", so afterN ≥ 0.
 */
export async function serverSteps(baseUrl, sessionId, afterN, untilN, timeoutMs = 10_000) {
  if (afterN < 0) throw new Error('serverSteps: step 0 cannot be replayed; start after it');
  const controller = new AbortController();
  const timer = setTimeout(() => controller.abort(), timeoutMs);
  const steps = [];
  let dropped = 0;
  try {
    const res = await fetch(`${baseUrl}/api/sessions/${sessionId}/events`, {
      headers: { 'Last-Event-ID': String(afterN) }, signal: controller.signal,
    });
    if (res.status !== 200) throw new Error(`events: ${res.status}`);
    const decoder = new TextDecoder();
    let buffer = '';
    for await (const chunk of res.body) {
      buffer += decoder.decode(chunk, { stream: true });
      let end;
      while ((end = buffer.indexOf('\n\n')) >= 0) {
        const block = buffer.slice(0, end);
        buffer = buffer.slice(end + 2);
        const lines = block.split('\n');
        const event = lines.find((l) => l.startsWith('event:'))?.slice(6).trim();
        if (event !== 'frame') continue;
        const frame = JSON.parse(lines.filter((l) => l.startsWith('data:')).map((l) => l.slice(5).trim()).join('\n'));
        dropped += frame.dropped;
        steps.push(...frame.steps);
      }
      if (steps.length && steps.at(-1).n >= untilN) break;
    }
  } finally {
    clearTimeout(timer);
    controller.abort();
  }
  if (dropped) throw new Error(`the server's ring no longer holds ${dropped} of the steps after ${afterN}`);
  return steps.filter((s) => s.n <= untilN);
}
