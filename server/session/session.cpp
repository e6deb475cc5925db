// The sim thread of a live session: the real-time clock, commands, one step of the closed loop,
// and what happens at the end of the horizon. Re-planning is in session_replan.cpp, the stream
// side in session_events.cpp.
#include "session.hpp"

#include <algorithm>
#include <cmath>

#include "quadlab/model.hpp"
#include "quadlab/problem.hpp"
#include "tracking.hpp"

namespace quadlab::server {

namespace {

// A host stall longer than this is not caught up: the clock is re-anchored instead, so a session
// never bursts seconds of steps (and frames) at once.
constexpr double kMaxCatchUpSeconds = 0.25;
// Batch steps at high speed: waking for every step at 10× would be 1000 wake-ups a second.
constexpr auto kMinTick = std::chrono::milliseconds(4);
// Paused or idle, the thread still wakes this often to keep the realtime factor current.
constexpr auto kIdleTick = std::chrono::milliseconds(250);
bool same(const DisturbanceSpec& a, const DisturbanceSpec& b) {
  return a.enabled == b.enabled && a.period_steps == b.period_steps && a.magnitude == b.magnitude && a.seed == b.seed;
}

}  // namespace

Session::Session(std::string id, Spec spec, double speed, std::shared_ptr<const FlightPlan> initial,
                 SessionSettings settings)
    : id_(std::move(id)),
      settings_(settings),
      spec_(std::make_shared<const Spec>(std::move(spec))),
      speed_(speed),
      plan_(initial),
      initial_plan_(initial),
      z_(spec_->initial_state),
      pushes_(initial->spec->disturbance),
      pushes_spec_(initial->spec->disturbance),
      frames_(settings.frame_capacity),
      notes_(settings.note_capacity),
      recording_(settings.record_capacity),
      last_activity_(SessionClock::now().time_since_epoch().count()) {
  const SolverReport& first = initial->plan.solver;
  last_solve_ = SolveSummary{first.status, first.iterations, first.solve_ms, first.cost};
  latency_s_ = first.solve_ms / 1000.0;  // the first re-solve's lead; each solve measures its own
  const auto now = SessionClock::now();
  anchor_clock(now);
  window_start_ = now;
  sim_thread_ = std::thread([this] { run_loop(); });
  replan_thread_ = std::thread([this] { replan_loop(); });
}

Session::~Session() { stop(); }

void Session::stop() {
  {
    std::lock_guard lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
    stop_requested_ = true;
  }
  tick_cv_.notify_all();
  solve_cv_.notify_all();
  applied_cv_.notify_all();
  events_cv_.notify_all();
  if (sim_thread_.joinable()) sim_thread_.join();
  if (replan_thread_.joinable()) replan_thread_.join();
}

CommandStatus Session::command(const SessionCommand& command) {
  std::unique_lock lock(mutex_);
  if (stopping_) return CommandStatus::closed;
  if (commands_.size() >= settings_.max_commands) return CommandStatus::queue_full;
  commands_.push_back(command);
  const std::uint64_t ticket = ++commands_queued_;
  tick_cv_.notify_one();
  // The sim thread applies commands as soon as it wakes; the wait only bounds a stalled host.
  applied_cv_.wait_for(lock, std::chrono::seconds(2), [&] { return stopping_ || commands_applied_ >= ticket; });
  return CommandStatus::applied;
}

void Session::run_loop() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    const auto now = SessionClock::now();
    const std::uint64_t before = frames_.next_seq();
    const std::uint64_t status_before = status_version_;
    apply_commands(now);
    if (!paused_) advance_clock(now);
    if (now - window_start_ >= std::chrono::seconds(1)) {
      const double wall = std::chrono::duration<double>(now - window_start_).count();
      realtime_factor_ = window_steps_ * plan_->spec->model.dt / wall;
      window_start_ = now;
      window_steps_ = 0;
    }
    if (frames_.next_seq() != before || status_version_ != status_before) events_cv_.notify_all();
    tick_cv_.wait_until(lock, next_wake(SessionClock::now()), [&] { return stopping_ || !commands_.empty(); });
  }
}

void Session::apply_commands(SessionClock::time_point now) {
  if (commands_.empty()) return;
  while (!commands_.empty()) {
    const SessionCommand c = commands_.front();
    commands_.pop_front();
    switch (c.action) {
      case SessionAction::pause:
        paused_ = true;
        break;
      case SessionAction::resume:
        if (diverged_) break;  // only a reset brings a diverged vehicle back
        paused_ = false;
        anchor_clock(now);
        break;
      case SessionAction::reset:
        restart();
        if (diverged_) paused_ = false;  // the divergence paused it, not the user
        diverged_ = false;
        anchor_clock(now);
        break;
      case SessionAction::step:
        if (paused_ && !diverged_) step_once();
        break;
      case SessionAction::push:
        impulse_ += c.impulse;
        break;
    }
    ++status_version_;
    ++commands_applied_;
  }
  applied_cv_.notify_all();
}

void Session::anchor_clock(SessionClock::time_point now) {
  anchor_time_ = now;
  anchor_steps_ = 0;
}

void Session::advance_clock(SessionClock::time_point now) {
  const double steps_per_second = speed_ / plan_->spec->model.dt;
  const double elapsed = std::chrono::duration<double>(now - anchor_time_).count();
  const auto due = static_cast<std::uint64_t>(elapsed * steps_per_second);
  if (due <= anchor_steps_) return;
  std::uint64_t run = due - anchor_steps_;
  const auto max_run = static_cast<std::uint64_t>(std::max(1.0, kMaxCatchUpSeconds * steps_per_second));
  const bool stalled = run > max_run;
  run = std::min(run, max_run);
  for (std::uint64_t i = 0; i < run && !paused_; ++i) {
    step_once();
    ++anchor_steps_;
  }
  if (stalled) anchor_clock(now);
}

SessionClock::time_point Session::next_wake(SessionClock::time_point now) const {
  if (paused_) return now + kIdleTick;
  const double seconds_per_step = plan_->spec->model.dt / speed_;
  const auto next_step = anchor_time_ + std::chrono::duration_cast<SessionClock::duration>(
                                            std::chrono::duration<double>((anchor_steps_ + 1) * seconds_per_step));
  return std::clamp(next_step, now + kMinTick, now + kIdleTick);
}

// One step of the closed loop (fly_step): the plan's policy up to its horizon, the hold law after
// it; then any commanded impulse.
void Session::step_once() {
  take_due_plan();
  const std::shared_ptr<const FlightPlan> flying = plan_;  // plan_ may change below (take_due_plan)
  const FlightPlan& fp = *flying;
  const Spec& spec = *fp.spec;

  StepRecord r;
  r.n = n_;
  r.t = n_ * spec.model.dt;
  r.z = z_;
  r.z_des = n_ < spec.horizon ? reference_at(spec, n_) : fp.hold.target;
  r.u = fly_step(PlanarQuadrotor(spec.model), fp, n_, z_, pushes_);
  if (!impulse_.isZero()) {
    z_[kVx] += impulse_[0];
    z_[kVy] += impulse_[1];
    z_[kOmega] += impulse_[2];
    impulse_.setZero();
  }
  r.seq = frames_.next_seq();  // what push stamps; the recording keeps it too
  frames_.push(r);
  recording_.add(r);
  update_tracking(r, fp);
  ++n_;
  ++window_steps_;
  take_due_plan();  // a plan solved for this step flies from it, before a newer one can replace it
  if (spec_->controller.type == ControllerType::mpc) solve_cv_.notify_one();  // the next window may be due

  if (!in_state_range(z_)) {
    // Keep the last sane frame on screen and say why the vehicle stopped.
    paused_ = true;
    diverged_ = true;
    tracking_ = Tracking::lost;
    ++status_version_;
    divergence_note_ = notes_.next_seq();
    note_error(revision_, "the vehicle left the sane state range at step " + std::to_string(n_) +
                              "; reset the session to fly again");
    return;
  }
  if (n_ == spec.horizon) ++status_version_;  // running → holding, or the loop below
  if (n_ >= spec.horizon && spec.on_end == OnEnd::loop) restart();
}

void Session::update_tracking(const StepRecord& r, const FlightPlan& fp) {
  tracking_error_ = position_error(r.z, planned_state(fp, r.n));
  const Tracking now = classify_tracking(tracking_, r.z, planned_state(fp, r.n), r.z_des);
  if (now != tracking_) {
    tracking_ = now;
    ++status_version_;
  }
}

// Back to the initial state at step 0 in a new epoch, flying the initial plan; if the spec has
// changed since that plan was solved, ask for a fresh one from step 0 (the old one flies meanwhile).
void Session::restart() {
  z_ = spec_->initial_state;
  n_ = 0;
  ++epoch_;
  epoch_first_seq_ = frames_.next_seq();
  recording_.restart();
  impulse_.setZero();
  pushes_ = Pushes(initial_plan_->spec->disturbance);
  pushes_spec_ = initial_plan_->spec->disturbance;
  pending_.reset();
  mpc_next_ = 0;
  tracking_ = Tracking::on_plan;
  tracking_error_ = 0.0;
  install(initial_plan_);
  if (initial_plan_->spec_revision != spec_revision_) request_solve(true);
  ++status_version_;
}

void Session::install(std::shared_ptr<const FlightPlan> plan) {
  const bool new_dt = plan->spec->model.dt != plan_->spec->model.dt;
  plan_ = std::move(plan);
  if (!same(plan_->spec->disturbance, pushes_spec_)) {
    pushes_ = Pushes(plan_->spec->disturbance);
    pushes_spec_ = plan_->spec->disturbance;
  }
  if (new_dt) anchor_clock(SessionClock::now());
  ++plan_version_;
  ++status_version_;
  events_cv_.notify_all();
}

}  // namespace quadlab::server
