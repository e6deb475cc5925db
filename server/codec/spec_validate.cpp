// The one validator of a complete spec, shared by the CLI, POST /api/runs and the live sessions.
// It names the first field at fault the way a client wrote it: "controller.schedule[2].Q[4]".
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "json_fields.hpp"
#include "quadlab/scenarios.hpp"
#include "spec_codec.hpp"

namespace quadlab::server {

namespace {

using fields::element;
using fields::member;

// States and targets beyond kStateLimit are not a planar quadrotor any more; iLQR calls a
// rollout that leaves it diverged.
constexpr double kMaxState = kStateLimit;

void require(bool ok, const std::string& field, const std::string& message) {
  if (!ok) throw invalid_field(field, message);
}

void require_finite(double x, const std::string& field) {
  require(std::isfinite(x), field, "must be a finite number");
}

template <class V>
void require_each(const V& v, const std::string& field, bool (*ok)(double), const std::string& message) {
  for (int i = 0; i < v.size(); ++i) {
    require_finite(v[i], element(field, i));
    require(ok(v[i]), element(field, i), message);
  }
}

bool is_state(double x) { return std::abs(x) <= kMaxState; }
bool non_negative(double x) { return x >= 0.0; }
bool positive(double x) { return x > 0.0; }
bool not_nan(double x) { return !std::isnan(x); }

void validate_reference(const ReferenceSpec& r, const std::string& path) {
  require_each(r.target, member(path, "target"), is_state, within_state_range());
  require_finite(r.radius, member(path, "radius"));
  require(r.radius > 0.0 && r.radius <= kMaxState, member(path, "radius"), "must be > 0 (m) and at most " + number_text(kMaxState));
  require(r.period_steps >= 1, member(path, "period_steps"), "must be at least 1");
  require_finite(r.theta, member(path, "theta"));
}

void validate_segment(const Segment& s, int horizon, const std::string& path) {
  require(s.from >= 0, member(path, "from"), "must be at least 0");
  require(s.to <= horizon, member(path, "to"), "must be at most the horizon (" + std::to_string(horizon) + ")");
  require(s.from < s.to, member(path, "to"), "must be greater than from (" + std::to_string(s.from) + ")");
  require_each(s.Q, member(path, "Q"), non_negative, "must be ≥ 0 (Q is positive semi-definite)");
  require_each(s.target, member(path, "target"), is_state, within_state_range());
}

// Thrust limits may be infinite (no limit) but never NaN, and never cross.
void validate_limits(const ControllerSpec& c, const std::string& path) {
  for (int i = 0; i < 2; ++i) {
    require(not_nan(c.u_min[i]) && c.u_min[i] < INFINITY, element(member(path, "u_min"), i), "must be a number or null");
    require(not_nan(c.u_max[i]) && c.u_max[i] > -INFINITY, element(member(path, "u_max"), i), "must be a number or null");
    require(c.u_min[i] <= c.u_max[i], member(path, "u_min"),
            "must not exceed u_max (rotor " + std::to_string(i + 1) + ")");
  }
}

// The work of an MPC run in steps × iterations: the first window's full solve, plus, for every
// re-solve, its window × (mpc.max_iterations + 1) (the + 1: the warm start's rollout and the
// window's problem and plan copies cost about one more pass). Stops counting past `cap`.
long long mpc_resolve_work(const ControllerSpec& c, int N, long long cap) {
  const MpcSettings& m = c.mpc;
  long long work = 0;
  for (long long n = m.replan_every; n + m.delay_steps < N && work <= cap; n += m.replan_every) {
    const long long start = n + m.delay_steps;
    const long long end = m.horizon == 0 ? N : std::min<long long>(start + m.horizon, N);
    work += (end - start) * (m.max_iterations + 1LL);
  }
  return work;
}

// The first window's full solve, in steps × iterations.
long long mpc_first_work(const ControllerSpec& c, int horizon) {
  const MpcSettings& m = c.mpc;
  return static_cast<long long>(m.horizon == 0 ? horizon : std::min(m.horizon, horizon)) * c.max_iterations;
}

// controller.mpc's ranges; for controller mpc, the run's work against the budget.
void validate_mpc(const ControllerSpec& c, int horizon, const std::string& controller_path) {
  const MpcSettings& m = c.mpc;
  const std::string path = member(controller_path, "mpc");
  require(m.horizon >= 0 && m.horizon <= kMaxHorizon, member(path, "horizon"),
          "must be between 0 (to the end of the scenario) and " + std::to_string(kMaxHorizon) + " steps");
  require(m.replan_every >= 1 && m.replan_every <= kMaxHorizon, member(path, "replan_every"),
          "must be between 1 and " + std::to_string(kMaxHorizon) + " steps");
  require(m.max_iterations >= 1 && m.max_iterations <= kMaxIlqrIterations, member(path, "max_iterations"),
          "must be between 1 and " + std::to_string(kMaxIlqrIterations));
  require(m.delay_steps >= 0 && m.delay_steps <= kMaxHorizon, member(path, "delay_steps"),
          "must be between 0 and " + std::to_string(kMaxHorizon) + " steps");
  if (c.type != ControllerType::mpc) return;
  const long long first = mpc_first_work(c, horizon);
  require(first <= kIlqrWorkBudget, member(controller_path, "max_iterations"),
          "first window × max_iterations = " + std::to_string(first) + " exceeds the work budget of " +
              std::to_string(kIlqrWorkBudget) + "; lower max_iterations or controller.mpc.horizon");
  const long long work = first + mpc_resolve_work(c, horizon, kIlqrWorkBudget);
  require(work <= kIlqrWorkBudget, member(path, "max_iterations"),
          "the MPC work (first window × controller.max_iterations + Σ re-solve window × (max_iterations + 1)) = " +
              std::to_string(work) + " exceeds the work budget of " + std::to_string(kIlqrWorkBudget) +
              "; raise replan_every or lower horizon or max_iterations");
}

void validate_controller(const ControllerSpec& c, int horizon, const std::string& path) {
  require_each(c.Q, member(path, "Q"), non_negative, "must be ≥ 0 (Q is positive semi-definite)");
  require_each(c.R, member(path, "R"), positive, "must be > 0 (R is positive definite)");
  require(c.schedule.size() <= kMaxScheduleSegments, member(path, "schedule"),
          "must have at most " + std::to_string(kMaxScheduleSegments) + " segments");
  for (std::size_t i = 0; i < c.schedule.size(); ++i)
    validate_segment(c.schedule[i], horizon, element(member(path, "schedule"), i));
  validate_limits(c, path);
  const std::string iterations = member(path, "max_iterations");
  require(c.max_iterations >= 1 && c.max_iterations <= kMaxIlqrIterations, iterations,
          "must be between 1 and " + std::to_string(kMaxIlqrIterations));
  require_finite(c.tolerance, member(path, "tolerance"));
  require(c.tolerance > 0.0, member(path, "tolerance"), "must be > 0");
  if (c.type == ControllerType::ilqr) {
    const long long work = static_cast<long long>(horizon) * c.max_iterations;
    require(work <= kIlqrWorkBudget, iterations,
            "horizon × max_iterations = " + std::to_string(work) + " exceeds the iLQR work budget of " +
                std::to_string(kIlqrWorkBudget) + "; lower max_iterations or the horizon");
  }
  validate_mpc(c, horizon, path);
}

void validate_disturbance(const DisturbanceSpec& d, const std::string& path) {
  require(d.period_steps >= 1, member(path, "period_steps"), "must be at least 1");
  require_finite(d.magnitude, member(path, "magnitude"));
  require(d.magnitude >= 0.0 && d.magnitude <= kMaxState, member(path, "magnitude"), "must be ≥ 0 and at most " + number_text(kMaxState));
}

}  // namespace

void validate_model(const ModelParams& m, const std::string& path) {
  const auto check = [&](double x, const char* key, const char* unit) {
    require_finite(x, member(path, key));
    require(x > 0.0, member(path, key), std::string("must be > 0 (") + unit + ")");
  };
  check(m.mass, "mass", "kg");
  check(m.inertia, "inertia", "kg·m²");
  check(m.arm, "arm", "m");
  check(m.dt, "dt", "s");
  require(m.dt <= 1.0, member(path, "dt"), "must be at most 1 s");
  require_finite(m.gravity, member(path, "gravity"));
  require(m.gravity >= 0.0, member(path, "gravity"), "must be ≥ 0 (m/s²)");
  require(m.integrator == Integrator::euler || m.integrator == Integrator::rk4, member(path, "integrator"),
          "must be euler or rk4");
}

void validate_live(const ModelParams& m, double speed, const std::string& path) {
  if (!flyable_live(m.dt, speed)) throw too_fast_error(speed, path);
}

std::string number_text(double x) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", x);
  return text;
}

std::string within_state_range() { return "must be within ±" + number_text(kStateLimit); }

ApiError too_fast_error(double speed, const std::string& path) {
  char message[128];
  std::snprintf(message, sizeof message, "must be at least %g s for a live session at speed %g (%g steps per second at most)",
                speed / kMaxLiveStepsPerSecond, speed, kMaxLiveStepsPerSecond);
  return invalid_field(member(path, "dt"), message);
}

double work_share(const Spec& s) {
  const ControllerSpec& c = s.controller;
  switch (c.type) {
    case ControllerType::ilqr:
      return static_cast<double>(s.horizon) * c.max_iterations / static_cast<double>(kIlqrWorkBudget);
    case ControllerType::mpc:
      return static_cast<double>(mpc_first_work(c, s.horizon) + mpc_resolve_work(c, s.horizon, kIlqrWorkBudget)) /
             static_cast<double>(kIlqrWorkBudget);
    default:  // LQR and TV-LQR over kMaxHorizon steps take at most about a quarter of the budget's time
      return 0.25 * s.horizon / kMaxHorizon;
  }
}

void validate(const Spec& s) {
  require(scenario_spec(s.scenario).has_value(), "scenario", "unknown scenario \"" + s.scenario + "\"");
  validate_model(s.model, "model");
  require(s.horizon >= 1 && s.horizon <= kMaxHorizon, "horizon",
          "must be between 1 and " + std::to_string(kMaxHorizon) + " steps");
  require_each(s.initial_state, "initial_state", is_state, within_state_range());
  validate_reference(s.reference, "reference");
  validate_controller(s.controller, s.horizon, "controller");
  validate_disturbance(s.disturbance, "disturbance");
}

}  // namespace quadlab::server
