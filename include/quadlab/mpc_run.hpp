#pragma once
// A whole MPC run, deterministic (the trajectory never depends on wall time): plan the first
// window at step 0, then fly the latest window's policy u = sat(u_ref + K (z − z_ref)) at the
// offset into that window, with the spec's pushes as in simulate(). Every mpc.replan_every steps
// (n = r, 2r, …) a re-solve is decided; with delay_steps = d it starts from the state predicted at
// n + d (the flying policy, push-free, from the measured z_n) and takes effect at step n + d, the
// old policy flying meanwhile. One re-solve is in flight at a time (as on one re-planner thread):
// decisions due while one is pending are skipped. If the offset ever runs past the window (a
// window shorter than replan_every + d, or failed re-solves), an LQR about the reference flies
// (law_at, flight.hpp).
#include <algorithm>
#include <memory>
#include <vector>

#include "quadlab/flight.hpp"
#include "quadlab/mpc.hpp"
#include "quadlab/nearest_rank.hpp"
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

// The callback sees the first solve's iterations (and may cancel it); re-solves run without one.
// Every step flies through fly_step, as a live session's do.
inline MpcRun fly_mpc(const Spec& spec_in, const IterationCallback& callback = {}) {
  const auto spec = std::make_shared<const Spec>(spec_in);
  const PlanarQuadrotor model(spec->model);
  const MpcSettings& mpc = spec->controller.mpc;
  const int N = spec->horizon;
  const int every = std::max(1, mpc.replan_every);
  const int delay = std::max(0, mpc.delay_steps);
  MpcPlanner planner(*spec);

  MpcRun r;
  r.first = planner.solve(spec->initial_state, 0, callback);
  Flight active{spec, r.first, hold_law(*spec)};  // the window flying now
  Flight pending{spec, {}, active.hold};          // a re-solve in flight, from its start step
  bool has_pending = false;
  std::vector<double> solve_ms;
  solve_ms.reserve(N / every + 1);

  Trajectory& tr = r.trajectory;
  tr.t.resize(N + 1);
  tr.z.resize(N + 1);
  tr.u.resize(N);
  tr.z_des.resize(N + 1);
  for (int n = 0; n <= N; ++n) tr.z_des[n] = reference_at(*spec, n);
  Pushes pushes(spec->disturbance);
  const double dt = spec->model.dt;
  Vec6 z = spec->initial_state;
  tr.z[0] = z;
  for (int n = 0; n < N; ++n) {
    if (has_pending && takes_over(&pending, n)) {
      std::swap(active, pending);
      has_pending = false;
    }
    if (n > 0 && n % every == 0 && !has_pending && n + delay < N) {
      const Plan& plan = planner.solve(predict_state(active, z, n, delay), n + delay);
      ++r.stats.replans;
      r.stats.iterations += plan.solver.iterations;
      solve_ms.push_back(plan.solver.solve_ms);
      if (may_fly(plan)) {
        (delay == 0 ? active : pending).plan = plan;
        has_pending = delay > 0;
      }
    }
    tr.t[n] = n * dt;
    tr.u[n] = fly_step(model, active, n, z, pushes);
    tr.z[n + 1] = z;
  }
  tr.t[N] = N * dt;

  std::sort(solve_ms.begin(), solve_ms.end());
  r.stats.solve_ms_p50 = nearest_rank(solve_ms, 0.50);
  r.stats.solve_ms_p99 = nearest_rank(solve_ms, 0.99);
  r.stats.solve_ms_max = solve_ms.empty() ? 0.0 : solve_ms.back();
  return r;
}

}  // namespace quadlab
