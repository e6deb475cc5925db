// The DARE: a hand-solved decoupled case, the residual at hover, and agreement with the plain
// Riccati recursion.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdlib>
#include <random>
#include <vector>

#include "quadlab/lqr.hpp"
#include "quadlab/plan.hpp"
#include "quadlab/scenarios.hpp"

namespace {

using namespace quadlab;

// Two scalar channels x₊ = x + u with q = r = 1 give p = (1 + √5)/2 (the golden ratio) and
// k = −p/(1 + p); four uncontrolled channels x₊ = x/2 give p = q/(1 − a²) = 4/3.
TEST(Lqr, HandSolvedDecoupledChannels) {
  Mat6 A = Mat6::Identity() * 0.5;
  A(0, 0) = A(1, 1) = 1.0;
  Mat62 B = Mat62::Zero();
  B(0, 0) = B(1, 1) = 1.0;
  const LqrSolution s = solve_dare(A, B, Mat6::Identity(), Mat2::Identity());
  ASSERT_TRUE(s.converged);
  const double phi = (1 + std::sqrt(5.0)) / 2;
  EXPECT_NEAR(s.P(0, 0), phi, 1e-12);
  EXPECT_NEAR(s.P(1, 1), phi, 1e-12);
  for (int i = 2; i < 6; ++i) EXPECT_NEAR(s.P(i, i), 4.0 / 3.0, 1e-12);
  EXPECT_NEAR(s.K(0, 0), -phi / (1 + phi), 1e-12);
  EXPECT_NEAR(s.spectral_radius, 0.5, 1e-9);  // max(1 − φ/(1+φ) = 0.382, 1/2)
}

TEST(Lqr, HoverDareResidualVanishesAndTheLoopIsStable) {
  const Spec spec = *scenario_spec("hover");
  const PlanarQuadrotor m(spec.model);
  const Jacobians J = m.linearize(Vec6::Zero(), m.hover());
  const Mat6 Q = spec.controller.Q.asDiagonal();
  const Mat2 R = spec.controller.R.asDiagonal();
  const LqrSolution s = solve_dare(J.A, J.B, Q, R);
  ASSERT_TRUE(s.converged);
  EXPECT_LT(dare_residual(J.A, J.B, Q, R, s.P).cwiseAbs().maxCoeff(), 1e-8 * s.P.cwiseAbs().maxCoeff());
  EXPECT_LT(s.spectral_radius, 1.0);
  EXPECT_EQ((s.P - s.P.transpose()).cwiseAbs().maxCoeff(), 0.0);  // symmetrised on return
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat6>(s.P).eigenvalues().minCoeff(), 0.0);
}

// Doubling and the textbook recursion P ← Q + AᵀPA − AᵀPB(R + BᵀPB)⁻¹BᵀPA reach the same P.
TEST(Lqr, AgreesWithThePlainRiccatiRecursion) {
  const PlanarQuadrotor m;
  const Jacobians J = m.linearize(Vec6::Zero(), m.hover());
  const Mat6 Q = Mat6::Identity();
  const Mat2 R = Mat2::Identity();
  Mat6 P = Q;
  for (int i = 0; i < 200000; ++i) {
    const Mat26 K = lqr_gain(J.A, J.B, R, P);
    P = Q + J.A.transpose() * P * (J.A + J.B * K);
  }
  const LqrSolution s = solve_dare(J.A, J.B, Q, R);
  EXPECT_LT((s.P - P).cwiseAbs().maxCoeff(), 1e-6 * P.cwiseAbs().maxCoeff());
}

// The doubling's elimination against Eigen's full-pivot LU, on a W whose first pivot is zero (so
// rows must swap), with both 6×6 right-hand sides: it solves W X = R given Wᵀ and T = [R1ᵀ; R2ᵀ].
TEST(Lqr, TheDoublingsEliminationSolvesLikeFullPivotLu) {
  std::srand(7);
  Mat6 W = Mat6::Random();
  W(0, 0) = 0.0;
  const Mat6 R1 = Mat6::Random(), R2 = Mat6::Random();
  Mat12x6 T;
  T.topRows<6>() = R1.transpose();
  T.bottomRows<6>() = R2.transpose();
  ASSERT_TRUE(solve6_transposed(W.transpose(), T));
  const Eigen::FullPivLU<Mat6> lu(W);
  EXPECT_LT((T.topRows<6>().transpose() - lu.solve(R1)).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((T.bottomRows<6>().transpose() - lu.solve(R2)).cwiseAbs().maxCoeff(), 1e-10);
  Mat6 singular = W;
  singular.row(3).setZero();
  EXPECT_FALSE(solve6_transposed(singular.transpose(), T));
}

// A dense system with coupled weights (every entry of A, B, Q, R non-zero): the residual vanishes
// and the loop is stable.
TEST(Lqr, DenseCoupledSystemSolvesItsDare) {
  std::srand(11);
  const Mat6 A = Mat6::Identity() + 0.05 * Mat6::Random();
  const Mat62 B = Mat62::Random();
  const Mat6 F = Mat6::Random();
  const Mat6 Q = F * F.transpose() + Mat6::Identity();
  const Mat2 R = (Mat2() << 2.0, 0.5, 0.5, 1.0).finished();
  const LqrSolution s = solve_dare(A, B, Q, R);
  ASSERT_TRUE(s.converged);
  EXPECT_LT(dare_residual(A, B, Q, R, s.P).cwiseAbs().maxCoeff(), 1e-9 * s.P.cwiseAbs().maxCoeff());
  EXPECT_LT(s.spectral_radius, 1.0);
}

// The doubling stops as soon as the next step's change is bounded below the tolerance,
// ‖A_{k+1}‖² ‖P‖, without taking that step. Its P must then be within the tolerance of the
// fixed point that doubling reaches when it runs until P stops changing at all (tolerance 0).
TEST(Lqr, StoppingOnTheNextStepsBoundStaysWithinTheTolerance) {
  std::srand(5);
  struct Case {
    const char* name;
    Mat6 A, Q;
    Mat62 B;
    Mat2 R;
  };
  std::vector<Case> cases;
  for (const char* name : {"hover", "vertical", "flip"}) {
    const Spec spec = *scenario_spec(name);
    const PlanarQuadrotor m(spec.model);
    const Jacobians J = m.linearize(Vec6::Zero(), m.hover());
    cases.push_back({name, J.A, weight_at(spec, spec.horizon).asDiagonal(), J.B, spec.controller.R.asDiagonal()});
  }
  const Mat6 F = Mat6::Random();
  cases.push_back({"dense", Mat6::Identity() + 0.05 * Mat6::Random(), F * F.transpose() + Mat6::Identity(),
                   Mat62::Random(), (Mat2() << 2.0, 0.5, 0.5, 1.0).finished()});
  bool stopped_early = false;
  for (const Case& c : cases) {
    const LqrSolution s = solve_dare(c.A, c.B, c.Q, c.R);
    const LqrSolution fixed = solve_dare(c.A, c.B, c.Q, c.R, {.tolerance = 0.0, .max_iterations = 60});
    ASSERT_TRUE(s.converged) << c.name;
    EXPECT_LE((s.P - fixed.P).norm(), 1e-12 * fixed.P.norm()) << c.name;
    // Stopped by the bound: the last step still changed P by more than the tolerance.
    const LqrSolution before = solve_dare(c.A, c.B, c.Q, c.R, {.max_iterations = s.iterations - 1});
    stopped_early = stopped_early || (s.P - before.P).norm() > 1e-12 * s.P.norm();
  }
  EXPECT_TRUE(stopped_early);  // the bound, not the change alone, ended at least one solve (hover)
}

// The largest distance from an eigenvalue of the returned loop A + BK to the nearest eigenvalue of
// the same matrix found in long double (64-bit mantissa against double's 53).
double pole_error(const Mat6& A, const Mat62& B, const LqrSolution& s) {
  using MatL = Eigen::Matrix<long double, 6, 6>;
  const MatL Acl = A.cast<long double>() + B.cast<long double>() * s.K.cast<long double>();
  const Eigen::EigenSolver<MatL> reference(Acl, false);
  long double worst = 0.0L;
  for (const std::complex<double>& e : s.eigenvalues) {
    long double nearest = INFINITY;
    for (int j = 0; j < 6; ++j)
      nearest = std::min(nearest, std::abs(std::complex<long double>(e.real(), e.imag()) - reference.eigenvalues()[j]));
    worst = std::max(worst, nearest);
  }
  return static_cast<double>(worst);
}

// At dt = 0.01 the closed-loop poles sit within a few hundredths of 1. Found from A + BK itself,
// QR's error is a few ulps of 1 (median 1.6e-15 over these weights); found from A + BK − I, whose
// norm is that of the offsets, it is below one ulp of 1 (2.2e-16) for most of them.
TEST(Lqr, ClosedLoopPolesAreAccurateToAnUlpOfOne) {
  const Spec spec = *scenario_spec("hover");
  const PlanarQuadrotor m(spec.model);
  const Jacobians J = m.linearize(Vec6::Zero(), m.hover());
  const LqrSolution hover = solve_dare(J.A, J.B, spec.controller.Q.asDiagonal(), spec.controller.R.asDiagonal());
  EXPECT_LT(pole_error(J.A, J.B, hover), 2.2e-16);  // 1.5e-15 from A + BK
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> decade(-2.0, 2.0);
  std::vector<double> errors;
  for (int t = 0; t < 200; ++t) {
    Vec6 q;
    Vec2 r;
    for (double& w : q) w = std::pow(10.0, decade(rng));
    for (double& w : r) w = std::pow(10.0, decade(rng));
    const LqrSolution s = solve_dare(J.A, J.B, q.asDiagonal(), r.asDiagonal());
    ASSERT_TRUE(s.converged);
    errors.push_back(pole_error(J.A, J.B, s));
  }
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[100], 2.2e-16) << "median";
  EXPECT_LT(errors[199], 2e-14) << "worst";
}

TEST(Lqr, UncontrollableUnstableModeDoesNotConverge) {
  const Mat6 A = Mat6::Identity() * 1.5;  // nothing actuates channels 2..5
  Mat62 B = Mat62::Zero();
  B(0, 0) = B(1, 1) = 1.0;
  EXPECT_FALSE(solve_dare(A, B, Mat6::Identity(), Mat2::Identity()).converged);
}

}  // namespace
