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

// State indices, z = (x, vx, y, vy, θ, ω).
inline constexpr int kX = 0, kVx = 1, kY = 2, kVy = 3, kTheta = 4, kOmega = 5;

}  // namespace quadlab
