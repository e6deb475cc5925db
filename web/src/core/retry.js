// When the page tries again, in one place: a stream that dropped, a PATCH the server was too
// busy for, a session it had no room for. The server's Retry-After wins where it sends one.

// Doubling waits before reopening a closed event stream, capped so a restarted server is found soon.
const RECONNECT_MS = [500, 1000, 2000, 4000];

/** Wait (ms) before reopening the event stream after `attempt` earlier failed reopenings (0, 1, …). */
export const reconnectDelay = (attempt) => RECONNECT_MS[Math.min(attempt, RECONNECT_MS.length - 1)];

/** Wait (ms) before sending again a PATCH answered with 429 too_many_requests. */
export const PATCH_RETRY_MS = 250;

// Without a Retry-After, a full server usually frees a slot within a couple of seconds.
const SESSION_LIMIT_WAIT_S = 2;

/**
 * What to do after creating a session failed with `err` (an ApiError) for these overrides:
 * {retry: 'same', delayMs} when the server is full, {retry: 'defaults'} when the overrides may be
 * what it rejected (a bad link), otherwise {retry: 'none'}.
 */
export function afterStartFailure(err, overrides) {
  if (err.code === 'session_limit') return { retry: 'same', delayMs: (err.retryAfter ?? SESSION_LIMIT_WAIT_S) * 1000 };
  if (Object.keys(overrides).length) return { retry: 'defaults' };
  return { retry: 'none' };
}
