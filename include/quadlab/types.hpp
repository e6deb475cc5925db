#pragma once
// Fixed-size Eigen types for the planar quadrotor: state z ∈ R⁶, control u ∈ R².
#include <Eigen/Core>

namespace quadlab {

using Vec2 = Eigen::Matrix<double, 2, 1>;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat2 = Eigen::Matrix<double, 2, 2>;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat62 = Eigen::Matrix<double, 6, 2>;
using Mat26 = Eigen::Matrix<double, 2, 6>;

// Inverse of a symmetric 2×2 matrix if it is positive definite (a > 0, det > 0). Closed form:
// Eigen's LLT routes a 2×6 right-hand side through its general blocked triangular solver, which
// dominated the Riccati sweep.
inline bool spd_inverse(const Mat2& S, Mat2& S_inv) {
  const double a = S(0, 0), b = 0.5 * (S(0, 1) + S(1, 0)), d = S(1, 1);
  const double det = a * d - b * b;
  if (!(a > 0.0) || !(det > 0.0)) return false;
  const double inv_det = 1.0 / det;  // one division: it sits on the Riccati sweep's critical path
  S_inv << d * inv_det, -b * inv_det, -b * inv_det, a * inv_det;
  return true;
}

// State indices, z = (x, vx, y, vy, θ, ω).
inline constexpr int kX = 0, kVx = 1, kY = 2, kVy = 3, kTheta = 4, kOmega = 5;

// A state this large in any component (or non-finite) has left every sane range: iLQR calls such
// a rollout diverged, a live session stops there, and specs may not ask for one.
inline constexpr double kStateLimit = 1e6;
inline bool in_state_range(const Vec6& z) { return z.cwiseAbs().maxCoeff() < kStateLimit; }

}  // namespace quadlab
