// Model: analytic Jacobians against central finite differences, hover and rest conditions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "quadlab/model.hpp"

namespace {

using namespace quadlab;

struct FiniteDifference {
  Mat6 A;
  Mat62 B;
};

// Central differences of the discrete step; h ≈ eps^(1/3) balances truncation and round-off.
FiniteDifference finite_difference(const PlanarQuadrotor& m, const Vec6& z, const Vec2& u) {
  const double h = 6e-6;
  FiniteDifference fd;
  for (int j = 0; j < 6; ++j) {
    Vec6 e = Vec6::Zero();
    e[j] = h;
    fd.A.col(j) = (m.step(z + e, u) - m.step(z - e, u)) / (2 * h);
  }
  for (int j = 0; j < 2; ++j) {
    Vec2 e = Vec2::Zero();
    e[j] = h;
    fd.B.col(j) = (m.step(z, u + e) - m.step(z, u - e)) / (2 * h);
  }
  return fd;
}

class JacobianTest : public ::testing::TestWithParam<Integrator> {};

TEST_P(JacobianTest, MatchesCentralFiniteDifferencesAtRandomPoints) {
  ModelParams p;
  p.integrator = GetParam();
  p.dt = 0.05;  // a coarse step makes the RK4 chain rule matter
  const PlanarQuadrotor m(p);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> state(-3.0, 3.0), thrust(0.0, 10.0);
  for (int trial = 0; trial < 200; ++trial) {
    Vec6 z;
    for (int i = 0; i < 6; ++i) z[i] = state(rng);
    const Vec2 u(thrust(rng), thrust(rng));
    const Jacobians J = m.linearize(z, u);
    const FiniteDifference fd = finite_difference(m, z, u);
    EXPECT_LT((J.A - fd.A).cwiseAbs().maxCoeff(), 1e-8) << "trial " << trial;
    EXPECT_LT((J.B - fd.B).cwiseAbs().maxCoeff(), 1e-8) << "trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(BothIntegrators, JacobianTest, ::testing::Values(Integrator::euler, Integrator::rk4));

TEST(Model, EulerStepIsTheStudysEquations) {
  const PlanarQuadrotor m;
  Vec6 z;
  z << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6;
  const Vec2 u(2.0, 1.0);
  const double dt = 0.01, T = 3.0;
  Vec6 expected;
  expected << 0.1 + dt * 0.2, 0.2 + dt * (-T * std::sin(0.5) / 0.6), 0.3 + dt * 0.4,
      0.4 + dt * (T * std::cos(0.5) / 0.6 - 9.81), 0.5 + dt * 0.6, 0.6 + dt * (0.2 * (2.0 - 1.0) / 0.15);
  EXPECT_LT((m.step(z, u) - expected).cwiseAbs().maxCoeff(), 1e-15);
}

// The iLQR fast path's step and structured Jacobians are the same numbers as step() and linearize().
TEST(Model, EulerFastPathIsBitIdenticalToStepAndLinearize) {
  const PlanarQuadrotor m;
  Vec6 z;
  z << 0.3, -1.2, 2.0, 0.7, 2.5, -0.4;
  const Vec2 u(3.1, 1.7);
  const SinCos sc = sincos_theta(z);
  EXPECT_EQ(m.euler_step(z, u, sc), m.step(z, u));
  const Jacobians dense = m.euler_jacobians(u, sc).dense(), J = m.linearize(z, u);
  EXPECT_EQ(dense.A, J.A);
  EXPECT_EQ(dense.B, J.B);
}

TEST(Model, LargerU1TurnsCounterClockwise) {
  const PlanarQuadrotor m;
  EXPECT_GT(m.f(Vec6::Zero(), Vec2(3.0, 2.0))[kOmega], 0.0);
}

TEST(Model, HoverIsMgOverTwoAndAnEquilibrium) {
  const PlanarQuadrotor m;
  EXPECT_DOUBLE_EQ(m.hover()[0], 0.6 * 9.81 / 2);
  EXPECT_LT(m.f(Vec6::Zero(), m.hover()).cwiseAbs().maxCoeff(), 1e-15);
}

// Exactly, for any mass and gravity: the vertical acceleration is (u1 + u2 − mg)/m, and hover
// thrust 2 · (mg/2) is mg to the bit. Dividing first, (u1 + u2)/m − g, left up to an ulp of g
// (m = 0.7 on the Moon: fl(fl(mg)/m) ≠ g), so a vehicle at rest drifted.
TEST(Model, HoverIsAnExactEquilibriumForAnyMassAndGravity) {
  for (const double mass : {0.1, 0.2, 0.6, 0.7, 0.8, 2.7})
    for (const double gravity : {9.81, 9.80665, 3.71, 1.62}) {
      ModelParams params;
      params.mass = mass;
      params.gravity = gravity;
      for (const Integrator integrator : {Integrator::euler, Integrator::rk4}) {
        params.integrator = integrator;
        const PlanarQuadrotor m(params);
        EXPECT_EQ(m.f(Vec6::Zero(), m.hover()), Vec6::Zero()) << "m " << mass << ", g " << gravity;
        EXPECT_EQ(m.step(Vec6::Zero(), m.hover()), Vec6::Zero()) << "m " << mass << ", g " << gravity;
      }
    }
}

TEST(Model, RestsAtThetaZeroButNotAtHalfPi) {
  const PlanarQuadrotor m;
  const auto level = m.equilibrium(0.0);
  ASSERT_TRUE(level.has_value());
  EXPECT_NEAR((*level)[0], 2.943, 1e-12);
  EXPECT_TRUE(m.equilibrium(2 * std::numbers::pi).has_value());
  EXPECT_FALSE(m.equilibrium(std::numbers::pi / 2).has_value());
  EXPECT_FALSE(m.equilibrium(std::numbers::pi).has_value());  // upside down: thrust points down
}

// RK4 is fourth order: halving dt cuts its one-second error ~16×; Euler's only ~2×.
TEST(Model, IntegratorsConvergeAtTheirOrder) {
  Vec6 z0;
  z0 << 0, 1, 0, 0, 0.3, 0.5;
  const Vec2 u(3.2, 2.9);
  const auto fly = [&](Integrator integ, double dt) {
    ModelParams p;
    p.integrator = integ;
    p.dt = dt;
    const PlanarQuadrotor m(p);
    Vec6 z = z0;
    for (int i = 0; i < static_cast<int>(std::lround(1.0 / dt)); ++i) z = m.step(z, u);
    return z;
  };
  const Vec6 truth = fly(Integrator::rk4, 1e-4);
  const double rk_ratio = (fly(Integrator::rk4, 0.02) - truth).norm() / (fly(Integrator::rk4, 0.01) - truth).norm();
  const double eu_ratio =
      (fly(Integrator::euler, 0.02) - truth).norm() / (fly(Integrator::euler, 0.01) - truth).norm();
  EXPECT_NEAR(rk_ratio, 16.0, 2.0);
  EXPECT_NEAR(eu_ratio, 2.0, 0.3);
}

}  // namespace
