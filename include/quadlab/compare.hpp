#pragma once
// Runs side by side: the pushes a run gets, and the figures a comparison table shows for it.
// Pushes depend only on the disturbance spec and the step count (never on the state), so runs
// that share both get the same pushes whatever their controller.
#include <cmath>
#include <optional>
#include <vector>

#include "quadlab/run.hpp"

namespace quadlab {

// A push after step n: z_{n+1} += (Δvx, Δvy, Δω).
struct Push {
  int n = 0;
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();
};

// The pushes a run of N steps with disturbance d gets, as closed_loop_step applies them.
inline std::vector<Push> push_schedule(const DisturbanceSpec& d, int N) {
  std::vector<Push> out;
  Pushes pushes(d);
  for (int n = 0; n < N; ++n)
    if (pushes.due(n)) out.push_back({n, pushes.next()});
  return out;
}

// The first time after which the position error stays within `tolerance` to the end; nullopt when
// the final error is outside it.
inline std::optional<double> settle_time(const Trajectory& tr, double tolerance) {
  std::optional<double> t;
  for (std::size_t n = tr.z.size(); n-- > 0;) {
    const double e = std::hypot(tr.z[n][kX] - tr.z_des[n][kX], tr.z[n][kY] - tr.z_des[n][kY]);
    if (!(e <= tolerance)) break;
    t = tr.t[n];
  }
  return t;
}

// One run's line of a comparison table.
struct ComparisonRow {
  double cost = 0.0;
  double max_position_error = 0.0;  // m
  double rms_position_error = 0.0;  // m
  double max_abs_u = 0.0;           // N
  int saturated_steps = 0;
  std::optional<double> settle_time;  // s, within kSettleTolerance
};

inline constexpr double kSettleTolerance = 0.1;  // m, as a sweep run's success_tolerance

inline ComparisonRow comparison_row(const Trajectory& tr, const Metrics& m) {
  ComparisonRow row;
  row.cost = m.cost;
  row.max_position_error = m.max_position_error;
  row.rms_position_error = m.rms_position_error;
  row.max_abs_u = std::max(std::abs(m.u_min_seen), std::abs(m.u_max_seen));
  row.saturated_steps = m.saturated_steps;
  row.settle_time = settle_time(tr, kSettleTolerance);
  return row;
}

inline ComparisonRow comparison_row(const RunResult& r) { return comparison_row(r.trajectory, r.metrics); }

// The row of a run flown so far (a live session's): states z_0..z_m with m ≤ N, the controls
// u_0..u_{m−1} and the references it flew against. J counts the m stages flown with the spec's
// weights, and the terminal term once m = N, so a finished run's row is the whole run's.
inline ComparisonRow flown_row(const Spec& spec, const Trajectory& tr) {
  const int m = static_cast<int>(tr.u.size());
  Problem p = make_problem(spec, tr.z.front(), 0, m);
  p.z_des = tr.z_des;
  if (m < spec.horizon) p.q[m] = Vec6::Zero();  // the terminal term is paid at N only
  return comparison_row(tr, evaluate(tr, p));
}

}  // namespace quadlab
