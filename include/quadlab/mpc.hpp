#pragma once
// Receding-horizon iLQR (controller "mpc"): each re-solve optimises the window of steps
// n..mpc_window_end(n) from the measured (or predicted) state z_n, warm-started from the previous
// window's controls shifted to start at n. Stage costs follow the spec's reference and weight
// schedule at absolute steps; a window that ends before N closes with the infinite-horizon LQR
// value ½ z̄ᵀ P z̄ (plan.hpp, mpc_terminal_P), one that reaches N with the problem's own q[N], so
// a shrinking horizon (mpc.horizon = 0) re-solves exactly the plain iLQR problem's tail.
// Whole runs fly the loop in mpc_run.hpp; a live session calls solve() on its re-planner thread.
#include <algorithm>
#include <chrono>
#include <vector>

#include "quadlab/ilqr.hpp"
#include "quadlab/plan.hpp"
#include "quadlab/spec.hpp"

namespace quadlab {

// One iLQR workspace and the last window's solution. Not thread-safe: one thread at a time
// (any thread); no shared state with other planners. After the first solve of the largest
// window, solves do not allocate (the workspace, the plan and the warm start are reserved once).
class MpcPlanner {
 public:
  explicit MpcPlanner(const Spec& spec)
      : spec_(spec), solver_(PlanarQuadrotor(spec.model), settings(spec)) {
    const int L = max_window();
    solver_.reserve(L);
    u_warm_.reserve(L);
    Plan& p = plan_;
    p.problem.z_des.reserve(L + 1);
    p.problem.q.reserve(L + 1);
    p.policy.z_ref.reserve(L);
    p.policy.u_ref.reserve(L);
    p.policy.K.reserve(L);
    p.z.reserve(L + 1);
    p.u.reserve(L);
    p.solver.log.reserve(solver_.settings().max_iterations + 2);
  }

  // Solves the window from state z at absolute step n (0 ≤ n ≤ N; n = N gives an empty window).
  // The first solve after construction or reset() is a full one (controller.max_iterations, from
  // the spec's initial_controls); later ones take mpc.max_iterations from the previous solution
  // shifted to n (a step before the previous start takes its first control; steps past its end
  // repeat its last). The callback sees each iteration and may cancel. The returned plan has
  // start_step = n, the window's problem, its policy (z_ref, u_ref = the planned z, u; K = the
  // iLQR gains; the thrust box), z, u and the solver report; it stays valid until the next
  // solve() or reset().
  const Plan& solve(const Vec6& z, int n, const IterationCallback& callback = {}) {
    const auto t0 = std::chrono::steady_clock::now();
    n = std::clamp(n, 0, spec_.horizon);
    const int end = mpc_window_end(spec_, n);
    warm_start(n, end - n);
    make_problem_into(plan_.problem, spec_, z, n, end);
    if (end < spec_.horizon) plan_.problem.P_terminal = terminal_P(end);
    solver_.set_max_iterations(has_previous_ ? spec_.controller.mpc.max_iterations : spec_.controller.max_iterations);
    const Solution& sol = solver_.solve(plan_.problem, u_warm_, callback);
    plan_.start_step = n;
    detail::adopt(plan_, sol);
    has_previous_ = !plan_.u.empty();  // a diverged solve keeps its (clamped) warm start as sol.u
    plan_.solver.solve_ms = detail::ms_since(t0);
    return plan_;
  }

  // Forgets the previous solution: the next solve is a full one.
  void reset() { has_previous_ = false; }

  bool warm() const { return has_previous_; }
  const Spec& spec() const { return spec_; }
  const Plan& plan() const { return plan_; }

 private:
  static IlqrSettings settings(const Spec& spec) {
    IlqrSettings s;
    s.max_iterations = std::max(spec.controller.max_iterations, spec.controller.mpc.max_iterations);
    s.tolerance = spec.controller.tolerance;
    return s;
  }

  int max_window() const { return mpc_window_end(spec_, 0); }

  // u_warm_ over the L steps n..n+L−1: the previous plan's controls at the same absolute steps.
  void warm_start(int n, int L) {
    u_warm_.resize(L);
    if (!has_previous_) {
      const Vec2 u0 = spec_.controller.initial_controls == InitialControls::hover ? PlanarQuadrotor(spec_.model).hover()
                                                                                   : Vec2::Zero();
      std::fill(u_warm_.begin(), u_warm_.end(), u0);
      return;
    }
    const std::vector<Vec2>& prev = plan_.u;
    const int last = static_cast<int>(prev.size()) - 1;
    for (int i = 0; i < L; ++i) u_warm_[i] = prev[std::clamp(n + i - plan_.start_step, 0, last)];
  }

  // The DARE terminal for weight_at(end), solved again only when that weight changes.
  std::optional<Mat6> terminal_P(int end) {
    const Vec6 q = weight_at(spec_, end);
    if (!P_valid_ || q != P_q_) {
      P_ = mpc_terminal_P(spec_, end);
      P_q_ = q;
      P_valid_ = true;
    }
    return P_;
  }

  Spec spec_;
  IlqrSolver<PlanarQuadrotor> solver_;
  Plan plan_;
  std::vector<Vec2> u_warm_;
  bool has_previous_ = false;
  bool P_valid_ = false;  // P_ answers P_q_ (R and the model are the spec's, fixed)
  Vec6 P_q_ = Vec6::Zero();
  std::optional<Mat6> P_;
};

}  // namespace quadlab
