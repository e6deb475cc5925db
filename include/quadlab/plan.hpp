#pragma once
// From a spec to a closed-loop policy: LQR, TV-LQR or iLQR, over the steps start..N from a given
// state; MPC, over one window start..end of them (mpc.hpp re-solves the windows). A whole run
// plans from step 0; a live session re-plans from where the vehicle is.
#include <algorithm>
#include <chrono>
#include <optional>
#include <span>
#include <vector>

#include "quadlab/ilqr.hpp"
#include "quadlab/lqr.hpp"
#include "quadlab/policy.hpp"
#include "quadlab/problem.hpp"
#include "quadlab/simulate.hpp"
#include "quadlab/spec.hpp"
#include "quadlab/tvlqr.hpp"

namespace quadlab {

struct SolverReport {
  SolveStatus status = SolveStatus::converged;
  int iterations = 0;
  double cost = 0.0;  // J of the planned trajectory
  double solve_ms = 0.0;
  std::vector<IterationInfo> log;  // iLQR only
};

// A plan over the steps start..end, where end = N except for MPC's window (mpc_window_end); its
// problem, policy and trajectories are indexed from 0 = step start.
struct Plan {
  int start_step = 0;
  Problem problem;        // over steps start..end
  Policy policy;          // steps start..end−1, indexed from 0
  std::vector<Vec6> z;    // the planned (nominal, push-free) trajectory, end − start + 1
  std::vector<Vec2> u;    // end − start
  SolverReport solver;
  std::optional<LqrSolution> lqr;  // the LQR controller's gains
};

// Infinite-horizon LQR about hover (θ = 0 is the only rest orientation, model.hpp) with the
// diagonal weights q, r.
inline LqrSolution hover_lqr(const ModelParams& params, const Vec6& q, const Vec2& r) {
  const PlanarQuadrotor model(params);
  const Jacobians J = model.linearize(Vec6::Zero(), model.hover());
  return solve_dare(J.A, J.B, q.asDiagonal(), r.asDiagonal());
}

// LQR's DARE as a solve status: converged, out of iterations, or blown up.
inline SolveStatus lqr_status(const LqrSolution& lqr) {
  if (lqr.converged) return SolveStatus::converged;
  return lqr.P.allFinite() ? SolveStatus::max_iterations : SolveStatus::diverged;
}

// What flies once a plan's horizon N has passed: the LQR about hover with the final weights,
// holding z_des,N. ERRATA: θ = 0 (mod 2π) is the only rest orientation, so this is valid for every
// scenario's final target (the flip ends at θ = 2π).
struct HoldLaw {
  LqrSolution lqr;
  Vec6 target = Vec6::Zero();
  Policy policy;  // stationary
};

inline HoldLaw hold_law(const Spec& spec) {
  HoldLaw h;
  h.lqr = hover_lqr(spec.model, weight_at(spec, spec.horizon), spec.controller.R);
  h.target = reference_at(spec, spec.horizon);
  const PlanarQuadrotor model(spec.model);
  h.policy = stationary_policy(h.target, model.hover(), h.lqr.K, spec.controller.u_min, spec.controller.u_max);
  return h;
}

// MPC's window from step n: steps n..end with end = min(n + mpc.horizon, N), or N when
// mpc.horizon is 0 (a shrinking horizon).
inline int mpc_window_end(const Spec& spec, int n) {
  const int h = spec.controller.mpc.horizon;
  return h <= 0 ? spec.horizon : std::min(n + h, spec.horizon);
}

// The terminal Hessian of an MPC window ending at step `end` < N: the infinite-horizon LQR's P
// about hover with Q = weight_at(end) and R, i.e. ½ z̄ᵀ P z̄ stands in for the cost of the steps
// the window cuts off. nullopt at end = N (the problem's own q[N]) or if the DARE has no finite P.
inline std::optional<Mat6> mpc_terminal_P(const Spec& spec, int end) {
  if (end >= spec.horizon) return std::nullopt;
  const LqrSolution lqr = hover_lqr(spec.model, weight_at(spec, end), spec.controller.R);
  if (!lqr.P.allFinite()) return std::nullopt;
  return lqr.P;
}

namespace detail {

inline double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Policy u = u* + K (z − z_des,n) (+ k_n) around the reference.
inline Policy reference_policy(const Problem& p, std::span<const Mat26> K, std::span<const Vec2> k) {
  const int N = p.horizon();
  Policy policy;
  policy.z_ref.assign(p.z_des.begin(), p.z_des.begin() + N);
  policy.u_ref.assign(N, p.u_ref);
  for (int n = 0; n < N && !k.empty(); ++n) policy.u_ref[n] += k[n];
  policy.K.assign(K.begin(), K.end());
  policy.u_min = p.u_min;
  policy.u_max = p.u_max;
  return policy;
}

// LQR and TV-LQR plan no trajectory of their own: predict it by flying the policy without pushes.
inline void predict(const PlanarQuadrotor& model, Plan& plan) {
  const Trajectory tr = simulate(model, plan.policy, plan.problem.z0, plan.problem.z_des, DisturbanceSpec{});
  plan.z = tr.z;
  plan.u = tr.u;
  plan.solver.cost = plan.problem.cost(plan.z, plan.u);
}

// An iLQR solution as a plan: z_ref, u_ref = the planned trajectory, K = the gains, the thrust box.
inline void adopt(Plan& plan, const Solution& sol) {
  const int N = static_cast<int>(sol.u.size());
  plan.policy.z_ref.assign(sol.z.begin(), sol.z.begin() + N);
  plan.policy.u_ref.assign(sol.u.begin(), sol.u.end());
  plan.policy.K.assign(sol.K.begin(), sol.K.end());
  plan.policy.u_min = plan.problem.u_min;
  plan.policy.u_max = plan.problem.u_max;
  plan.policy.stationary = false;
  plan.z.assign(sol.z.begin(), sol.z.end());
  plan.u.assign(sol.u.begin(), sol.u.end());
  plan.solver.status = sol.status;
  plan.solver.iterations = sol.iterations;
  plan.solver.cost = sol.cost;
  plan.solver.log.assign(sol.log.begin(), sol.log.end());
}

inline std::vector<Vec2> initial_controls(const Spec& spec, const Problem& p, std::span<const Vec2> warm) {
  const int N = p.horizon();
  if (static_cast<int>(warm.size()) == N) return {warm.begin(), warm.end()};
  const Vec2 u0 = spec.controller.initial_controls == InitialControls::hover ? p.u_ref : Vec2::Zero();
  return std::vector<Vec2>(N, u0);
}

// iLQR from warm_u when given, else from the spec's initial controls. A warm start from another
// plan (a live re-solve) can lead into a poor local minimum: controls of an unlimited plan clamped
// to newly added thrust limits gave the flip "converged" plans 40× the optimal cost that end
// metres off. So a warm solve is also run from the initial controls, and the cheaper one is kept.
inline Solution solve_ilqr(const PlanarQuadrotor& model, const Spec& spec, const Problem& p,
                           const IterationCallback& callback, std::span<const Vec2> warm_u) {
  IlqrSettings settings;
  settings.max_iterations = spec.controller.max_iterations;
  settings.tolerance = spec.controller.tolerance;
  IlqrSolver solver(model, settings);
  Solution best = solver.solve(p, initial_controls(spec, p, warm_u), callback);
  if (warm_u.empty() || best.status == SolveStatus::cancelled) return best;
  const Solution& cold = solver.solve(p, initial_controls(spec, p, {}), callback);
  if (cold.status == SolveStatus::cancelled || !(cold.cost < best.cost)) return best;
  return cold;
}

}  // namespace detail

// warm_u (size N − start) warm-starts iLQR; otherwise the spec's initial_controls are used.
// MPC plans the single window start..mpc_window_end(start) with the full controller.max_iterations
// (warm_u's first end − start controls warm-start it); MpcPlanner re-solves the later windows.
inline Plan make_plan(const Spec& spec, const Vec6& z_start, int start = 0, const IterationCallback& callback = {},
                      std::span<const Vec2> warm_u = {}) {
  const auto t0 = std::chrono::steady_clock::now();
  const PlanarQuadrotor model(spec.model);
  Plan plan;
  plan.start_step = start;
  const bool mpc = spec.controller.type == ControllerType::mpc;
  const int end = mpc ? mpc_window_end(spec, start) : spec.horizon;
  plan.problem = make_problem(spec, z_start, start, end);
  if (mpc) {
    plan.problem.P_terminal = mpc_terminal_P(spec, end);
    if (warm_u.size() > static_cast<std::size_t>(end - start)) warm_u = warm_u.first(end - start);
  }
  const Problem& p = plan.problem;
  const int N = p.horizon();
  switch (spec.controller.type) {
    case ControllerType::lqr: {
      plan.lqr = hover_lqr(spec.model, spec.controller.Q, spec.controller.R);
      const std::vector<Mat26> K(N, plan.lqr->K);
      plan.policy = detail::reference_policy(p, K, {});
      plan.solver.status = lqr_status(*plan.lqr);
      plan.solver.iterations = plan.lqr->iterations;
      detail::predict(model, plan);
      break;
    }
    case ControllerType::tvlqr: {
      const TvlqrSolution sol = tvlqr(model, p);
      plan.policy = detail::reference_policy(p, sol.K, sol.k);
      plan.solver.status = sol.ok ? SolveStatus::converged : SolveStatus::diverged;
      plan.solver.iterations = 1;
      detail::predict(model, plan);
      break;
    }
    case ControllerType::ilqr:
    case ControllerType::mpc: {
      detail::adopt(plan, detail::solve_ilqr(model, spec, p, callback, warm_u));
      break;
    }
  }
  plan.solver.solve_ms = detail::ms_since(t0);
  return plan;
}

}  // namespace quadlab
