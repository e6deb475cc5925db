#pragma once
// iLQR (Li & Todorov 2004) with Levenberg–Marquardt regularisation of Quu and, when the problem
// has thrust limits, the box-constrained backward pass of control-limited DDP (Tassa, Mansard &
// Todorov 2014). One iteration: linearize → the backward Riccati sweep of riccati.hpp → line search.
// The stages are named as in Crocoddyl's SolverDDP.
#include <chrono>
#include <cmath>
#include <functional>
#include <span>
#include <vector>

#include "quadlab/problem.hpp"
#include "quadlab/riccati.hpp"
#include "quadlab/solve_status.hpp"
#include "quadlab/types.hpp"

namespace quadlab {

struct IlqrSettings {
  int max_iterations = 100;   // iteration cap
  double tolerance = 1e-6;    // stop when the relative cost decrease falls below this
  int max_line_search = 10;   // α = 1, ½, …, 2^−(max_line_search−1)
  double mu_min = 1e-2;       // smallest non-zero regularisation (robust on the study's tasks)
  double mu_max = 1e10;       // past this the line search has failed for good
  double mu_factor = 1.6;     // Tassa's Δ₀: growth of the regularisation step
  double state_limit = kStateLimit;  // a rollout leaving |z| < state_limit has diverged
};

// One line of the per-iteration log; iteration 0 is the initial guess.
struct IterationInfo {
  int iteration = 0;
  double cost = 0.0;
  double alpha = 0.0;           // accepted step (0 for the initial guess)
  double regularization = 0.0;  // μ used in the backward pass
  double ms = 0.0;              // wall time since the solve started
  double expected_decrease = 0.0;  // the quadratic model's predicted J decrease at alpha (0 for iteration 0)
};

// Called after the initial rollout and after every iteration; return false to cancel the solve.
using IterationCallback = std::function<bool(const IterationInfo&)>;

struct Solution {
  std::vector<Vec6> z;   // N + 1
  std::vector<Vec2> u;   // N
  std::vector<Mat26> K;  // N feedback gains: u = u_n + K_n (z − z_n)
  std::vector<Vec2> k;   // N feedforward steps of the last backward pass
  double cost = INFINITY;
  SolveStatus status = SolveStatus::max_iterations;
  int iterations = 0;
  std::vector<IterationInfo> log;
  double solve_ms = 0.0;
};

// Stage n of problem p about the trajectory point (z, u), as the Euler quadrotor's closed-form LQ
// stage: sc is (sin θ, cos θ) at z and R = diag(p.r), both computed once by the caller. Inlined
// into the sweep's stage provider, as the sweep needs for its speed and its digits.
template <class Dynamics>
[[gnu::always_inline]] inline EulerLqStage euler_lq_stage(const Dynamics& model, const Problem& p, int n, const Vec6& z,
                                                          const Vec2& u, const SinCos& sc, const Mat2& R, bool boxed) {
  const Vec2 open = Vec2::Constant(INFINITY);
  return EulerLqStage{.AB = model.euler_jacobians(u, sc),
                      .q = p.q[n],
                      .lz = p.q[n].cwiseProduct(z - p.z_des[n]),
                      .R = R,
                      .lu = p.r.cwiseProduct(u - p.u_ref),
                      .du_min = boxed ? Vec2(p.u_min - u) : Vec2(-open),
                      .du_max = boxed ? Vec2(p.u_max - u) : open};
}

// Dynamics is any type with `Vec6 step(z, u)` and `Jacobians linearize(z, u)` (PlanarQuadrotor,
// or a linear model in the tests). A PlanarQuadrotor with the Euler integrator takes the
// structured path: the rollout keeps sinθ, cosθ of every stage and the backward pass builds A, B
// from them in closed form (EulerLqStage), so there is no separate linearisation pass.
template <class Dynamics>
class IlqrSolver {
  static constexpr bool kHasEulerPath = requires(const Dynamics& d, const Vec6& z, const Vec2& u, SinCos sc) {
    d.is_euler();
    d.euler_step(z, u, sc);
    d.euler_jacobians(u, sc);
  };

 public:
  explicit IlqrSolver(Dynamics dynamics, IlqrSettings settings = {})
      : dynamics_(std::move(dynamics)), settings_(settings) {
    if constexpr (kHasEulerPath) euler_ = dynamics_.is_euler();
  }

  const IlqrSettings& settings() const { return settings_; }
  // The iteration cap of later solves (MPC: a full first solve, then short warm re-solves).
  void set_max_iterations(int max_iterations) { settings_.max_iterations = max_iterations; }

  // Sizes the workspace for horizon N. solve() does it too; a caller that keeps one solver (a
  // live session re-planning) calls it once, and then no solve of horizon ≤ N allocates.
  void reserve(int N) {
    sol_.z.reserve(N + 1);
    sol_.u.reserve(N);
    sol_.K.reserve(N);
    sol_.k.reserve(N);
    sol_.log.reserve(settings_.max_iterations + 2);
    z_new_.reserve(N + 1);
    u_new_.reserve(N);
    sc_.reserve(N);
    sc_new_.reserve(N);
    if (!euler_) stages_.reserve(N);
  }

  // Solves `problem` starting from the controls u_init (size N). The iterations do not allocate.
  const Solution& solve(const Problem& problem, std::span<const Vec2> u_init, const IterationCallback& callback = {}) {
    const auto started = std::chrono::steady_clock::now();
    const auto elapsed_ms = [&] {
      return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
    };
    start(problem);
    for (int n = 0; n < N_; ++n) sol_.u[n] = clamp(u_init[n]);

    sol_.cost = rollout();
    if (!std::isfinite(sol_.cost)) return finish(SolveStatus::diverged, elapsed_ms());
    if (!report({0, sol_.cost, 0.0, 0.0, elapsed_ms()}, callback)) return finish(SolveStatus::cancelled, elapsed_ms());

    while (sol_.iterations < settings_.max_iterations) {
      ++sol_.iterations;
      if (!linearized_) linearize();  // after a failed line search the trajectory is unchanged
      SweepResult sweep = backwardPass();
      while (!sweep.ok) {  // Quu + μI not PD: raise μ and sweep again
        if (!increaseRegularization()) return finish(SolveStatus::line_search_failed, elapsed_ms());
        sweep = backwardPass();
      }
      // Nothing left to gain: the predicted decrease is already below the tolerance.
      const double expected = -(sweep.dV_linear + sweep.dV_quadratic);
      if (expected <= settings_.tolerance * std::abs(sol_.cost)) {
        report({sol_.iterations, sol_.cost, 0.0, mu_, elapsed_ms()}, callback);
        return finish(SolveStatus::converged, elapsed_ms());
      }
      double alpha = 1.0;
      double cost_new = INFINITY;
      for (int i = 0; i < settings_.max_line_search; ++i, alpha *= 0.5) {
        cost_new = forwardPass(alpha, sol_.cost);
        if (cost_new < sol_.cost) break;
      }
      if (!(cost_new < sol_.cost)) {
        if (!increaseRegularization()) return finish(SolveStatus::line_search_failed, elapsed_ms());
        continue;
      }
      const double relative_decrease = (sol_.cost - cost_new) / std::max(std::abs(sol_.cost), 1e-300);
      accept(cost_new);
      // A step the line search had to cut means the quadratic model over-reached: damp the next
      // one (raise μ). A full step relaxes μ. This roughly halves the iterations of the boxed flip.
      if (alpha < 1.0) {
        increaseRegularization();
      } else {
        decreaseRegularization();
      }
      const double predicted = -alpha * (sweep.dV_linear + alpha * sweep.dV_quadratic);
      if (!report({sol_.iterations, sol_.cost, alpha, mu_, elapsed_ms(), predicted}, callback))
        return finish(SolveStatus::cancelled, elapsed_ms());
      if (stoppingCriteria(relative_decrease)) return finish(SolveStatus::converged, elapsed_ms());
    }
    return finish(SolveStatus::max_iterations, elapsed_ms());
  }

 private:
  void start(const Problem& problem) {
    problem_ = &problem;
    N_ = problem.horizon();
    reserve(N_);
    sol_.z.resize(N_ + 1);
    sol_.u.resize(N_);
    sol_.K.assign(N_, Mat26::Zero());
    sol_.k.assign(N_, Vec2::Zero());
    z_new_.resize(N_ + 1);
    u_new_.resize(N_);
    sc_.resize(N_);
    sc_new_.resize(N_);
    if (!euler_) stages_.resize(N_);
    // Stage costs are ½ weighted squares, never negative, when the weights are not: then a
    // rollout whose running cost already reaches the incumbent's can stop early.
    limited_ = problem.limited();
    costs_nonnegative_ = (problem.r.array() >= 0.0).all();
    for (const Vec6& q : problem.q) costs_nonnegative_ = costs_nonnegative_ && (q.array() >= 0.0).all();
    mu_ = 0.0;
    delta_ = 1.0;
    linearized_ = false;
    sol_.status = SolveStatus::max_iterations;
    sol_.iterations = 0;
    sol_.log.clear();
  }

  Vec2 clamp(const Vec2& u) const { return u.cwiseMax(problem_->u_min).cwiseMin(problem_->u_max); }

  // z_next = F(z, u); returns the stage cost of (z, u). The Euler path keeps sinθ, cosθ in sc.
  double advance(int n, const Vec6& z, const Vec2& u, Vec6& z_next, SinCos& sc) const {
    if constexpr (kHasEulerPath) {
      if (euler_) {
        sc = sincos_theta(z);
        z_next = dynamics_.euler_step(z, u, sc);
        return problem_->stage_cost(n, z, u);
      }
    }
    z_next = dynamics_.step(z, u);
    return problem_->stage_cost(n, z, u);
  }

  bool sane(const Vec6& z) const { return z.cwiseAbs().maxCoeff() < settings_.state_limit; }

  // Simulates sol_.u from z0 into sol_.z and returns J, or +∞ if the state leaves the sane range.
  double rollout() {
    sol_.z[0] = problem_->z0;
    double J = 0.0;
    for (int n = 0; n < N_; ++n) {
      J += advance(n, sol_.z[n], sol_.u[n], sol_.z[n + 1], sc_[n]);
      if (!sane(sol_.z[n + 1])) return INFINITY;
    }
    J += problem_->terminal_cost(sol_.z[N_]);
    return std::isfinite(J) ? J : INFINITY;
  }

  // u = u_n + α k_n + K_n (z − z_n), clamped to the box; returns the new cost, or +∞ once the
  // running cost reaches J_reject (the step would be refused anyway). The step's state and control
  // are locals, stored to the trajectory but not read back, so they stay in registers on the chain.
  double forwardPass(double alpha, double J_reject) {
    if (!costs_nonnegative_) J_reject = INFINITY;
    Vec6 z = problem_->z0;
    z_new_[0] = z;
    double J = 0.0;
    for (int n = 0; n < N_; ++n) {
      Vec2 u = sol_.u[n] + alpha * sol_.k[n] + feedback(sol_.K[n], z - sol_.z[n]);
      if (limited_) u = clamp(u);
      u_new_[n] = u;
      Vec6 z_next;
      J += advance(n, z, u, z_next, sc_new_[n]);
      z_new_[n + 1] = z_next;
      if (!sane(z_next) || !(J < J_reject)) return INFINITY;
      z = z_next;
    }
    J += problem_->terminal_cost(z);
    return std::isfinite(J) ? J : INFINITY;
  }

  // K δz summed as a tree rather than column after column: it sits on the rollout's serial chain
  // z_n → u_n → z_{n+1}, whose latency (not its flops) bounds the forward pass.
  static Vec2 feedback(const Mat26& K, const Vec6& dz) {
    return (K.col(0) * dz[0] + K.col(1) * dz[1]) + (K.col(2) * dz[2] + K.col(3) * dz[3]) +
           (K.col(4) * dz[4] + K.col(5) * dz[5]);
  }

  void accept(double cost_new) {
    sol_.z.swap(z_new_);
    sol_.u.swap(u_new_);
    sc_.swap(sc_new_);
    sol_.cost = cost_new;
    linearized_ = false;
  }

  // The stage's cost derivatives along the current trajectory (the dynamics come separately).
  template <class Stage>
  void cost_terms(int n, Stage& s) const {
    const Problem& p = *problem_;
    s.q = p.q[n];
    s.lz = p.q[n].cwiseProduct(sol_.z[n] - p.z_des[n]);
    s.R = p.r.asDiagonal();
    s.lu = p.r.cwiseProduct(sol_.u[n] - p.u_ref);
    if (p.limited()) {
      s.du_min = p.u_min - sol_.u[n];
      s.du_max = p.u_max - sol_.u[n];
    }
  }

  // Dense path only: Jacobians and cost derivatives of every stage into stages_.
  void linearize() {
    linearized_ = true;
    if (euler_) return;  // the Euler path builds its stages inside the backward pass
    for (int n = 0; n < N_; ++n) {
      LqStage& s = stages_[n];
      const Jacobians J = dynamics_.linearize(sol_.z[n], sol_.u[n]);
      s.A = J.A;
      s.B = J.B;
      cost_terms(n, s);
    }
  }

  // The one sweep of riccati.hpp. On the Euler path its stages are formed as it reaches them,
  // A, B from the rollout's sinθ, cosθ (no stage array); otherwise from stages_.
  SweepResult backwardPass() {
    const Problem& p = *problem_;
    Value V_N;
    V_N.Vxx = p.terminal_hessian();
    V_N.Vx = p.terminal_gradient(sol_.z[N_]);
    if constexpr (kHasEulerPath) {
      if (euler_) {
        // R once a sweep: cost_terms per stage made the flip 15% slower.
        const Mat2 R = p.r.asDiagonal();
        const auto stage_at = [&](int n) { return euler_lq_stage(dynamics_, p, n, sol_.z[n], sol_.u[n], sc_[n], R, limited_); };
        return riccati_sweep(N_, stage_at, V_N, mu_, limited_, sol_.K, sol_.k);
      }
    }
    return riccati_sweep(stages_, V_N, mu_, limited_, sol_.K, sol_.k);
  }

  // Tassa's schedule: μ grows (and shrinks) geometrically with an accelerating factor δ.
  bool increaseRegularization() {
    delta_ = std::max(settings_.mu_factor, delta_ * settings_.mu_factor);
    mu_ = std::max(settings_.mu_min, mu_ * delta_);
    return mu_ <= settings_.mu_max;
  }
  void decreaseRegularization() {
    delta_ = std::min(1.0 / settings_.mu_factor, delta_ / settings_.mu_factor);
    mu_ *= delta_;
    if (mu_ < settings_.mu_min) mu_ = 0.0;
  }

  bool stoppingCriteria(double relative_decrease) const { return relative_decrease < settings_.tolerance; }

  bool report(const IterationInfo& info, const IterationCallback& callback) {
    sol_.log.push_back(info);
    return !callback || callback(info);
  }

  const Solution& finish(SolveStatus status, double ms) {
    sol_.status = status;
    sol_.solve_ms = ms;
    return sol_;
  }

  Dynamics dynamics_;
  IlqrSettings settings_;
  bool euler_ = false;  // the structured path (see the class comment)
  const Problem* problem_ = nullptr;
  int N_ = 0;
  double mu_ = 0.0;
  double delta_ = 1.0;
  bool linearized_ = false;  // stages_ (dense path) describe the current trajectory
  bool costs_nonnegative_ = true;
  bool limited_ = false;  // the problem has a thrust box: the forward pass clamps, the sweep is boxed
  std::vector<LqStage> stages_;  // dense path only
  std::vector<Vec6> z_new_;
  std::vector<Vec2> u_new_;
  std::vector<SinCos> sc_, sc_new_;  // sinθ, cosθ along sol_.z and z_new_
  Solution sol_;
};

}  // namespace quadlab
