// One live session on the server: create it, listen to its events, edit it, delete it.
// Edits are coalesced: at most one PATCH is in flight and the newest value wins.
import * as api from '../core/api.js';
import { mergeSpec } from '../core/spec.js';
import { PATCH_RETRY_MS } from '../core/retry.js';

export class Session {
  /**
   * handlers: frame, plan, solver, status, serverError (the stream's `error` events),
   * connection(state), view(sessionView), failure(ApiError, what), patched(patch, revision, editTime, view).
   */
  constructor(handlers) {
    this.handlers = handlers;
    this.id = null;
    this.stream = null;
    this.inFlight = false;
    this.pending = null; // {patch, editTime} waiting for the in-flight PATCH
    this.starts = 0;
  }

  /** Replaces the current session; resolves to its view, or null if a newer start overtook it. */
  async start(spec, speed) {
    const token = ++this.starts;
    await this.stop();
    const view = await api.createSession(spec, speed);
    performance.mark('quadlab:session-created');
    if (token !== this.starts) {
      // The user picked another scenario while this one was being created.
      await api.deleteSession(view.id).catch(() => {});
      return null;
    }
    this.id = view.id;
    this.handlers.view(view);
    this.stream = api.subscribe(view.id, {
      frame: this.handlers.frame,
      plan: this.handlers.plan,
      solver: this.handlers.solver,
      status: this.handlers.status,
      error: this.handlers.serverError,
      connection: (state) => this.onConnection(view.id, state),
    });
    return view;
  }

  async stop() {
    this.stream?.close();
    this.stream = null;
    const id = this.id;
    this.id = null;
    this.pending = null;
    if (id) await api.deleteSession(id).catch(() => {}); // gone already: nothing to clean up
  }

  async onConnection(id, state) {
    this.handlers.connection(state);
    if (state !== 'reconnecting' || id !== this.id) return;
    // A stream that keeps failing may mean the session itself is gone (server restart).
    try {
      await api.getSession(id);
    } catch (err) {
      if (err.code === 'not_found' && id === this.id) this.handlers.failure(err, 'the session was lost');
    }
  }

  /** Queue a partial {spec, speed} edit. editTime is when the user made it (for latency figures). */
  patch(patch, editTime = performance.now()) {
    this.pending = this.pending
      ? { patch: mergeSpec(this.pending.patch, patch), editTime }
      : { patch, editTime };
    this.flush();
  }

  async flush() {
    if (this.inFlight || !this.pending || !this.id) return;
    const { patch, editTime } = this.pending;
    this.pending = null;
    this.inFlight = true;
    const id = this.id;
    try {
      const view = await api.patchSession(id, patch);
      if (id === this.id) {
        this.handlers.view(view);
        this.handlers.patched(patch, view.revision, editTime, view);
      }
    } catch (err) {
      if (err.code === 'too_many_requests') {
        // The server asks us to retry shortly; keep the edit unless a newer one replaced it.
        this.pending = this.pending ? { ...this.pending, patch: mergeSpec(patch, this.pending.patch) } : { patch, editTime };
        await new Promise((r) => setTimeout(r, PATCH_RETRY_MS));
      } else if (id === this.id) {
        this.handlers.failure(err, 'the change was rejected');
      }
    } finally {
      this.inFlight = false;
      this.flush();
    }
  }

  async command(action, impulse) {
    if (!this.id) return null;
    try {
      const view = await api.command(this.id, action, impulse);
      this.handlers.view(view);
      return view;
    } catch (err) {
      this.handlers.failure(err, `the ${action} command failed`);
      return null;
    }
  }
}
