#pragma once
// A whole MPC run, deterministic (the trajectory never depends on wall time): plan the first
// window at step 0, then fly the latest window's policy u = sat(u_ref + K (z − z_ref)) at the
// offset into that window, with the spec's pushes as in simulate(). Every mpc.replan_every steps
// (n = r, 2r, …) a re-solve is decided; with delay_steps = d it starts from the state predicted at
// n + d (the flying policy, push-free, from the measured z_n) and takes effect at step n + d, the
// old policy flying meanwhile. One re-solve is in flight at a time (as on one re-planner thread):
// decisions due while one is pending are skipped. If the offset ever runs past the window (a
// window shorter than replan_every + d, or failed re-solves), an LQR about the reference flies.
#include <algorithm>
#include <cmath>
#include <vector>

#include "quadlab/mpc.hpp"
#include "quadlab/plan.hpp"
#include "quadlab/simulate.hpp"

namespace quadlab {

// The re-solves after the first plan (which is RunResult.plan, with its own solver report).
struct MpcStats {
  int replans = 0;           // re-solves
  long long iterations = 0;  // iLQR iterations summed over them
  double solve_ms_p50 = 0.0;  // wall time per re-solve (0 when there were none)
  double solve_ms_p99 = 0.0;
  double solve_ms_max = 0.0;
};

struct MpcRun {
  Plan first;  // the window planned at step 0
  Trajectory trajectory;
  MpcStats stats;
};

namespace detail {

// The nearest-rank percentile of sorted values.
inline double percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0.0;
  const auto rank = static_cast<std::size_t>(std::ceil(p * static_cast<double>(sorted.size())));
  return sorted[std::clamp<std::size_t>(rank, 1, sorted.size()) - 1];
}

// What flies at absolute step n: the window's policy, or past it the fallback LQR about z_des,n.
class MpcLaw {
 public:
  explicit MpcLaw(const Spec& spec)
      : spec_(spec), u_star_(PlanarQuadrotor(spec.model).hover()),
        K_(hover_lqr(spec.model, weight_at(spec, spec.horizon), spec.controller.R).K) {}

  Vec2 control(const Plan& plan, int n, const Vec6& z) const {
    const int i = n - plan.start_step;
    if (0 <= i && i < plan.policy.size()) return plan.policy.control(i, z);
    const Vec2 u = u_star_ + K_ * (z - reference_at(spec_, n));
    return u.cwiseMax(spec_.controller.u_min).cwiseMin(spec_.controller.u_max);
  }

 private:
  const Spec& spec_;
  Vec2 u_star_;
  Mat26 K_;
};

// A re-solve's plan may fly if it did not diverge and its policy is finite.
inline bool flyable(const Plan& plan) {
  if (plan.solver.status == SolveStatus::diverged) return false;
  for (const Mat26& K : plan.policy.K)
    if (!K.allFinite()) return false;
  for (const Vec2& u : plan.policy.u_ref)
    if (!u.allFinite()) return false;
  return true;
}

}  // namespace detail

// The callback sees the first solve's iterations (and may cancel it); re-solves run without one.
inline MpcRun fly_mpc(const Spec& spec, const IterationCallback& callback = {}) {
  const PlanarQuadrotor model(spec.model);
  const MpcSettings& mpc = spec.controller.mpc;
  const int N = spec.horizon;
  const int every = std::max(1, mpc.replan_every);
  const int delay = std::max(0, mpc.delay_steps);
  MpcPlanner planner(spec);
  const detail::MpcLaw law(spec);

  MpcRun r;
  r.first = planner.solve(spec.initial_state, 0, callback);
  Plan active = r.first;  // the window flying now
  Plan pending;           // a re-solve in flight, effective at step pending_at
  int pending_at = -1;
  std::vector<double> solve_ms;
  solve_ms.reserve(N / every + 1);

  Trajectory& tr = r.trajectory;
  tr.t.resize(N + 1);
  tr.z.resize(N + 1);
  tr.u.resize(N);
  tr.z_des.resize(N + 1);
  for (int n = 0; n <= N; ++n) tr.z_des[n] = reference_at(spec, n);
  Pushes pushes(spec.disturbance);
  const double dt = spec.model.dt;
  Vec6 z = spec.initial_state;
  tr.z[0] = z;
  for (int n = 0; n < N; ++n) {
    if (n == pending_at) {
      std::swap(active, pending);
      pending_at = -1;
    }
    if (n > 0 && n % every == 0 && pending_at < 0 && n + delay < N) {
      Vec6 z_start = z;  // the state the re-solve starts from: predicted at n + delay
      for (int i = n; i < n + delay; ++i) z_start = model.step(z_start, law.control(active, i, z_start));
      const Plan& plan = planner.solve(z_start, n + delay);
      ++r.stats.replans;
      r.stats.iterations += plan.solver.iterations;
      solve_ms.push_back(plan.solver.solve_ms);
      if (detail::flyable(plan)) {
        if (delay == 0) {
          active = plan;
        } else {
          pending = plan;
          pending_at = n + delay;
        }
      }
    }
    tr.t[n] = n * dt;
    tr.u[n] = law.control(active, n, z);
    z = model.step(z, tr.u[n]);
    if (pushes.due(n)) pushes.apply(z);
    tr.z[n + 1] = z;
  }
  tr.t[N] = N * dt;

  std::sort(solve_ms.begin(), solve_ms.end());
  r.stats.solve_ms_p50 = detail::percentile(solve_ms, 0.50);
  r.stats.solve_ms_p99 = detail::percentile(solve_ms, 0.99);
  r.stats.solve_ms_max = solve_ms.empty() ? 0.0 : solve_ms.back();
  return r;
}

}  // namespace quadlab
