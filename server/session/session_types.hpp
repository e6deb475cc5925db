#pragma once
// What goes into a live session and what comes out, as plain data: commands and their outcome,
// edits and theirs, and the snapshots a view or a stream is made of. The HTTP layer maps the
// outcomes to statuses and the codec turns the snapshots into JSON.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "quadlab/enum_names.hpp"
#include "quadlab/solve_status.hpp"
#include "quadlab/spec.hpp"

namespace quadlab::server {

class SolveGate;  // solve_gate.hpp

using Vec3 = Eigen::Matrix<double, 3, 1>;

enum class SessionAction { pause, resume, reset, step, push };

struct SessionCommand {
  SessionAction action = SessionAction::pause;
  Vec3 impulse = Vec3::Zero();  // (Δvx, Δvy, Δω), push only
};

enum class CommandStatus { applied, closed, queue_full };
enum class EditStatus { applied, closed, too_fast };  // too_fast: speed / dt over kMaxLiveStepsPerSecond

// holding: past the horizon (on_end = hold), the hold law flies.
enum class SessionState { running, paused, holding };

// How the vehicle follows what it is meant to fly (see Session::update_tracking):
//   on_plan   within kOffPlanDistance of the flying plan,
//   off_plan  further than that (a push, a plan that cannot be flown from here),
//   lost      further than kLostDistance from the plan or the reference, a full turn away from the
//             reference attitude, or out of the state range.
enum class Tracking { on_plan, off_plan, lost };

struct SessionSettings {
  std::size_t frame_capacity = 1024;  // steps a stream may lag before it drops (10 s at speed 1)
  std::size_t note_capacity = 256;    // solver iterations and errors kept for slow streams
  std::size_t max_commands = 64;      // queued commands before queue_full
  // Steps of the current run kept for GET .../recording (run_recording.hpp): the longest horizon a
  // spec may have (kMaxHorizon), 1000 s at dt = 0.01; past it the recording says it is truncated.
  std::size_t record_capacity = 100'000;
  // Background re-solves after a PATCH take a slot of this gate (null: ungated). MPC's own
  // window re-plans do not: each is a few bounded iterations (docs/API.md, "Limits").
  SolveGate* gate = nullptr;
};

// Re-planning counters, for the session view (and the tests that check solves are not queued).
struct SolveCounters {
  std::uint64_t started = 0;
  std::uint64_t completed = 0;   // installed (or reported as failed)
  std::uint64_t superseded = 0;  // cancelled or discarded because a newer revision arrived
  std::uint64_t failed = 0;      // diverged or threw: the old plan kept flying, an `error` was sent
};

struct StatusSnapshot {
  SessionState state = SessionState::running;
  double t = 0.0;
  int step = 0;
  double speed = 1.0;
  double realtime_factor = 0.0;
  std::uint64_t revision = 0;
  Tracking tracking = Tracking::on_plan;
  double tracking_error = 0.0;  // m, position error from the flying plan
};

struct SolveSummary {
  SolveStatus status = SolveStatus::converged;
  int iterations = 0;
  double solve_ms = 0.0;
  double cost = 0.0;
};

// GET /api/sessions/{id}, as data.
struct SessionView {
  std::string id;
  std::shared_ptr<const Spec> spec;  // the newest accepted spec
  StatusSnapshot status;
  std::uint64_t plan_revision = 0;   // the revision the flying plan answers
  int streams = 0;
  SolveCounters solves;
  std::optional<SolveSummary> last_solve;
};

}  // namespace quadlab::server

namespace quadlab {

template <>
struct EnumNames<server::SessionAction> {
  static constexpr std::array<std::string_view, 5> names{"pause", "resume", "reset", "step", "push"};
};
template <>
struct EnumNames<server::SessionState> {
  static constexpr std::array<std::string_view, 3> names{"running", "paused", "holding"};
};
template <>
struct EnumNames<server::Tracking> {
  static constexpr std::array<std::string_view, 3> names{"on_plan", "off_plan", "lost"};
};

}  // namespace quadlab
