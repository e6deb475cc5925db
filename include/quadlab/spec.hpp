#pragma once
// A run, described as plain data: the model, the horizon, the reference, the controller and its
// weights, thrust limits and the random pushes. The CLI and the HTTP API both read and write it as
// JSON (server/); the study's scenarios are default values of it (scenarios.hpp).
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "quadlab/enum_names.hpp"
#include "quadlab/model.hpp"
#include "quadlab/types.hpp"

namespace quadlab {

enum class ControllerType { lqr, tvlqr, ilqr, mpc };
enum class InitialControls { hover, zeros };
enum class ReferenceType {
  setpoint,  // z_des = target at every step
  circle,    // ERRATA "Tracking": a circle of `radius` with period `period_steps`, at θ = theta
  schedule,  // z_des of step n = target of the schedule segment containing n
};
enum class OnEnd { hold, loop };  // what a live session does when the horizon ends

template <> struct EnumNames<ControllerType> { static constexpr std::array<std::string_view, 4> names{"lqr", "tvlqr", "ilqr", "mpc"}; };
template <> struct EnumNames<InitialControls> { static constexpr std::array<std::string_view, 2> names{"hover", "zeros"}; };
template <> struct EnumNames<ReferenceType> { static constexpr std::array<std::string_view, 3> names{"setpoint", "circle", "schedule"}; };
template <> struct EnumNames<OnEnd> { static constexpr std::array<std::string_view, 2> names{"hold", "loop"}; };

// Steps from ≤ n < to use Q and target; the segment whose `to` is the horizon also covers step N.
struct Segment {
  int from = 0;
  int to = 0;
  Vec6 Q = Vec6::Ones();  // diagonal of the state Hessian Q_n (the study's 2Q̄)
  Vec6 target = Vec6::Zero();
};

struct ReferenceSpec {
  ReferenceType type = ReferenceType::setpoint;
  Vec6 target = Vec6::Zero();
  double radius = 1.0;     // m (circle)
  int period_steps = 1000; // steps per lap (circle)
  double theta = 0.0;      // rad, the orientation asked for along the circle
};

// Receding-horizon iLQR (controller "mpc", mpc.hpp): re-solve a window of the problem every
// replan_every steps from the measured state, warm-started from the previous window.
struct MpcSettings {
  int horizon = 100;        // steps in the window; 0: to the scenario's end N (a shrinking horizon)
  int replan_every = 1;     // steps between re-solves (≥ 1)
  int max_iterations = 1;   // iLQR iterations per warm re-solve (the first solve uses controller.max_iterations)
  int delay_steps = 0;      // whole runs: a re-solve decided at step n starts from the state predicted
                            // at n + delay_steps and takes effect there (compute latency)
};

struct ControllerSpec {
  ControllerType type = ControllerType::lqr;
  Vec6 Q = Vec6::Ones();  // diagonal, where no schedule segment covers a step
  Vec2 R = Vec2::Ones();  // diagonal of the control Hessian
  std::vector<Segment> schedule;
  Vec2 u_min = Vec2::Constant(-INFINITY);  // N per rotor; −∞ and +∞ mean no limit
  Vec2 u_max = Vec2::Constant(INFINITY);
  int max_iterations = 100;  // iLQR
  double tolerance = 1e-6;   // iLQR: stop when the relative cost decrease falls below this
  InitialControls initial_controls = InitialControls::hover;
  MpcSettings mpc;

  bool limited() const { return (u_min.array() > -INFINITY).any() || (u_max.array() < INFINITY).any(); }
};

struct DisturbanceSpec {
  bool enabled = false;
  int period_steps = 100;  // push after step i when i % period_steps == 0
  double magnitude = 1.0;  // U(−magnitude, magnitude) on vx, vy and ω
  std::uint64_t seed = 1;
};

struct Spec {
  std::string scenario = "hover";
  ModelParams model;
  int horizon = 1000;  // N steps
  Vec6 initial_state = Vec6::Zero();
  ReferenceSpec reference;
  ControllerSpec controller;
  DisturbanceSpec disturbance;
  OnEnd on_end = OnEnd::hold;
};

}  // namespace quadlab
