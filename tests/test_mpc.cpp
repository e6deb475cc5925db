// MPC (receding-horizon iLQR): against plain iLQR, the thrust box, TV-LQR under the same pushes,
// the infinite-horizon LQR at a window's end, and the determinism of the delayed loop.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "quadlab/mpc.hpp"
#include "quadlab/run.hpp"
#include "quadlab/scenarios.hpp"

namespace {

using namespace quadlab;
using std::numbers::pi;

Spec mpc_spec(const char* scenario) {
  Spec spec = *scenario_spec(scenario);
  spec.controller.type = ControllerType::mpc;
  return spec;
}

// A shrinking horizon re-solves the tail of the same problem from the state its own plan
// predicted, so with iterations to convergence and no pushes it must fly iLQR's plan.
TEST(Mpc, ShrinkingHorizonWithFullIterationsReproducesThePlainIlqrFlip) {
  Spec spec = *scenario_spec("flip");
  const RunResult ilqr = run(spec);
  spec.controller.type = ControllerType::mpc;
  spec.controller.mpc = {.horizon = 0, .replan_every = 10, .max_iterations = 100, .delay_steps = 0};
  const RunResult mpc = run(spec);
  ASSERT_TRUE(mpc.mpc.has_value());
  EXPECT_EQ(mpc.mpc->replans, 99);  // steps 10, 20, …, 990
  EXPECT_NEAR(mpc.metrics.cost, ilqr.metrics.cost, 1e-6 * ilqr.metrics.cost);
  EXPECT_FALSE(ilqr.mpc.has_value());
}

TEST(Mpc, BoxedFlipKeepsEveryControlInTheBoxAndLands) {
  Spec spec = mpc_spec("flip");
  spec.controller.u_min = Vec2::Zero();
  spec.controller.u_max = Vec2::Constant(10.0);
  const RunResult r = run(spec);
  for (std::size_t n = 0; n < r.trajectory.u.size(); ++n) {
    const Vec2& u = r.trajectory.u[n];
    ASSERT_TRUE(u[0] >= 0.0 && u[1] >= 0.0 && u[0] <= 10.0 && u[1] <= 10.0) << "step " << n << ": " << u.transpose();
  }
  const Vec6& zN = r.trajectory.z.back();
  EXPECT_LT(std::hypot(zN[kX] - 3.0, zN[kY]), 0.1);
  EXPECT_NEAR(zN[kTheta], 2 * pi, 0.05);
  EXPECT_GT(r.mpc->replans, 0);
}

// The same disturbance spec gives the same pushes (simulate.hpp, Pushes), so both controllers
// meet the same kicks; re-planning from the measured state must track at least as well.
TEST(Mpc, CircleWithPushesTracksAtLeastAsWellAsTvlqr) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Spec spec = *scenario_spec("circle");
    spec.disturbance.enabled = true;
    spec.disturbance.seed = seed;
    const RunResult tv = run(spec);
    spec.controller.type = ControllerType::mpc;
    const RunResult mpc = run(spec);
    EXPECT_LE(mpc.metrics.rms_position_error, tv.metrics.rms_position_error) << "seed " << seed;
  }
}

// At hover the iLQR solution is hover itself and every stage linearises to the hover (A, B). A
// window closed by the DARE's P is then the infinite-horizon problem: the Riccati recursion
// starts at its fixed point, so every gain of the window, step 0 included, is the LQR gain.
// A window closed by diag(q) alone would give a finite-horizon gain at step 0 instead.
TEST(Mpc, AWindowEndingEarlyClosesWithTheInfiniteHorizonLqrValue) {
  const Spec spec = mpc_spec("hover");
  ASSERT_EQ(spec.controller.mpc.horizon, 100);
  const LqrSolution lqr = hover_lqr(spec.model, spec.controller.Q, spec.controller.R);
  ASSERT_TRUE(lqr.converged);
  MpcPlanner planner(spec);
  const Plan& plan = planner.solve(Vec6::Zero(), 0);
  ASSERT_EQ(plan.policy.size(), 100);
  ASSERT_TRUE(plan.problem.P_terminal.has_value());
  EXPECT_LT((*plan.problem.P_terminal - lqr.P).cwiseAbs().maxCoeff(), 1e-9 * lqr.P.cwiseAbs().maxCoeff());
  for (int n : {0, 50, 99})
    EXPECT_LT((plan.policy.K[n] - lqr.K).cwiseAbs().maxCoeff(), 1e-6 * lqr.K.cwiseAbs().maxCoeff()) << "stage " << n;
  // The terminal cost is ½ z̄ᵀ P z̄, by hand.
  Vec6 dz;
  dz << 0.3, -0.1, 0.2, 0.05, 0.1, -0.2;
  EXPECT_NEAR(plan.problem.terminal_cost(plan.problem.z_des.back() + dz), 0.5 * dz.dot(lqr.P * dz), 1e-12);
  // The window that reaches N keeps the problem's own terminal weight.
  const Plan& tail = planner.solve(Vec6::Zero(), spec.horizon - 50);
  EXPECT_EQ(tail.policy.size(), 50);
  EXPECT_FALSE(tail.problem.P_terminal.has_value());
}

TEST(Mpc, DelayedRunsAreDeterministicAndStillHover) {
  Spec spec = mpc_spec("hover");
  spec.disturbance.enabled = true;
  spec.disturbance.seed = 7;
  const RunResult now = run(spec);
  spec.controller.mpc.delay_steps = 5;
  const RunResult a = run(spec), b = run(spec);
  EXPECT_EQ(a.trajectory.z, b.trajectory.z);
  EXPECT_EQ(a.trajectory.u, b.trajectory.u);
  EXPECT_EQ(a.mpc->iterations, b.mpc->iterations);
  EXPECT_NE(a.trajectory.z, now.trajectory.z);
  EXPECT_LT(a.metrics.max_position_error, 0.6);
  EXPECT_LT(a.metrics.final_state.cwiseAbs().maxCoeff(), 1.0);
}

// make_plan answers mpc with the first window (what a live session flies before re-planning).
TEST(Mpc, MakePlanGivesOneWindowFromTheStartStep) {
  const Spec spec = mpc_spec("circle");
  const Plan plan = make_plan(spec, spec.initial_state, 200);
  EXPECT_EQ(plan.start_step, 200);
  EXPECT_EQ(plan.policy.size(), 100);
  EXPECT_EQ(plan.z.size(), 101u);
  EXPECT_TRUE(plan.problem.P_terminal.has_value());
  EXPECT_EQ(plan.problem.z_des[0], reference_at(spec, 200));
  EXPECT_EQ(plan.solver.status, SolveStatus::converged);
  // The planner's first (full) solve poses and solves the same problem.
  MpcPlanner planner(spec);
  const Plan& same = planner.solve(spec.initial_state, 200);
  EXPECT_EQ(same.u, plan.u);
}

}  // namespace
