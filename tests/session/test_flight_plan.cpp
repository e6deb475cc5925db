// The pieces a delay-aware re-plan is made of, against the library's own closed loop: predicting
// where the vehicle will be, and re-aligning a late plan to where it is.
#include <gtest/gtest.h>

#include <memory>

#include "flight_plan.hpp"
#include "quadlab/run.hpp"
#include "quadlab/scenarios.hpp"

namespace quadlab::test {
namespace {

std::shared_ptr<server::FlightPlan> flip_plan() {
  auto spec = std::make_shared<const Spec>(*scenario_spec("flip"));
  return server::plan_flight(spec, 0, 0, spec->initial_state, 0);
}

TEST(FlightPlan, PredictedStateIsThePushFreeClosedLoopOfTheFlyingPlan) {
  const auto fp = flip_plan();
  const PlanarQuadrotor model(fp->spec->model);
  const Trajectory tr = simulate(model, fp->plan.policy, fp->spec->initial_state, fp->plan.problem.z_des, {});
  for (int k : {0, 1, 17, 400}) {
    const Vec6 z = predict_state(*fp, fp->spec->initial_state, 0, k);
    EXPECT_EQ(z, tr.z[k]) << "after " << k << " steps";
  }
  // From the middle: 30 steps from step 200's state land on step 230's.
  EXPECT_EQ(predict_state(*fp, tr.z[200], 200, 30), tr.z[230]);
  // Past the horizon the hold law flies: the flip's end state is held.
  const Vec6 held = predict_state(*fp, tr.z.back(), fp->spec->horizon, 50);
  EXPECT_LT((held - fp->hold.target).norm(), (tr.z.back() - fp->hold.target).norm() + 1e-9);
}

TEST(FlightPlan, APendingPlanTakesOverThePredictionAtItsStartStep) {
  const auto fp = flip_plan();
  const PlanarQuadrotor model(fp->spec->model);
  const Trajectory before = simulate(model, fp->plan.policy, fp->spec->initial_state, fp->plan.problem.z_des, {});
  // A re-solve for step 100 under thrust limits: from there the prediction flies it, not fp.
  Spec limited = *fp->spec;
  limited.controller.u_min = Vec2::Zero();
  limited.controller.u_max = Vec2::Constant(6.0);
  const auto pending = server::plan_flight(std::make_shared<const Spec>(limited), 1, 1, before.z[100], 100);
  const Trajectory after = simulate(model, pending->plan.policy, before.z[100], pending->plan.problem.z_des, {});
  EXPECT_NE(after.z[50], before.z[150]);  // the two plans part ways
  EXPECT_EQ(predict_state(*fp, fp->spec->initial_state, 0, 150, pending.get()), after.z[50]);
  EXPECT_EQ(predict_state(*fp, fp->spec->initial_state, 0, 100, pending.get()), before.z[100]);
  EXPECT_EQ(&flying_at(*fp, pending.get(), 99), fp.get());
  EXPECT_EQ(&flying_at(*fp, pending.get(), 100), pending.get());
}

TEST(FlightPlan, ALatePlanIsReAlignedToStartFromTheVehicle) {
  const auto fp = flip_plan();
  Vec6 z = fp->plan.z[60];
  z[kVx] += 0.3;  // the vehicle is not where the plan expected: a push while it was solved
  z[kTheta] -= 0.05;
  const auto late = server::realigned(*fp, z, 60);
  const Plan& p = late->plan;
  ASSERT_EQ(p.start_step, 60);
  ASSERT_EQ(p.policy.size(), fp->spec->horizon - 60);
  ASSERT_EQ(p.z.size(), p.u.size() + 1);
  EXPECT_EQ(p.z.front(), z);                   // never flown from a past state
  EXPECT_EQ(p.policy.K[0], fp->plan.policy.K[60]);  // the solver's gains, from step 60 on
  EXPECT_EQ(p.problem.z_des.front(), fp->plan.problem.z_des[60]);
  // The nominal it feeds back around is its own push-free flight from z: flying it changes nothing.
  const PlanarQuadrotor model(fp->spec->model);
  Vec6 x = z;
  for (int i = 0; i < p.policy.size(); ++i) {
    ASSERT_EQ(p.policy.z_ref[i], x) << "stage " << i;
    const Vec2 u = p.policy.control(i, x);
    EXPECT_EQ(u, p.u[i]);
    x = model.step(x, u);
  }
  EXPECT_EQ(x, p.z.back());
  // A plan that is on time is left as it is.
  EXPECT_EQ(server::realigned(*fp, fp->plan.z[0], 0)->plan.policy.z_ref, fp->plan.policy.z_ref);
}

}  // namespace
}  // namespace quadlab::test
