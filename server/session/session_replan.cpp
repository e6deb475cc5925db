// Background re-planning of a live session: a PATCH publishes a new spec and asks for a solve; the
// re-planner solves from the state and step the vehicle is at, warm-started from the remaining
// controls of the plan flying there, and hands the result to the sim thread. The newest request
// wins: an older solve notices at its next iteration and stops.
#include <algorithm>
#include <cmath>

#include "live_limits.hpp"
#include "live_mpc.hpp"
#include "session.hpp"
#include "solve_gate.hpp"

namespace quadlab::server {

EditStatus Session::edit(const SpecMerge& merge, std::optional<double> speed, SessionView* after) {
  std::lock_guard serial(edit_mutex_);
  std::shared_ptr<const Spec> merged, base;
  double flying_speed = 0.0;
  {
    std::lock_guard lock(mutex_);
    base = spec_;
    flying_speed = speed_;
  }
  // Outside the lock (it validates the whole spec); edit_mutex_ keeps base the newest spec.
  if (merge) merged = std::make_shared<const Spec>(merge(*base));
  if (!flyable_live((merged ? *merged : *base).model.dt, speed.value_or(flying_speed))) return EditStatus::too_fast;
  std::lock_guard lock(mutex_);
  if (stopping_) return EditStatus::closed;
  ++revision_;
  if (speed && *speed != speed_) {
    speed_ = *speed;
    anchor_clock(SessionClock::now());
  }
  if (merged) {
    spec_ = std::move(merged);
    spec_revision_ = revision_;
    request_solve(false);
  } else if (plan_->spec_revision == spec_revision_) {
    ++plan_version_;  // the flying plan already answers this revision: announce it under it
  }
  ++status_version_;
  events_cv_.notify_all();
  if (after != nullptr) *after = view_locked();
  return EditStatus::applied;
}

void Session::request_solve(bool from_start) {
  solve_pending_ = true;
  solve_from_start_ = from_start;
  ++request_id_;  // the solve in progress (if any) is now superseded
  solve_cv_.notify_one();
}

// Steps between asking for a solve and flying its plan. A solve started between two steps and
// taking `latency` sees at most 1 + floor(latency / step time) steps fire before it is done; the
// latency is the measured one with a margin.
int Session::lead_steps() const {
  constexpr double kMargin = 1.25;
  const double steps = latency_s_ * kMargin * speed_ / spec_->model.dt;
  return 1 + static_cast<int>(std::floor(std::min(steps, 1e6)));
}

// Where the vehicle will be `lead` steps from now: the flying plan, then the pending one from its
// start, flown push-free.
void Session::predict_start(int lead, Vec6& z, int& n) const {
  z = predict_state(*plan_, z_, n_, lead, pending_.get());
  n = n_ + lead;
}

// A live `mpc` session re-plans on its own: the next window is due `replan_every` steps after the
// last one started (counting the lead), once the newest spec's plan flies and no window waits for
// its step (a newer one would replace it before it flew).
bool Session::mpc_due() const {
  const Spec& spec = *spec_;
  return spec.controller.type == ControllerType::mpc && !diverged_ && n_ < spec.horizon &&
         !pending_ && plan_->spec_revision == spec_revision_ && n_ + lead_steps() >= mpc_next_;
}

void Session::replan_loop() {
  LiveMpc mpc;
  std::unique_lock lock(mutex_);
  while (true) {
    solve_cv_.wait(lock, [&] { return stopping_ || solve_pending_ || mpc_due(); });
    if (stopping_) return;
    const bool continuous = !solve_pending_;  // an MPC re-plan nobody asked for: no iteration notes
    solve_pending_ = false;
    const bool from_start = !continuous && solve_from_start_;  // a re-plan nobody asked for flies on from here
    const std::uint64_t request = request_id_.load();
    const std::shared_ptr<const Spec> spec = spec_;
    const std::uint64_t revision = revision_;
    const std::uint64_t spec_revision = spec_revision_;
    const std::uint64_t epoch = epoch_;
    Vec6 z = spec->initial_state;
    int n = 0;
    if (!from_start) predict_start(lead_steps(), z, n);
    const bool receding = spec->controller.type == ControllerType::mpc && !from_start;
    if (receding) mpc_next_ = n + spec->controller.mpc.replan_every;
    // Warm start: what the plan flying at step n would still do from there on.
    const Plan& source = from_start ? initial_plan_->plan : flying_at(*plan_, pending_.get(), n).plan;
    const int offset = n - source.start_step;
    std::vector<Vec2> warm;
    if (offset >= 0 && offset < static_cast<int>(source.u.size()) &&
        static_cast<int>(source.u.size()) - offset == spec->horizon - n)
      warm.assign(source.u.begin() + offset, source.u.end());
    ++solves_.started;
    const auto asked = SessionClock::now();
    lock.unlock();

    const IterationCallback callback = [this, request, revision, continuous](const IterationInfo& info) {
      if (stop_requested_.load() || request_id_.load() != request) return false;
      if (continuous) return true;
      std::lock_guard guard(mutex_);
      note_solver(revision, info);
      return true;
    };
    std::shared_ptr<FlightPlan> result;
    std::string failure;
    bool gated_out = false;  // superseded (or stopped) while waiting for a solve slot
    try {
      // A re-solve somebody asked for (a PATCH, MPC's full first solve after it) counts against the
      // one-solve-per-core cap like POST /api/runs; MPC's own short window re-plans do not.
      const auto superseded = [&] { return stop_requested_.load() || request_id_.load() != request; };
      std::optional<SolveGate::Slot> slot;
      if (settings_.gate && !continuous) slot.emplace(*settings_.gate, superseded);
      gated_out = slot && !slot->ok();  // counted as superseded below
      if (!gated_out) {
        if (receding)
          result = mpc.solve(spec, epoch, revision, spec_revision, z, n, callback);
        else
          result = plan_flight(spec, revision, spec_revision, z, n, callback, warm);
      }
    } catch (const std::exception& e) {
      failure = e.what();
    }

    lock.lock();
    if (stopping_) return;
    if (gated_out || request != request_id_.load() || (!from_start && epoch != epoch_)) {
      ++solves_.superseded;  // a newer request is pending, or a reset made the start state void
      continue;
    }
    const double took = std::chrono::duration<double>(SessionClock::now() - asked).count();
    latency_s_ = std::max(took, 0.8 * latency_s_);
    if (!result) {
      ++solves_.failed;
      note_error(revision, "re-solve failed: " + failure + "; the previous plan keeps flying");
      continue;
    }
    const SolverReport& report = result->plan.solver;
    last_solve_ = SolveSummary{report.status, report.iterations, report.solve_ms, report.cost};
    ++solves_.completed;
    if (!may_fly(result->plan)) {
      ++solves_.failed;
      note_error(revision, std::string("re-solve ") + to_string(report.status) + "; the previous plan keeps flying");
      ++status_version_;
      continue;
    }
    if (from_start) initial_plan_ = result;
    hand_over(std::move(result));
  }
}

// A plan for a step still ahead waits for it; one for now or the past flies at once, re-aligned
// to the vehicle if it is late. A late trajectory plan asks for one catch-up re-solve from the
// re-aligned one, with the latency now measured.
void Session::hand_over(std::shared_ptr<const FlightPlan> plan) {
  const int start = plan->plan.start_step;
  if (start > n_) {
    pending_ = std::move(plan);
    return;
  }
  pending_.reset();
  if (start == n_) {
    caught_up_ = true;
    install(std::move(plan));
    return;
  }
  const ControllerType type = plan->spec->controller.type;
  const bool replan = caught_up_ && type != ControllerType::lqr && type != ControllerType::tvlqr &&
                      n_ < plan->spec->horizon && plan->spec_revision == spec_revision_;
  install(realigned(*plan, z_, n_));
  caught_up_ = !replan;
  if (replan) request_solve(false);
}

// Called by the sim thread before each step: the pending plan takes over at its start step.
void Session::take_due_plan() {
  if (takes_over(pending_.get(), n_)) hand_over(std::move(pending_));
}

}  // namespace quadlab::server
