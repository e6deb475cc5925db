#pragma once
// The closed-loop law every controller reduces to: u_n = sat(u_ref,n + K_n (z − z_ref,n)).
// LQR: z_ref = z_des, u_ref = u*, K constant. TV-LQR: u_ref = u* + k_n. iLQR: the optimised
// trajectory and its gains. sat() is the rotors' thrust range. A stationary policy has one stage
// that every step uses: the LQR that holds a target once a plan's horizon has passed.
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
  bool stationary = false;  // stage 0 at every step

  int size() const { return static_cast<int>(K.size()); }

  Vec2 control(int n, const Vec6& z) const {
    const int i = stationary ? 0 : n;
    Vec2 u = u_ref[i];
    u.noalias() += K[i] * (z - z_ref[i]);
    return u.cwiseMax(u_min).cwiseMin(u_max);
  }
};

inline Policy stationary_policy(const Vec6& z_ref, const Vec2& u_ref, const Mat26& K, const Vec2& u_min,
                                const Vec2& u_max) {
  return Policy{{z_ref}, {u_ref}, {K}, u_min, u_max, true};
}

}  // namespace quadlab
