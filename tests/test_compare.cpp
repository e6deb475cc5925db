// Comparisons: the pushes a run gets, read back from the flown trajectory, and the settle time
// against hand-made trajectories.
#include <gtest/gtest.h>

#include "quadlab/compare.hpp"
#include "quadlab/scenarios.hpp"

namespace {

using namespace quadlab;

Spec pushed(const char* scenario, ControllerType type) {
  Spec s = *scenario_spec(scenario);
  s.horizon = 200;
  s.controller.type = type;
  s.disturbance.enabled = true;
  s.disturbance.magnitude = 0.8;
  s.disturbance.period_steps = 37;
  s.disturbance.seed = 11;
  return s;
}

// z_{n+1} − F(z_n, u_n): what hit the vehicle after step n besides the model.
Vec6 observed_push(const Spec& spec, const Trajectory& tr, int n) {
  const PlanarQuadrotor model(spec.model);
  return tr.z[n + 1] - model.step(tr.z[n], tr.u[n]);
}

TEST(Compare, ThePushScheduleIsWhatTheFlownRunGot) {
  for (const ControllerType type : {ControllerType::lqr, ControllerType::tvlqr, ControllerType::ilqr}) {
    const Spec spec = pushed("circle", type);
    const RunResult r = run(spec);
    const std::vector<Push> pushes = push_schedule(spec.disturbance, spec.horizon);
    ASSERT_EQ(pushes.size(), 6u);  // after steps 0, 37, ..., 185
    std::size_t next = 0;
    for (int n = 0; n < spec.horizon; ++n) {
      const Vec6 d = observed_push(spec, r.trajectory, n);
      const bool pushed_here = next < pushes.size() && pushes[next].n == n;
      const Eigen::Vector3d want = pushed_here ? pushes[next].impulse : Eigen::Vector3d::Zero();
      EXPECT_NEAR(d[kVx], want[0], 1e-12) << "n " << n;
      EXPECT_NEAR(d[kVy], want[1], 1e-12) << "n " << n;
      EXPECT_NEAR(d[kOmega], want[2], 1e-12) << "n " << n;
      EXPECT_EQ(d[kX], 0.0);
      EXPECT_EQ(d[kY], 0.0);
      EXPECT_EQ(d[kTheta], 0.0);
      if (pushed_here) {
        EXPECT_LE(pushes[next].impulse.cwiseAbs().maxCoeff(), 0.8);
        EXPECT_GT(pushes[next].impulse.norm(), 0.0);
        ++next;
      }
    }
    EXPECT_EQ(next, pushes.size());
  }
}

TEST(Compare, NoPushesWhenTheDisturbanceIsOff) {
  Spec spec = pushed("hover", ControllerType::lqr);
  spec.disturbance.enabled = false;
  EXPECT_TRUE(push_schedule(spec.disturbance, spec.horizon).empty());
}

Trajectory with_errors(const std::vector<double>& e) {
  Trajectory tr;
  for (std::size_t n = 0; n < e.size(); ++n) {
    tr.t.push_back(0.5 * static_cast<double>(n));
    Vec6 z = Vec6::Zero(), z_des = Vec6::Zero();
    z[kX] = 1.0 + 0.6 * e[n];  // error (0.6 e, 0.8 e): length e
    z[kY] = 2.0 + 0.8 * e[n];
    z_des[kX] = 1.0;
    z_des[kY] = 2.0;
    tr.z.push_back(z);
    tr.z_des.push_back(z_des);
  }
  return tr;
}

TEST(Compare, SettleTimeIsWhenTheErrorLastEntersTheBand) {
  EXPECT_EQ(settle_time(with_errors({1.0, 0.2, 0.05, 0.3, 0.05, 0.01}), 0.1), 2.0);   // from n = 4
  EXPECT_EQ(settle_time(with_errors({0.05, 0.01, 0.0}), 0.1), 0.0);                   // always inside
  EXPECT_EQ(settle_time(with_errors({0.05, 0.01, 0.2}), 0.1), std::nullopt);          // ends outside
  EXPECT_EQ(settle_time(with_errors({0.0, NAN, 0.0}), 0.1), 1.0);                     // NaN is outside
}

TEST(Compare, TheRowIsTheRunsMetrics) {
  const Spec spec = pushed("hover", ControllerType::lqr);
  const RunResult r = run(spec);
  const ComparisonRow row = comparison_row(r);
  EXPECT_EQ(row.cost, r.metrics.cost);
  EXPECT_EQ(row.max_position_error, r.metrics.max_position_error);
  EXPECT_EQ(row.max_abs_u, std::max(-r.metrics.u_min_seen, r.metrics.u_max_seen));
  EXPECT_EQ(row.settle_time, settle_time(r.trajectory, kSettleTolerance));
  // Unpushed, from 0.5 m off: LQR brings it inside the band, and it stays.
  Spec calm = spec;
  calm.disturbance.enabled = false;
  calm.initial_state[kX] = 0.5;
  const RunResult c = run(calm);
  const std::optional<double> t = comparison_row(c).settle_time;
  ASSERT_TRUE(t);
  EXPECT_GT(*t, 0.0);
  EXPECT_LT(*t, c.trajectory.t.back());
}

}  // namespace
