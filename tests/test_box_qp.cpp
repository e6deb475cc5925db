// The box QP against exhaustive enumeration of the active sets, which is exact in two dimensions.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <limits>
#include <random>

#include "quadlab/box_qp.hpp"

namespace {

using namespace quadlab;

double value(const Mat2& H, const Vec2& g, const Vec2& x) { return x.dot(g) + 0.5 * x.dot(H * x); }

// Each coordinate free, at lo or at hi: the best feasible stationary point of the 9 faces.
double brute_force_minimum(const Mat2& H, const Vec2& g, const Vec2& lo, const Vec2& hi) {
  double best = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      Vec2 x;
      if (a == 0 && b == 0) {
        x = -H.llt().solve(g);
      } else if (a == 0) {
        x[1] = b == 1 ? lo[1] : hi[1];
        x[0] = -(g[0] + H(0, 1) * x[1]) / H(0, 0);
      } else if (b == 0) {
        x[0] = a == 1 ? lo[0] : hi[0];
        x[1] = -(g[1] + H(1, 0) * x[0]) / H(1, 1);
      } else {
        x << (a == 1 ? lo[0] : hi[0]), (b == 1 ? lo[1] : hi[1]);
      }
      if ((x.array() < lo.array() - 1e-12).any() || (x.array() > hi.array() + 1e-12).any()) continue;
      best = std::min(best, value(H, g, x));
    }
  }
  return best;
}

TEST(BoxQp, MatchesExhaustiveActiveSetsOnRandomProblems) {
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 20000; ++trial) {
    Mat2 M;
    M << n(rng), n(rng), n(rng), n(rng);
    const Mat2 H = M * M.transpose() + 0.01 * Mat2::Identity();
    const Vec2 g(3 * n(rng), 3 * n(rng));
    const Vec2 lo(-std::abs(n(rng)), -std::abs(n(rng))), hi(std::abs(n(rng)), std::abs(n(rng)));
    const BoxQpResult r = box_qp(H, g, lo, hi, Vec2(n(rng), n(rng)));
    ASSERT_TRUE(r.ok);
    EXPECT_TRUE((r.x.array() >= lo.array()).all() && (r.x.array() <= hi.array()).all());
    const double best = brute_force_minimum(H, g, lo, hi);
    EXPECT_LE(value(H, g, r.x), best + 1e-7 * (1 + std::abs(best))) << "trial " << trial;
  }
}

// A positive definite H takes the closed form, which skips infinite bounds: thrust limits may be
// one-sided (only u_max, say).
TEST(BoxQp, OneSidedBoxesMatchExhaustiveActiveSets) {
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  const double inf = std::numeric_limits<double>::infinity();
  for (int trial = 0; trial < 5000; ++trial) {
    Mat2 M;
    M << n(rng), n(rng), n(rng), n(rng);
    const Mat2 H = M * M.transpose() + 0.01 * Mat2::Identity();
    const Vec2 g(3 * n(rng), 3 * n(rng));
    const bool upper_only = trial % 2 == 0;
    const Vec2 lo = upper_only ? Vec2::Constant(-inf) : Vec2(-std::abs(n(rng)), -std::abs(n(rng)));
    const Vec2 hi = upper_only ? Vec2(std::abs(n(rng)), std::abs(n(rng))) : Vec2::Constant(inf);
    const BoxQpResult r = box_qp(H, g, lo, hi, Vec2::Zero());
    ASSERT_TRUE(r.ok);
    ASSERT_TRUE(r.x.allFinite()) << "trial " << trial;
    EXPECT_TRUE((r.x.array() >= lo.array()).all() && (r.x.array() <= hi.array()).all());
    const double best = brute_force_minimum(H, g, lo, hi);
    EXPECT_LE(value(H, g, r.x), best + 1e-9 * (1 + std::abs(best))) << "trial " << trial;
  }
}

TEST(BoxQp, InactiveBoxGivesTheNewtonStep) {
  Mat2 H;
  H << 2, 0.5, 0.5, 1;
  const Vec2 g(1, -1);
  const BoxQpResult r = box_qp(H, g, Vec2::Constant(-100), Vec2::Constant(100), Vec2::Zero());
  EXPECT_LT((r.x + H.llt().solve(g)).norm(), 1e-10);
  EXPECT_TRUE(r.free[0] && r.free[1]);
}

TEST(BoxQp, ReportsTheClampedCoordinate) {
  const Mat2 H = Mat2::Identity();
  const BoxQpResult r = box_qp(H, Vec2(-5, 0.5), Vec2::Constant(-1), Vec2::Constant(1), Vec2::Zero());
  EXPECT_DOUBLE_EQ(r.x[0], 1.0);  // the unconstrained optimum 5 is cut at the bound
  EXPECT_NEAR(r.x[1], -0.5, 1e-12);
  EXPECT_FALSE(r.free[0]);
  EXPECT_TRUE(r.free[1]);
}

TEST(BoxQp, IndefiniteHessianOnTheFreeSetIsReported) {
  Mat2 H;
  H << -1, 0, 0, 1;
  EXPECT_FALSE(box_qp(H, Vec2(0.1, 0.1), Vec2::Constant(-1), Vec2::Constant(1), Vec2::Zero()).ok);
}

}  // namespace
