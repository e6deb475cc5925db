#pragma once
// The closed loop on the nonlinear model, with the study's random pushes, and its metrics.
#include <algorithm>
#include <cmath>
#include <random>
#include <span>
#include <vector>

#include "quadlab/model.hpp"
#include "quadlab/policy.hpp"
#include "quadlab/problem.hpp"
#include "quadlab/spec.hpp"

namespace quadlab {

// ERRATA: after step i with i % period == 0, add independent U(−m, m) to vx, vy and ω.
// The same seed gives the same pushes.
class Pushes {
 public:
  explicit Pushes(const DisturbanceSpec& d) : d_(d), rng_(d.seed), draw_(-d.magnitude, d.magnitude) {}

  bool due(int i) const { return d_.enabled && d_.period_steps > 0 && i % d_.period_steps == 0; }

  // The next push: Δ(vx, vy, ω), drawn in that order.
  Eigen::Vector3d next() {
    Eigen::Vector3d d;
    for (int k = 0; k < 3; ++k) d[k] = draw_(rng_);
    return d;
  }

  void apply(Vec6& z) {
    const Eigen::Vector3d d = next();
    z[kVx] += d[0];
    z[kVy] += d[1];
    z[kOmega] += d[2];
  }

 private:
  DisturbanceSpec d_;
  std::mt19937_64 rng_;
  std::uniform_real_distribution<double> draw_;
};

struct Trajectory {
  std::vector<double> t;      // N + 1, s
  std::vector<Vec6> z;        // N + 1
  std::vector<Vec2> u;        // N
  std::vector<Vec6> z_des;    // N + 1
};

struct Metrics {
  double cost = 0.0;                // J of the executed trajectory
  double max_position_error = 0.0;  // m, max over n of ‖(x, y) − (x, y)_des‖
  double rms_position_error = 0.0;  // m
  Vec6 final_state = Vec6::Zero();
  double u_min_seen = 0.0;          // N, over both rotors
  double u_max_seen = 0.0;
  int saturated_steps = 0;          // steps with a rotor at a thrust limit
};

// One step of the closed loop at step n, in place on z: u_n = policy(i, z_n) (saturated),
// z_{n+1} = F(z_n, u_n), then the pushes due after step n. i is step n's stage in the policy.
// Whole runs (simulate) and live sessions both fly through this.
inline Vec2 closed_loop_step(const PlanarQuadrotor& model, const Policy& policy, int i, int n, Vec6& z, Pushes& pushes) {
  const Vec2 u = policy.control(i, z);
  z = model.step(z, u);
  if (pushes.due(n)) pushes.apply(z);
  return u;
}

// Flies `policy` for policy.size() steps from z0. z_des (size N + 1) is recorded for the output.
inline Trajectory simulate(const PlanarQuadrotor& model, const Policy& policy, const Vec6& z0,
                           std::span<const Vec6> z_des, const DisturbanceSpec& disturbance, double t0 = 0.0) {
  const int N = policy.size();
  Trajectory tr;
  tr.t.resize(N + 1);
  tr.z.resize(N + 1);
  tr.u.resize(N);
  tr.z_des.assign(z_des.begin(), z_des.begin() + N + 1);
  Pushes pushes(disturbance);
  const double dt = model.params().dt;
  tr.z[0] = z0;
  for (int i = 0; i < N; ++i) {
    tr.t[i] = t0 + i * dt;
    tr.z[i + 1] = tr.z[i];
    tr.u[i] = closed_loop_step(model, policy, i, i, tr.z[i + 1], pushes);
  }
  tr.t[N] = t0 + N * dt;
  return tr;
}

// ‖(x, y) − (x, y)_des‖²: the metrics keep squares and take one root at the end (sqrt is monotone
// and correctly rounded, so √max e² = max √e²), which keeps a sweep's per-step work small.
inline double position_error_sq(const Vec6& z, const Vec6& z_des) {
  const double dx = z[kX] - z_des[kX], dy = z[kY] - z_des[kY];
  return dx * dx + dy * dy;
}

inline Metrics evaluate(const Trajectory& tr, const Problem& problem) {
  Metrics m;
  m.cost = problem.cost(tr.z, tr.u);
  double sum_sq = 0.0, max_sq = 0.0;
  for (std::size_t n = 0; n < tr.z.size(); ++n) {
    const double e2 = position_error_sq(tr.z[n], tr.z_des[n]);
    max_sq = std::max(max_sq, e2);
    sum_sq += e2;
  }
  m.max_position_error = std::sqrt(max_sq);
  m.rms_position_error = std::sqrt(sum_sq / static_cast<double>(tr.z.size()));
  m.final_state = tr.z.back();
  m.u_min_seen = INFINITY;
  m.u_max_seen = -INFINITY;
  constexpr double kAtLimit = 1e-9;
  for (const Vec2& u : tr.u) {
    m.u_min_seen = std::min(m.u_min_seen, u.minCoeff());
    m.u_max_seen = std::max(m.u_max_seen, u.maxCoeff());
    const bool saturated = ((u - problem.u_min).array() <= kAtLimit).any() || ((problem.u_max - u).array() <= kAtLimit).any();
    m.saturated_steps += saturated ? 1 : 0;
  }
  if (tr.u.empty()) m.u_min_seen = m.u_max_seen = 0.0;
  return m;
}

}  // namespace quadlab
