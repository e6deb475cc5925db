#pragma once
// iLQR (Li & Todorov 2004) with Levenberg–Marquardt regularisation of Quu and, when the problem
// has thrust limits, the box-constrained backward pass of control-limited DDP (Tassa, Mansard &
// Todorov 2014). One iteration: linearize → the TV-LQR sweep of riccati.hpp → line search.
// The stages are named as in Crocoddyl's SolverDDP.
#include <chrono>
#include <cmath>
#include <functional>
#include <span>
#include <vector>

#include "quadlab/problem.hpp"
#include "quadlab/riccati.hpp"

namespace quadlab {

enum class SolveStatus { converged, max_iterations, line_search_failed, diverged, cancelled };

inline const char* to_string(SolveStatus s) {
  switch (s) {
    case SolveStatus::converged: return "converged";
    case SolveStatus::max_iterations: return "max_iterations";
    case SolveStatus::line_search_failed: return "line_search_failed";
    case SolveStatus::diverged: return "diverged";
    case SolveStatus::cancelled: return "cancelled";
  }
  return "unknown";
}

struct IlqrSettings {
  int max_iterations = 100;   // iteration cap
  double tolerance = 1e-6;    // stop when the relative cost decrease falls below this
  int max_line_search = 10;   // α = 1, ½, …, 2^−(max_line_search−1)
  double mu_min = 1e-2;       // smallest non-zero regularisation (robust on the study's tasks)
  double mu_max = 1e10;       // past this the line search has failed for good
  double mu_factor = 1.6;     // Tassa's Δ₀: growth of the regularisation step
  double state_limit = 1e6;   // a rollout leaving |z| < state_limit has diverged
};

// One line of the per-iteration log; iteration 0 is the initial guess.
struct IterationInfo {
  int iteration = 0;
  double cost = 0.0;
  double alpha = 0.0;           // accepted step (0 for the initial guess)
  double regularization = 0.0;  // μ used in the backward pass
  double ms = 0.0;              // wall time since the solve started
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

// Dynamics is any type with `Vec6 step(z, u)` and `Jacobians linearize(z, u)` (PlanarQuadrotor,
// or a linear model in the tests).
template <class Dynamics>
class IlqrSolver {
 public:
  explicit IlqrSolver(Dynamics dynamics, IlqrSettings settings = {})
      : dynamics_(std::move(dynamics)), settings_(settings) {}

  const IlqrSettings& settings() const { return settings_; }

  // Solves `problem` starting from the controls u_init (size N). Memory is sized once here; the
  // iterations do not allocate.
  const Solution& solve(const Problem& problem, std::span<const Vec2> u_init, const IterationCallback& callback = {}) {
    const auto started = std::chrono::steady_clock::now();
    const auto elapsed_ms = [&] {
      return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - started).count();
    };
    problem_ = &problem;
    resize(problem.horizon());
    mu_ = 0.0;
    delta_ = 1.0;
    sol_.status = SolveStatus::max_iterations;
    sol_.iterations = 0;
    sol_.log.clear();
    for (int n = 0; n < N_; ++n) sol_.u[n] = clamp(u_init[n]);

    sol_.cost = rollout(sol_.u, sol_.z);
    if (!std::isfinite(sol_.cost)) return finish(SolveStatus::diverged, elapsed_ms());
    if (!report({0, sol_.cost, 0.0, 0.0, elapsed_ms()}, callback)) return finish(SolveStatus::cancelled, elapsed_ms());

    while (sol_.iterations < settings_.max_iterations) {
      ++sol_.iterations;
      linearize();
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
        cost_new = forwardPass(alpha);
        if (cost_new < sol_.cost) break;
      }
      if (!(cost_new < sol_.cost)) {
        if (!increaseRegularization()) return finish(SolveStatus::line_search_failed, elapsed_ms());
        continue;
      }
      const double relative_decrease = (sol_.cost - cost_new) / std::max(std::abs(sol_.cost), 1e-300);
      sol_.z.swap(z_new_);
      sol_.u.swap(u_new_);
      sol_.cost = cost_new;
      // A step the line search had to cut means the quadratic model over-reached: damp the next
      // one (raise μ). A full step relaxes μ. This roughly halves the iterations of the boxed flip.
      if (alpha < 1.0) {
        increaseRegularization();
      } else {
        decreaseRegularization();
      }
      if (!report({sol_.iterations, sol_.cost, alpha, mu_, elapsed_ms()}, callback))
        return finish(SolveStatus::cancelled, elapsed_ms());
      if (stoppingCriteria(relative_decrease)) return finish(SolveStatus::converged, elapsed_ms());
    }
    return finish(SolveStatus::max_iterations, elapsed_ms());
  }

 private:
  void resize(int N) {
    N_ = N;
    sol_.z.resize(N + 1);
    sol_.u.resize(N);
    sol_.K.assign(N, Mat26::Zero());
    sol_.k.assign(N, Vec2::Zero());
    sol_.log.reserve(settings_.max_iterations + 2);
    z_new_.resize(N + 1);
    u_new_.resize(N);
    stages_.resize(N);
  }

  Vec2 clamp(const Vec2& u) const { return u.cwiseMax(problem_->u_min).cwiseMin(problem_->u_max); }

  // Simulates u from z0 into z and returns J, or +∞ if the state leaves the sane range.
  double rollout(std::span<const Vec2> u, std::span<Vec6> z) const {
    z[0] = problem_->z0;
    for (int n = 0; n < N_; ++n) {
      z[n + 1] = dynamics_.step(z[n], u[n]);
      if (!(z[n + 1].cwiseAbs().maxCoeff() < settings_.state_limit)) return INFINITY;
    }
    const double J = problem_->cost(z, u);
    return std::isfinite(J) ? J : INFINITY;
  }

  // Dynamics Jacobians and cost derivatives along the current trajectory.
  void linearize() {
    const Problem& p = *problem_;
    const bool limited = p.limited();
    for (int n = 0; n < N_; ++n) {
      LqStage& s = stages_[n];
      const Jacobians J = dynamics_.linearize(sol_.z[n], sol_.u[n]);
      s.A = J.A;
      s.B = J.B;
      s.q = p.q[n];
      s.lz = p.q[n].cwiseProduct(sol_.z[n] - p.z_des[n]);
      s.R = p.r.asDiagonal();
      s.lu = p.r.cwiseProduct(sol_.u[n] - p.u_ref);
      if (limited) {
        s.du_min = p.u_min - sol_.u[n];
        s.du_max = p.u_max - sol_.u[n];
      }
    }
  }

  SweepResult backwardPass() {
    const Problem& p = *problem_;
    Value V_N;
    V_N.Vxx = p.q[N_].asDiagonal();
    V_N.Vx = p.q[N_].cwiseProduct(sol_.z[N_] - p.z_des[N_]);
    return riccati_sweep(stages_, V_N, mu_, problem_->limited(), sol_.K, sol_.k);
  }

  // u = u_n + α k_n + K_n (z − z_n), clamped to the box; returns the new cost.
  double forwardPass(double alpha) {
    z_new_[0] = problem_->z0;
    for (int n = 0; n < N_; ++n) {
      u_new_[n] = clamp(sol_.u[n] + alpha * sol_.k[n] + sol_.K[n] * (z_new_[n] - sol_.z[n]));
      z_new_[n + 1] = dynamics_.step(z_new_[n], u_new_[n]);
      if (!(z_new_[n + 1].cwiseAbs().maxCoeff() < settings_.state_limit)) return INFINITY;
    }
    const double J = problem_->cost(z_new_, u_new_);
    return std::isfinite(J) ? J : INFINITY;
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
  const Problem* problem_ = nullptr;
  int N_ = 0;
  double mu_ = 0.0;
  double delta_ = 1.0;
  std::vector<LqStage> stages_;
  std::vector<Vec6> z_new_;
  std::vector<Vec2> u_new_;
  Solution sol_;
};

}  // namespace quadlab
