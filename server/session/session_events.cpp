// The reading side of a live session: snapshots for GET, and what each stream is due. Streams
// wait on events_cv_ and copy out under the lock; they format and send without it.
#include "session.hpp"

namespace quadlab::server {

void Session::stream_opened() {
  ++streams_;
  touch();
}

void Session::stream_closed() {
  --streams_;
  touch();  // the idle timeout counts from when the last watcher left
}

void Session::touch() { last_activity_ = SessionClock::now().time_since_epoch().count(); }

SessionClock::time_point Session::last_activity() const { return SessionClock::time_point(SessionClock::duration(last_activity_.load())); }

void Session::note_error(std::uint64_t revision, std::string message) {
  notes_.push(Note{0, NoteKind::error, revision, {}, std::move(message)});
  events_cv_.notify_all();
}

void Session::note_solver(std::uint64_t revision, const IterationInfo& info) {
  notes_.push(Note{0, NoteKind::solver, revision, info, {}});
  events_cv_.notify_all();
}

std::uint64_t Session::announced_revision() const {
  // A plan that answers the newest spec change answers every revision since (speed-only edits);
  // a stale one (a re-solve is pending) keeps the revision it was solved at.
  return plan_->spec_revision == spec_revision_ ? revision_ : plan_->revision;
}

StatusSnapshot Session::status_locked() const {
  StatusSnapshot s;
  s.state = paused_ ? SessionState::paused : (n_ >= plan_->spec->horizon ? SessionState::holding : SessionState::running);
  s.t = n_ * plan_->spec->model.dt;
  s.step = n_;
  s.speed = speed_;
  s.realtime_factor = paused_ ? 0.0 : realtime_factor_;
  s.revision = revision_;
  s.tracking = tracking_;
  s.tracking_error = tracking_error_;
  return s;
}

SessionView Session::view() const {
  std::lock_guard lock(mutex_);
  return view_locked();
}

SessionView Session::view_locked() const {
  SessionView v;
  v.id = id_;
  v.streams = streams();
  v.spec = spec_;
  v.status = status_locked();
  v.last_solve = last_solve_;
  v.solves = solves_;
  v.plan_revision = announced_revision();
  return v;
}

StreamCursor Session::open_cursor(std::optional<std::uint64_t> last_id) const {
  std::lock_guard lock(mutex_);
  StreamCursor c;
  // A new stream starts with the current run from its step 0, so a page that opens late (or the
  // first page, a few frames after POST) still charts and exports every step. Steps the ring no
  // longer holds are reported as `dropped` by read_from; GET .../recording still has them.
  c.next_step = epoch_first_seq_;
  // Resume right after the last step the client saw; an id from the future (another session, a
  // restarted server) is treated as no id.
  if (last_id && *last_id < frames_.next_seq()) c.next_step = *last_id + 1;
  c.next_note = notes_.next_seq();
  // A stream opened after the vehicle left the sane range still learns why it stopped.
  if (diverged_ && divergence_note_ >= notes_.oldest_seq()) c.next_note = divergence_note_;
  c.plan_version = 0;  // the current plan is sent on connect
  return c;
}

RunRecording Session::recording() const {
  std::lock_guard lock(mutex_);
  return recording_.snapshot();  // a memcpy of at most record_capacity steps; formatted unlocked
}

std::optional<FlownRow> Session::flown_row(std::size_t steps) const {
  Trajectory tr;
  std::shared_ptr<const Spec> spec;
  {
    std::lock_guard lock(mutex_);
    spec = spec_;
    if (steps > 0) tr = flown_trajectory(recording_.steps(), spec->horizon, steps);
  }
  if (tr.z.empty()) return std::nullopt;
  return FlownRow{tr.z.size(), tr.t.back(), quadlab::flown_row(*spec, tr)};
}

void Session::wait_events(StreamCursor& c, SessionClock::time_point frame_due, SessionClock::time_point deadline,
                          bool want_status, StreamBatch& b) const {
  std::unique_lock lock(mutex_);
  // Plans, notes and status go out as soon as they exist; new steps wait for the next frame slot.
  const auto urgent = [&] {
    return stopping_ || notes_.next_seq() > c.next_note || plan_version_ != c.plan_version ||
           status_version_ != c.status_version;
  };
  while (!want_status && !urgent()) {
    const bool steps = frames_.next_seq() > c.next_step;
    const auto now = SessionClock::now();
    if ((steps && now >= frame_due) || now >= deadline) break;
    events_cv_.wait_until(lock, steps ? std::min(frame_due, deadline) : deadline);
  }
  if (stopping_) {
    b.closed = true;
    return;
  }
  if (SessionClock::now() >= frame_due) {
    b.dropped = frames_.read_from(c.next_step, b.steps);
    c.next_step = frames_.next_seq();
  }
  notes_.read_from(c.next_note, b.notes);  // a lagging stream just misses old solver iterations
  c.next_note = notes_.next_seq();
  if (plan_version_ != c.plan_version) {
    b.plan = plan_;
    b.plan_revision = announced_revision();
    c.plan_version = plan_version_;
  }
  if (want_status || status_version_ != c.status_version) {
    b.status = status_locked();
    c.status_version = status_version_;
  }
}

}  // namespace quadlab::server
