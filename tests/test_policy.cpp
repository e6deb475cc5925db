// The closed-loop law's saturation: u = sat(u_ref + K (z − z_ref)) clamps each rotor to its own
// [u_min, u_max], whichever component leaves the box and on whichever side (issue 30: clamping
// only u[0] passed every other suite).
#include <gtest/gtest.h>

#include <cmath>

#include "quadlab/policy.hpp"

namespace {

using namespace quadlab;

// A one-stage policy whose unsaturated output is u_ref exactly (K = 0), so the test picks u.
Policy policy_giving(const Vec2& u, const Vec2& u_min, const Vec2& u_max, bool stationary) {
  Policy p{{Vec6::Zero()}, {u}, {Mat26::Zero()}, u_min, u_max, stationary};
  return p;
}

TEST(Policy, EachRotorIsClampedToItsOwnBoxOnEitherSide) {
  const Vec2 lo(0.5, 1.0), hi(4.0, 6.0);
  struct Case {
    Vec2 raw, want;
  };
  const Case cases[] = {
      {Vec2(2.0, 3.0), Vec2(2.0, 3.0)},     // inside: unchanged
      {Vec2(-3.0, 3.0), Vec2(0.5, 3.0)},    // u1 below
      {Vec2(9.0, 3.0), Vec2(4.0, 3.0)},     // u1 above
      {Vec2(2.0, -3.0), Vec2(2.0, 1.0)},    // u2 below
      {Vec2(2.0, 9.0), Vec2(2.0, 6.0)},     // u2 above
      {Vec2(-3.0, 9.0), Vec2(0.5, 6.0)},    // both out, opposite sides
      {Vec2(9.0, -3.0), Vec2(4.0, 1.0)},
      {Vec2(5.0, 5.0), Vec2(4.0, 5.0)},     // the same value: in u2's box, above u1's
  };
  for (const bool stationary : {false, true}) {
    for (const Case& c : cases) {
      const Vec2 u = policy_giving(c.raw, lo, hi, stationary).control(0, Vec6::Zero());
      EXPECT_EQ(u(0), c.want(0)) << "u1 for raw (" << c.raw.transpose() << ")";
      EXPECT_EQ(u(1), c.want(1)) << "u2 for raw (" << c.raw.transpose() << ")";
    }
  }
}

TEST(Policy, TheFeedbackTermIsClampedTooAndTheDefaultBoxIsOpen) {
  Mat26 K = Mat26::Zero();
  K(0, kX) = 1.0;   // u1 grows with x
  K(1, kX) = -1.0;  // u2 falls with x
  Policy p{{Vec6::Zero()}, {Vec2(3.0, 3.0)}, {K}, Vec2(0.0, 0.0), Vec2(5.0, 5.0), true};
  Vec6 z = Vec6::Zero();
  z(kX) = 10.0;  // raw (13, −7)
  EXPECT_EQ(p.control(7, z), Vec2(5.0, 0.0));
  z(kX) = -10.0;  // raw (−7, 13)
  EXPECT_EQ(p.control(7, z), Vec2(0.0, 5.0));
  p.u_min = Vec2::Constant(-INFINITY);
  p.u_max = Vec2::Constant(INFINITY);
  EXPECT_EQ(p.control(7, z), Vec2(-7.0, 13.0));
}

}  // namespace
