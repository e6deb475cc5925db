#pragma once
// A live session (docs/API.md, "Live sessions"): a planar quadrotor flown on the server in real
// time by the policy of the current plan, re-planned in the background when its spec is edited.
//
// Two threads per session:
//   sim thread      advances the clock by dt per step (scaled by speed), applies commands, and
//                   logs every step into a bounded ring that the streams read and into the
//                   bounded recording of the current run;
//   re-planner      solves make_plan whenever the spec changes, and for `mpc` re-solves the
//                   receding window continuously (LiveMpc). The old plan flies meanwhile, so
//                   a solve starts from the state predicted at the step where it will take effect
//                   (now plus the measured solve latency); a plan that arrives early waits for
//                   that step, one that arrives late is re-aligned to the vehicle (realign, flight.hpp).
//                   Only the newest request matters: a newer one cancels the solve in progress
//                   (its iteration callback returns false).
// HTTP handlers never step physics: they validate, enqueue a command or publish a spec, and read
// snapshots. Streams only ever copy out of the rings under the lock and send without it.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "flight_plan.hpp"
#include "frame_buffer.hpp"
#include "quadlab/simulate.hpp"
#include "quadlab/spec.hpp"
#include "run_recording.hpp"
#include "session_types.hpp"

namespace quadlab::server {

using SessionClock = std::chrono::steady_clock;

// A PATCH's spec change: the merged spec from the newest one. It may throw (a validation error);
// the session then changes nothing and the exception reaches the caller.
using SpecMerge = std::function<Spec(const Spec& newest)>;

// What one stream has already been sent.
struct StreamCursor {
  std::uint64_t next_step = 0;  // seq of the next frame record
  std::uint64_t next_note = 0;
  std::uint64_t plan_version = 0;
  std::uint64_t status_version = UINT64_MAX;  // nothing sent yet
};

// What a stream is to send now; filled under the session lock, sent after it is released.
struct StreamBatch {
  bool closed = false;
  std::vector<StepRecord> steps;
  std::uint64_t dropped = 0;
  std::vector<Note> notes;
  std::shared_ptr<const FlightPlan> plan;  // the flying plan, when it is new to this stream
  std::uint64_t plan_revision = 0;         // the revision it is announced under
  std::optional<StatusSnapshot> status;
};

class Session {
 public:
  // Starts flying `initial` (a plan from step 0 for `spec`) at `speed`.
  Session(std::string id, Spec spec, double speed, std::shared_ptr<const FlightPlan> initial,
          SessionSettings settings = {});
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;

  const std::string& id() const { return id_; }

  // Stops both threads and closes the streams; idempotent.
  void stop();

  // The session view of docs/API.md, as data.
  SessionView view() const;

  // PATCH: applies `merge` (when given) to the newest spec, checks that the result can be flown
  // live at the new speed (within kMinSpeed..kMaxSpeed, checked by the caller), then bumps the
  // revision and asks for a re-solve. Anything `merge` throws leaves the session as it was.
  // `after` (when given) receives the view as this edit left it, before any later edit.
  EditStatus edit(const SpecMerge& merge, std::optional<double> speed, SessionView* after = nullptr);

  // Queues a command for the sim thread and waits (briefly) until it has been applied, so the
  // view taken afterwards shows its effect.
  CommandStatus command(const SessionCommand& command);

  // Streams.
  void stream_opened();
  void stream_closed();
  int streams() const { return streams_.load(); }
  // The cursor of a new stream: from step 0 of the current run (as far as the ring still holds it),
  // or resuming after the step with seq `last_id`.
  StreamCursor open_cursor(std::optional<std::uint64_t> last_id) const;
  // Waits until there is something new for `cursor` (or `deadline`, or close) and fills batch.
  // Steps are only taken from frame_due on (the stream's frame-rate cap); the rest at once.
  void wait_events(StreamCursor& cursor, SessionClock::time_point frame_due, SessionClock::time_point deadline,
                   bool want_status, StreamBatch& batch) const;

  // GET .../recording: a copy of every step of the current run, from step 0, up to the bound.
  RunRecording recording() const;
  // GET .../metrics: the comparison row (flown_row, compare.hpp) of the current run's first
  // `steps` recorded steps, up to step N, scored with the newest spec; nullopt before a step.
  std::optional<FlownRow> flown_row(std::size_t steps) const;

  // Last request or stream close; the manager reaps sessions idle past the timeout.
  void touch();
  SessionClock::time_point last_activity() const;

 private:
  void run_loop();
  void replan_loop();

  // Everything below runs with mutex_ held.
  void apply_commands(SessionClock::time_point now);
  void advance_clock(SessionClock::time_point now);
  void step_once();
  void restart();
  void install(std::shared_ptr<const FlightPlan> plan);
  void hand_over(std::shared_ptr<const FlightPlan> plan);
  void take_due_plan();
  int lead_steps() const;
  bool mpc_due() const;
  void predict_start(int lead, Vec6& z, int& n) const;
  void update_tracking(const StepRecord& r, const FlightPlan& fp);
  void request_solve(bool from_start);
  void note_error(std::uint64_t revision, std::string message);
  void note_solver(std::uint64_t revision, const IterationInfo& info);
  void anchor_clock(SessionClock::time_point now);
  SessionClock::time_point next_wake(SessionClock::time_point now) const;
  StatusSnapshot status_locked() const;
  SessionView view_locked() const;
  std::uint64_t announced_revision() const;

  const std::string id_;
  const SessionSettings settings_;

  mutable std::mutex mutex_;
  std::condition_variable tick_cv_;    // wakes the sim thread: a command, stop
  std::condition_variable solve_cv_;   // wakes the re-planner: a request, stop
  std::condition_variable applied_cv_; // tells command() its command ran
  mutable std::condition_variable events_cv_;  // wakes streams: steps, notes, plans, status
  std::mutex edit_mutex_;              // one PATCH at a time merges over the newest spec

  // The newest accepted spec: what PATCH merges over, what GET shows, what re-solves use.
  std::shared_ptr<const Spec> spec_;
  std::uint64_t revision_ = 0;       // accepted PATCHes
  std::uint64_t spec_revision_ = 0;  // revision of the newest spec change
  double speed_ = 1.0;

  // Flight.
  std::shared_ptr<const FlightPlan> plan_;          // flying now; valid for steps ≥ its start
  std::shared_ptr<const FlightPlan> initial_plan_;  // from step 0, reused by loop and reset
  std::shared_ptr<const FlightPlan> pending_;       // solved for a step still ahead; flies from it
  Vec6 z_ = Vec6::Zero();
  int n_ = 0;
  std::uint64_t epoch_ = 0;  // bumps on reset and loop: plans from an older epoch's step n are void
  std::uint64_t epoch_first_seq_ = 0;  // seq of the epoch's step 0: where a new stream starts
  bool paused_ = false;
  Pushes pushes_;
  DisturbanceSpec pushes_spec_;
  Vec3 impulse_ = Vec3::Zero();  // commanded pushes waiting for the next step
  bool diverged_ = false;
  std::uint64_t divergence_note_ = 0;  // seq of the `error` saying why; a late stream starts there
  Tracking tracking_ = Tracking::on_plan;
  double tracking_error_ = 0.0;  // m, from the flying plan

  // Clock: steps are due at anchor + k·dt/speed.
  SessionClock::time_point anchor_time_;
  std::uint64_t anchor_steps_ = 0;  // steps run since the anchor
  SessionClock::time_point window_start_;  // realtime factor: sim time over wall time, per ~1 s window
  std::uint64_t window_steps_ = 0;
  double realtime_factor_ = 0.0;

  // Commands.
  std::deque<SessionCommand> commands_;
  std::uint64_t commands_queued_ = 0;
  std::uint64_t commands_applied_ = 0;

  // Re-planning: one pending request at most; request_id_ names the newest, and a solve whose id
  // is no longer the newest stops at its next iteration.
  bool solve_pending_ = false;
  bool solve_from_start_ = false;
  std::atomic<std::uint64_t> request_id_{0};
  std::atomic<bool> stop_requested_{false};
  std::optional<SolveSummary> last_solve_;
  double latency_s_ = 0.0;      // wall seconds a re-solve takes, decaying maximum of the measured
  bool caught_up_ = true;       // false after a late plan: one catch-up re-solve is asked for
  int mpc_next_ = 0;            // mpc: the step the next window is due for
  SolveCounters solves_;

  // Events.
  BoundedRing<StepRecord> frames_;
  BoundedRing<Note> notes_;
  RunRecorder recording_;  // this epoch's steps from step 0, for GET .../recording
  std::uint64_t plan_version_ = 1;    // bumps when the flying plan or its announced revision changes
  std::uint64_t status_version_ = 1;  // bumps on running/paused/finished, speed, reset

  // Lifetime.
  std::atomic<int> streams_{0};
  std::atomic<SessionClock::rep> last_activity_;
  bool stopping_ = false;
  std::thread sim_thread_;
  std::thread replan_thread_;
};

}  // namespace quadlab::server
