#pragma once
// The closed-loop law every controller reduces to: u_n = sat(u_ref,n + K_n (z − z_ref,n)).
// LQR: z_ref = z_des, u_ref = u*, K constant. TV-LQR: u_ref = u* + k_n. iLQR: the optimised
// trajectory and its gains. sat() is the rotors' thrust range.
#include <cmath>
#include <vector>

#include "quadlab/types.hpp"

namespace quadlab {

struct Policy {
  std::vector<Vec6> z_ref;
  std::vector<Vec2> u_ref;
  std::vector<Mat26> K;
  Vec2 u_min = Vec2::Constant(-INFINITY);
  Vec2 u_max = Vec2::Constant(INFINITY);

  int size() const { return static_cast<int>(K.size()); }

  Vec2 control(int n, const Vec6& z) const {
    Vec2 u = u_ref[n];
    u.noalias() += K[n] * (z - z_ref[n]);
    return u.cwiseMax(u_min).cwiseMin(u_max);
  }
};

}  // namespace quadlab
