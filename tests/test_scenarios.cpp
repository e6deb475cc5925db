// The study's scenarios as data, and the closed loop with pushes.
#include <gtest/gtest.h>

#include "quadlab/run.hpp"
#include "quadlab/scenarios.hpp"

namespace {

using namespace quadlab;

TEST(Scenarios, AllFiveExistWithTheirControllers) {
  EXPECT_EQ(scenarios().size(), 5u);
  EXPECT_EQ(scenario_spec("hover")->controller.type, ControllerType::lqr);
  EXPECT_EQ(scenario_spec("circle")->controller.type, ControllerType::tvlqr);
  EXPECT_EQ(scenario_spec("circle_pi4")->reference.theta, std::numbers::pi / 4);
  EXPECT_EQ(scenario_spec("vertical")->controller.schedule.size(), 4u);
  EXPECT_EQ(scenario_spec("flip")->controller.schedule.size(), 3u);
  EXPECT_FALSE(scenario_spec("loop_the_loop").has_value());
}

TEST(Scenarios, ScheduleCoversEveryStepAndTheLastSegmentTheTerminalOne) {
  const Spec flip = *scenario_spec("flip");
  for (int n = 0; n <= flip.horizon; ++n) ASSERT_NE(segment_at(flip.controller.schedule, n, flip.horizon), nullptr) << n;
  EXPECT_DOUBLE_EQ(reference_at(flip, 1000)[kTheta], 2 * std::numbers::pi);
  EXPECT_DOUBLE_EQ(reference_at(flip, 450)[kX], 1.5);
  EXPECT_DOUBLE_EQ(weight_at(flip, 399)[kX], 5.0);
  EXPECT_DOUBLE_EQ(weight_at(flip, 400)[kX], 100.0);
}

TEST(Scenarios, CircleStartsOnTheCircle) {
  const Spec c = *scenario_spec("circle");
  EXPECT_DOUBLE_EQ(c.initial_state[kX], 1.0);
  EXPECT_DOUBLE_EQ(c.initial_state[kY], 0.0);
  EXPECT_NEAR(c.initial_state[kVy], 0.628, 1e-3);  // ERRATA: 0.628 ≈ 2π/10
}

TEST(ClosedLoop, HoverWithPushesStaysWithinOneMetre) {
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Spec spec = *scenario_spec("hover");
    spec.disturbance.enabled = true;
    spec.disturbance.seed = seed;
    EXPECT_LT(run(spec).metrics.max_position_error, 1.0) << "seed " << seed;
  }
}

TEST(ClosedLoop, PushesComeAfterEveryHundredthStepAndRepeatWithTheSeed) {
  Spec spec = *scenario_spec("hover");
  spec.disturbance.enabled = true;
  spec.disturbance.seed = 42;
  const RunResult a = run(spec), b = run(spec);
  EXPECT_EQ(a.trajectory.z, b.trajectory.z);
  // Without pushes hover is still; with them, velocity jumps exactly after steps 0, 100, 200, ...
  const PlanarQuadrotor m(spec.model);
  for (int i = 0; i < spec.horizon; ++i) {
    const Vec6 predicted = m.step(a.trajectory.z[i], a.trajectory.u[i]);
    const double jump = (a.trajectory.z[i + 1] - predicted).cwiseAbs().maxCoeff();
    if (i % 100 == 0) {
      EXPECT_GT(jump, 1e-6) << i;
      EXPECT_LE(jump, 1.0) << i;
      EXPECT_EQ(a.trajectory.z[i + 1][kX], predicted[kX]);  // positions are not pushed
    } else {
      EXPECT_EQ(jump, 0.0) << i;
    }
  }
  spec.disturbance.seed = 43;
  EXPECT_NE(run(spec).trajectory.z, a.trajectory.z);
}

TEST(ClosedLoop, MetricsAgreeWithTheTrajectory) {
  Spec spec = *scenario_spec("circle");
  spec.controller.u_max = Vec2::Constant(3.2);
  const RunResult r = run(spec);
  EXPECT_NEAR(r.metrics.cost, r.plan.problem.cost(r.trajectory.z, r.trajectory.u), 1e-9);
  EXPECT_LE(r.metrics.u_max_seen, 3.2);
  int at_limit = 0;
  for (const Vec2& u : r.trajectory.u) at_limit += (u.array() >= 3.2 - 1e-9).any() ? 1 : 0;
  EXPECT_EQ(r.metrics.saturated_steps, at_limit);
  EXPECT_GT(at_limit, 0);
  EXPECT_EQ(r.metrics.final_state, r.trajectory.z.back());
  EXPECT_EQ(r.trajectory.t.size(), static_cast<std::size_t>(spec.horizon + 1));
  EXPECT_DOUBLE_EQ(r.trajectory.t.back(), spec.horizon * spec.model.dt);
}

}  // namespace
