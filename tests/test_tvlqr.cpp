// TV-LQR: far from the end of a time-invariant problem it is the infinite-horizon LQR; on the
// circle it tracks with the study's accuracy; on a short horizon it equals a dense KKT solve.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "quadlab/lqr.hpp"
#include "quadlab/plan.hpp"
#include "quadlab/run.hpp"
#include "quadlab/scenarios.hpp"
#include "dense_only.hpp"
#include "quadlab/tvlqr.hpp"

namespace {

using namespace quadlab;

TEST(Tvlqr, ApproachesTheInfiniteHorizonGainFarFromTheEnd) {
  Spec spec = *scenario_spec("hover");
  spec.horizon = 3000;
  const Problem p = make_problem(spec, Vec6::Zero());
  const PlanarQuadrotor m(spec.model);
  const TvlqrSolution tv = tvlqr(m, p);
  ASSERT_TRUE(tv.ok);
  const LqrSolution lqr = hover_lqr(spec.model, spec.controller.Q, spec.controller.R);
  EXPECT_LT((tv.K[0] - lqr.K).cwiseAbs().maxCoeff(), 1e-6 * lqr.K.cwiseAbs().maxCoeff());
  EXPECT_LT(tv.k[0].norm(), 1e-9);  // hover is flyable: no affine term
  // Near the end the finite-horizon gain is visibly weaker.
  EXPECT_GT((tv.K[spec.horizon - 1] - lqr.K).cwiseAbs().maxCoeff(), 1e-2 * lqr.K.cwiseAbs().maxCoeff());
}

// Independent oracle for the sweep (iLQR shares it): the same LQ problem, stacked and solved as one
// equality-constrained QP. Unknowns x = (e_0..e_N, v_0..v_{N−1}), errors e = z − z_des and
// v = u − u*; min ½xᵀHx s.t. e_0 = e0, e_{n+1} − A_n e_n − B_n v_n = c_n; KKT [H Cᵀ; C 0][x; λ] = [0; d].
TEST(Tvlqr, EqualsADenseKktSolveOfTheLqProblem) {
  Spec spec = *scenario_spec("circle");
  spec.horizon = 12;
  const PlanarQuadrotor m(spec.model);
  Vec6 e0;
  e0 << 0.1, -0.2, 0.05, 0.1, 0.02, -0.1;
  const Problem p = make_problem(spec, spec.initial_state + e0);
  const int N = p.horizon(), nz = 6 * (N + 1), nx = nz + 2 * N, nc = 6 * (N + 1);
  Eigen::MatrixXd KKT = Eigen::MatrixXd::Zero(nx + nc, nx + nc);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nx + nc);
  for (int n = 0; n <= N; ++n) KKT.block(6 * n, 6 * n, 6, 6) = p.q[n].asDiagonal();
  for (int n = 0; n < N; ++n) KKT.block(nz + 2 * n, nz + 2 * n, 2, 2) = p.r.asDiagonal();
  auto C = KKT.block(nx, 0, nc, nx);
  C.block(0, 0, 6, 6).setIdentity();
  rhs.segment(nx, 6) = e0;
  for (int n = 0; n < N; ++n) {
    const Jacobians J = m.linearize(p.z_des[n], p.u_ref);
    const int row = 6 * (n + 1);
    C.block(row, 6 * (n + 1), 6, 6).setIdentity();
    C.block(row, 6 * n, 6, 6) = -J.A;
    C.block(row, nz + 2 * n, 6, 2) = -J.B;
    rhs.segment(nx + row, 6) = m.step(p.z_des[n], p.u_ref) - p.z_des[n + 1];
  }
  KKT.block(0, nx, nx, nc) = C.transpose();
  const Eigen::VectorXd x = KKT.fullPivLu().solve(rhs);
  ASSERT_LT((KKT * x - rhs).norm(), 1e-9 * rhs.norm());

  const TvlqrSolution tv = tvlqr(m, p);
  ASSERT_TRUE(tv.ok);
  Vec6 e = e0;
  double max_dv = 0.0, max_v = 0.0;
  for (int n = 0; n < N; ++n) {
    const Jacobians J = m.linearize(p.z_des[n], p.u_ref);
    const Vec2 v = tv.K[n] * e + tv.k[n];
    const Vec2 v_kkt = x.segment<2>(nz + 2 * n);
    max_dv = std::max(max_dv, (v - v_kkt).cwiseAbs().maxCoeff());
    max_v = std::max(max_v, v_kkt.cwiseAbs().maxCoeff());
    e = J.A * e + J.B * v + (m.step(p.z_des[n], p.u_ref) - p.z_des[n + 1]);
  }
  ASSERT_GT(max_v, 1e-2);  // the controls are not trivially zero
  EXPECT_LT(max_dv, 1e-9 * max_v);
}

TEST(Tvlqr, CircleFromOnTheCircleTracksWithin3cmRms) {
  const RunResult r = run(*scenario_spec("circle"));
  EXPECT_LT(r.metrics.rms_position_error, 0.03);
  // The circle at θ = 0 is not exactly flyable, so the affine term carries real thrust.
  double k_max = 0.0;
  for (const Vec2& u : r.plan.policy.u_ref) k_max = std::max(k_max, (u - r.plan.problem.u_ref).cwiseAbs().maxCoeff());
  EXPECT_GT(k_max, 1e-3);
}

TEST(Tvlqr, WithoutTheAffineTermTheCircleIsTrackedWorse) {
  const Spec spec = *scenario_spec("circle");
  RunResult r = run(spec);
  Policy no_k = r.plan.policy;
  for (Vec2& u : no_k.u_ref) u = r.plan.problem.u_ref;
  const Trajectory tr = simulate(PlanarQuadrotor(spec.model), no_k, spec.initial_state, r.plan.problem.z_des, {});
  EXPECT_GT(evaluate(tr, r.plan.problem).rms_position_error, 2 * r.metrics.rms_position_error);
}

// The closed-form Euler sweep (A, B and the defect formed inside the sweep) against the dense
// LqStage sweep on the same circle: a wrapper that hides euler_step/euler_jacobians takes the
// dense path.
using test::DenseOnly;

TEST(Tvlqr, ClosedFormEulerSweepEqualsTheDenseSweep) {
  const Spec spec = *scenario_spec("circle");
  const Problem p = make_problem(spec, spec.initial_state);
  const TvlqrSolution fast = tvlqr(PlanarQuadrotor(spec.model), p);
  const TvlqrSolution dense = tvlqr(DenseOnly{PlanarQuadrotor(spec.model)}, p);
  ASSERT_TRUE(fast.ok);
  ASSERT_TRUE(dense.ok);
  double dK = 0.0, dk = 0.0, K_max = 0.0, k_max = 0.0;
  for (int n = 0; n < p.horizon(); ++n) {
    dK = std::max(dK, (fast.K[n] - dense.K[n]).cwiseAbs().maxCoeff());
    dk = std::max(dk, (fast.k[n] - dense.k[n]).cwiseAbs().maxCoeff());
    K_max = std::max(K_max, dense.K[n].cwiseAbs().maxCoeff());
    k_max = std::max(k_max, dense.k[n].cwiseAbs().maxCoeff());
  }
  ASSERT_GT(k_max, 1e-3);
  EXPECT_LT(dK, 1e-9 * K_max);
  EXPECT_LT(dk, 1e-9 * k_max);
}

}  // namespace
