// iLQR: exact on a linear-quadratic problem, its predicted decreases, the closed-form path against
// the dense one, and the study's two tasks.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "quadlab/ilqr.hpp"
#include "quadlab/plan.hpp"
#include "quadlab/run.hpp"
#include "flip_problem.hpp"
#include "quadlab/scenarios.hpp"
#include "dense_only.hpp"
#include "quadlab/tvlqr.hpp"

namespace {

using namespace quadlab;
using std::numbers::pi;

// z₊ = A z + B u: the hover linearisation taken as the whole model.
struct LinearModel {
  Mat6 A;
  Mat62 B;
  Vec6 step(const Vec6& z, const Vec2& u) const { return A * z + B * u; }
  Jacobians linearize(const Vec6&, const Vec2&) const { return {A, B}; }
};

// TV-LQR runs the same riccati_sweep as iLQR here, so this checks the iteration logic, not the
// sweep; test_tvlqr.cpp checks the sweep against a dense KKT solve.
TEST(Ilqr, LinearQuadraticProblemIsSolvedInOneStepAndEqualsTvlqrOnTheSameSweep) {
  const Spec spec = *scenario_spec("vertical");
  const PlanarQuadrotor quad(spec.model);
  const Jacobians J = quad.linearize(Vec6::Zero(), quad.hover());
  const LinearModel lin{J.A, J.B};
  const Problem p = make_problem(spec, Vec6::Zero());

  IlqrSolver solver(lin);
  const std::vector<Vec2> u0(p.horizon(), p.u_ref);
  const Solution& sol = solver.solve(p, u0);
  EXPECT_EQ(sol.status, SolveStatus::converged);
  EXPECT_LE(sol.iterations, 2);

  // TV-LQR around the (unflyable) schedule, flown on the same linear model, is the LQ optimum.
  const TvlqrSolution tv = tvlqr(lin, p);
  Vec6 z = p.z0;
  double max_du = 0.0;
  for (int n = 0; n < p.horizon(); ++n) {
    const Vec2 u = p.u_ref + tv.K[n] * (z - p.z_des[n]) + tv.k[n];
    max_du = std::max(max_du, (u - sol.u[n]).cwiseAbs().maxCoeff());
    z = lin.step(z, u);
  }
  EXPECT_LT(max_du, 1e-6);
}

// The log holds accepted steps only, so "the cost never rises" cannot fail. What can: each step's
// actual decrease against the decrease its backward pass predicted, −α(ΣkᵀQu + α Σ½kᵀQuu k).
// The Gauss–Newton model is not exact, but a wrong prediction (sign, a factor) leaves this band.
TEST(Ilqr, EveryAcceptedStepRealisesItsPredictedDecrease) {
  for (const char* name : {"vertical", "flip"}) {
    for (const InitialControls init : {InitialControls::hover, InitialControls::zeros}) {
      Spec spec = *scenario_spec(name);
      spec.controller.initial_controls = init;
      const Plan plan = make_plan(spec, spec.initial_state);
      const std::vector<IterationInfo>& log = plan.solver.log;
      ASSERT_GE(log.size(), 3u);
      for (std::size_t i = 1; i < log.size(); ++i) {
        if (log[i].alpha == 0.0) continue;  // the final "nothing left to gain" line
        const double actual = log[i - 1].cost - log[i].cost;
        ASSERT_GT(log[i].expected_decrease, 0.0) << name << " iteration " << i;
        const double ratio = actual / log[i].expected_decrease;
        EXPECT_GT(ratio, 0.0) << name << " iteration " << i;
        EXPECT_LT(ratio, 2.5) << name << " iteration " << i;
      }
    }
  }
}

// Today's converged costs of the study's tasks (from hover; free and with thrust in [0, 10]):
// solver changes must not make a plan worse by more than 1e-6 relative.
TEST(Ilqr, ConvergedCostsOfTheStudysTasksArePinned) {
  struct Case {
    const char* name;
    bool limited;
    double cost;
  };
  for (const Case& c : {Case{"vertical", false, 1.843794903165e+04}, Case{"vertical", true, 1.904183351525e+04},
                        Case{"flip", false, 1.734617885406e+04}, Case{"flip", true, 2.278943430609e+04}}) {
    Spec spec = *scenario_spec(c.name);
    if (c.limited) {
      spec.controller.u_min = Vec2::Zero();
      spec.controller.u_max = Vec2::Constant(10.0);
    }
    const Plan plan = make_plan(spec, spec.initial_state);
    EXPECT_EQ(plan.solver.status, SolveStatus::converged) << c.name;
    EXPECT_LT(plan.solver.cost, c.cost * (1.0 + 1e-6)) << c.name << (c.limited ? " limited" : "");
  }
}

TEST(Ilqr, VerticalReachesThePoseAndReturnsToRest) {
  const RunResult r = run(*scenario_spec("vertical"));
  EXPECT_EQ(r.plan.solver.status, SolveStatus::converged);
  const Vec6& z450 = r.trajectory.z[450];
  EXPECT_NEAR(z450[kTheta], pi / 2, 0.1);
  EXPECT_LT(std::hypot(z450[kX] - 3.0, z450[kY] - 3.0), 0.35);
  EXPECT_LT(r.trajectory.z.back().head<6>().cwiseAbs().maxCoeff(), 0.05);
}

TEST(Ilqr, FlipEndsUprightAtThreeZero) {
  const RunResult r = run(*scenario_spec("flip"));
  EXPECT_EQ(r.plan.solver.status, SolveStatus::converged);
  const Vec6& zN = r.trajectory.z.back();
  EXPECT_NEAR(zN[kTheta], 2 * pi, 0.05);
  EXPECT_LT(std::hypot(zN[kX] - 3.0, zN[kY]), 0.05);
}

// From zeros (the study's start) and from hover, the flip converges to the same plan: the same
// trajectory and controls, not only the same cost (they differ by ~6e-3 in z, ~2e-2 N in u).
TEST(Ilqr, FlipFromZerosFindsTheSamePlanAsFromHover) {
  Spec spec = *scenario_spec("flip");
  const Plan hover = make_plan(spec, spec.initial_state);
  spec.controller.initial_controls = InitialControls::zeros;
  const Plan zeros = make_plan(spec, spec.initial_state);
  EXPECT_LT(hover.solver.iterations, zeros.solver.iterations);
  EXPECT_NEAR(hover.solver.cost, zeros.solver.cost, 1e-3 * hover.solver.cost);
  ASSERT_EQ(hover.z.size(), zeros.z.size());
  double dz = 0.0, du = 0.0;
  for (std::size_t n = 0; n < hover.z.size(); ++n) dz = std::max(dz, (hover.z[n] - zeros.z[n]).cwiseAbs().maxCoeff());
  for (std::size_t n = 0; n < hover.u.size(); ++n) du = std::max(du, (hover.u[n] - zeros.u[n]).cwiseAbs().maxCoeff());
  EXPECT_LT(dz, 0.02);
  EXPECT_LT(du, 0.05);
}

// The closed-form Euler path (EulerLqStage, sinθ/cosθ reused) against the dense path it replaced:
// a wrapper that hides euler_step/euler_jacobians sends the same model down the dense LqStage
// sweep, whose A and B test_model.cpp checks against finite differences.
using test::DenseOnly;

TEST(Ilqr, ClosedFormEulerPathEqualsTheDensePath) {
  for (const bool limited : {false, true}) {
    const auto [spec, p, u0] = test::flip_problem(limited);
    IlqrSolver fast{PlanarQuadrotor(spec.model)};
    IlqrSolver dense{DenseOnly{PlanarQuadrotor(spec.model)}};
    const Solution& a = fast.solve(p, u0);
    const Solution& b = dense.solve(p, u0);
    EXPECT_EQ(a.iterations, b.iterations);
    EXPECT_NEAR(a.cost, b.cost, 1e-9 * b.cost);
    double du = 0.0;
    for (int n = 0; n < p.horizon(); ++n) du = std::max(du, (a.u[n] - b.u[n]).cwiseAbs().maxCoeff());
    EXPECT_LT(du, 1e-6) << (limited ? "limited" : "free");
  }
}

TEST(Ilqr, FlipWithThrustLimitsStaysInTheBoxAndStillFlips) {
  Spec spec = *scenario_spec("flip");
  spec.controller.u_min = Vec2::Zero();
  spec.controller.u_max = Vec2::Constant(10.0);
  const RunResult r = run(spec);
  EXPECT_EQ(r.plan.solver.status, SolveStatus::converged);
  for (const Vec2& u : r.plan.u) EXPECT_TRUE((u.array() >= 0.0).all() && (u.array() <= 10.0).all());
  EXPECT_GE(r.metrics.u_min_seen, 0.0);
  EXPECT_LE(r.metrics.u_max_seen, 10.0);
  EXPECT_GT(r.metrics.saturated_steps, 0);  // the limits are active, not decorative
  const Vec6& zN = r.trajectory.z.back();
  EXPECT_NEAR(zN[kTheta], 2 * pi, 0.05);
  EXPECT_LT(std::hypot(zN[kX] - 3.0, zN[kY]), 0.05);
  // The unconstrained plan asks for negative thrust, which is why the limits matter.
  EXPECT_LT(run(*scenario_spec("flip")).metrics.u_min_seen, 0.0);
}

// A live session that switches thrust limits on mid-flip re-solves from the vehicle's state,
// warm-started from the unlimited plan's controls clamped to the box. From step 370 that warm
// start alone "converges" to a plan 40× the optimal cost that ends at (5.1, −1.8); make_plan also
// solves from hover controls and keeps the cheaper plan, which lands (red without the cold start).
TEST(Ilqr, AWarmReSolveIntoNewThrustLimitsKeepsTheBetterOfWarmAndColdStarts) {
  const Spec flip = *scenario_spec("flip");
  const RunResult unlimited = run(flip);
  Spec limited = flip;
  limited.controller.u_min = Vec2::Constant(0.0);
  limited.controller.u_max = Vec2::Constant(6.0);
  constexpr int n = 370;
  const std::vector<Vec2> warm(unlimited.plan.u.begin() + n, unlimited.plan.u.end());
  const Plan p = make_plan(limited, unlimited.trajectory.z[n], n, {}, warm);
  const Plan cold = make_plan(limited, unlimited.trajectory.z[n], n);
  EXPECT_LE(p.solver.cost, cold.solver.cost);
  const Vec6 end = p.z.back();
  EXPECT_LT(std::hypot(end[kX] - 3.0, end[kY]), 0.05) << "ends at (" << end[kX] << ", " << end[kY] << ")";
  for (const Vec2& u : p.u) EXPECT_TRUE(u.minCoeff() >= 0.0 && u.maxCoeff() <= 6.0);
}

TEST(Ilqr, CallbackSeesEveryIterationAndCanCancel) {
  Spec spec = *scenario_spec("flip");
  int calls = 0;
  const Plan full = make_plan(spec, spec.initial_state, 0, [&](const IterationInfo&) { return ++calls > 0; });
  EXPECT_EQ(calls, static_cast<int>(full.solver.log.size()));
  const Plan cut = make_plan(spec, spec.initial_state, 0, [](const IterationInfo& i) { return i.iteration < 3; });
  EXPECT_EQ(cut.solver.status, SolveStatus::cancelled);
  EXPECT_EQ(cut.solver.iterations, 3);
}

TEST(Ilqr, IterationCapIsReported) {
  Spec spec = *scenario_spec("flip");
  spec.controller.max_iterations = 3;
  EXPECT_EQ(make_plan(spec, spec.initial_state).solver.status, SolveStatus::max_iterations);
}

TEST(Ilqr, FreeFallOverAVeryLongHorizonIsReportedAsDiverged) {
  Spec spec = *scenario_spec("flip");
  spec.horizon = 100000;  // 1000 s of zero thrust falls ~4.9e6 m
  spec.controller.schedule.back().to = spec.horizon;
  spec.controller.initial_controls = InitialControls::zeros;
  EXPECT_EQ(make_plan(spec, spec.initial_state).solver.status, SolveStatus::diverged);
}

TEST(Ilqr, WarmStartFromTheSolutionConvergesAtOnce) {
  const Spec spec = *scenario_spec("flip");
  const Plan cold = make_plan(spec, spec.initial_state);
  const Plan warm = make_plan(spec, spec.initial_state, 0, {}, cold.u);
  EXPECT_EQ(warm.solver.status, SolveStatus::converged);
  EXPECT_LE(warm.solver.iterations, 2);
  EXPECT_NEAR(warm.solver.cost, cold.solver.cost, 1e-6 * cold.solver.cost);
}

}  // namespace
