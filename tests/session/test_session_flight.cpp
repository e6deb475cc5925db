// The live session's closed loop against a hand-written one: z_{n+1} = F(z_n, u_n) with
// u_n = sat(u* + K (z_n − z_des,n)) from the LQR about hover, plus the seeded pushes after step n.
#include "session_test_util.hpp"

#include "quadlab/lqr.hpp"
#include "quadlab/model.hpp"
#include "quadlab/plan.hpp"

namespace quadlab::test {
namespace {

// Hover with pushes every 3 steps and a short horizon, so both the plan and the hold law fly.
Spec short_hover() {
  Spec spec = *scenario_spec("hover");
  spec.horizon = 12;
  spec.initial_state << 0.3, 0.0, -0.2, 0.1, 0.05, 0.0;
  spec.disturbance = {true, 3, 0.5, 7};
  spec.controller.u_max = Vec2::Constant(3.2);  // saturates in the first steps from this offset
  return spec;
}

struct Expected {
  std::vector<Vec6> z;
  std::vector<Vec2> u;
};

// The study's LQR law by hand, for `steps` steps from the initial state.
Expected fly_by_hand(const Spec& spec, int steps) {
  const PlanarQuadrotor model(spec.model);
  const Jacobians J = model.linearize(Vec6::Zero(), model.hover());
  const LqrSolution lqr = solve_dare(J.A, J.B, spec.controller.Q.asDiagonal(), spec.controller.R.asDiagonal());
  Pushes pushes(spec.disturbance);
  Expected e;
  Vec6 z = spec.initial_state;
  for (int n = 0; n < steps; ++n) {
    const Vec6 target = spec.reference.target;  // hover: the setpoint, also z_des,N of the hold law
    const Vec2 u = (model.hover() + lqr.K * (z - target)).cwiseMax(spec.controller.u_min).cwiseMin(spec.controller.u_max);
    e.z.push_back(z);
    e.u.push_back(u);
    z = model.step(z, u);
    if (n % spec.disturbance.period_steps == 0) pushes.apply(z);
  }
  return e;
}

TEST(SessionFlight, StepsFlyTheLqrLawWithItsPushesThroughThePlanAndPastTheHorizon) {
  const Spec spec = short_hover();
  auto session = start_session(spec);
  StreamCursor cursor = pause_and_follow(*session);
  send(*session, SessionAction::reset);  // step 0 again, still paused
  read_batch(*session, cursor);
  constexpr int kSteps = 20;  // 12 planned, 8 on the hold law
  for (int i = 0; i < kSteps; ++i) send(*session, SessionAction::step);
  const StreamBatch batch = read_batch(*session, cursor);
  ASSERT_EQ(batch.steps.size(), std::size_t(kSteps));

  const Expected e = fly_by_hand(spec, kSteps);
  bool saturated = false;
  for (int n = 0; n < kSteps; ++n) {
    const auto& r = batch.steps[n];
    ASSERT_EQ(r.n, n);
    EXPECT_NEAR(r.t, n * spec.model.dt, 1e-12);
    EXPECT_LT((r.z - e.z[n]).cwiseAbs().maxCoeff(), 1e-9) << "step " << n;
    EXPECT_LT((r.u - e.u[n]).cwiseAbs().maxCoeff(), 1e-9) << "step " << n;
    saturated = saturated || (r.u.array() >= 3.2 - 1e-12).any();
  }
  EXPECT_TRUE(saturated) << "the case should exercise the thrust limit";
}

TEST(SessionFlight, APushCommandAddsItsImpulseAfterTheNextStep) {
  Spec spec = *scenario_spec("hover");
  auto session = start_session(spec);
  StreamCursor cursor = pause_and_follow(*session);
  send(*session, SessionAction::reset);
  send(*session, SessionAction::push, server::Vec3(0.5, -0.25, 1.0));
  send(*session, SessionAction::step);
  send(*session, SessionAction::step);
  const StreamBatch batch = read_batch(*session, cursor);
  ASSERT_EQ(batch.steps.size(), 2u);
  // From rest at hover the first step changes nothing; the impulse lands on z_1.
  const PlanarQuadrotor model(spec.model);
  Vec6 z1 = model.step(Vec6::Zero(), model.hover());
  z1[kVx] += 0.5;
  z1[kVy] -= 0.25;
  z1[kOmega] += 1.0;
  EXPECT_LT((batch.steps[1].z - z1).cwiseAbs().maxCoeff(), 1e-12);
}

}  // namespace
}  // namespace quadlab::test
