#pragma once
// A model wrapper that hides euler_step/euler_jacobians, so the solvers take their dense LqStage
// path: the oracle the closed-form Euler paths (iLQR, TV-LQR) are checked against.
#include "quadlab/model.hpp"

namespace quadlab::test {

struct DenseOnly {
  PlanarQuadrotor m;
  Vec6 step(const Vec6& z, const Vec2& u) const { return m.step(z, u); }
  Jacobians linearize(const Vec6& z, const Vec2& u) const { return m.linearize(z, u); }
};

}  // namespace quadlab::test
