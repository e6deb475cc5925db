#pragma once
// Time-varying LQR tracking (§3): linearise along the reference (z_des,n, u*), then one backward
// Riccati sweep in error coordinates z̄ = z − z_des,n, ū = u − u*. A reference that is not exactly
// flyable (the circle at θ = 0) leaves a defect c_n = F(z_des,n, u*) − z_des,n+1, which gives the
// affine term: ū = K_n z̄ + k_n. On the Euler quadrotor the sweep's stage provider forms each
// stage in closed form as the sweep reaches it (riccati.hpp, EulerLqStage); any other model
// gives the same sweep an array of dense stages.
#include <vector>

#include "quadlab/problem.hpp"
#include "quadlab/riccati.hpp"

namespace quadlab {

struct TvlqrSolution {
  std::vector<Mat26> K;  // N
  std::vector<Vec2> k;   // N
  bool ok = false;
};

template <class Dynamics>
TvlqrSolution tvlqr(const Dynamics& dynamics, const Problem& p) {
  const int N = p.horizon();
  Value V_N;
  V_N.Vxx = p.terminal_hessian();
  TvlqrSolution sol;
  sol.K.assign(N, Mat26::Zero());
  sol.k.assign(N, Vec2::Zero());
  // The Euler quadrotor: each stage's A, B and defect in closed form as the sweep reaches it.
  if constexpr (requires(const Dynamics& d, const Vec6& z, const Vec2& u, SinCos sc) {
                  d.is_euler();
                  d.euler_step(z, u, sc);
                  d.euler_jacobians(u, sc);
                }) {
    if (dynamics.is_euler()) {
      const Mat2 R = p.r.asDiagonal();
      const auto stage_at = [&](int n) {
        const SinCos sc = sincos_theta(p.z_des[n]);
        return EulerLqStage{.AB = dynamics.euler_jacobians(p.u_ref, sc), .q = p.q[n], .R = R, .affine = true,
                            .c = dynamics.euler_step(p.z_des[n], p.u_ref, sc) - p.z_des[n + 1]};
      };
      sol.ok = riccati_sweep(N, stage_at, V_N, 0.0, false, sol.K, sol.k).ok;
      return sol;
    }
  }
  std::vector<LqStage> stages(N);
  for (int n = 0; n < N; ++n) {
    LqStage& s = stages[n];
    const Jacobians J = dynamics.linearize(p.z_des[n], p.u_ref);
    s.A = J.A;
    s.B = J.B;
    s.c = dynamics.step(p.z_des[n], p.u_ref) - p.z_des[n + 1];
    s.q = p.q[n];
    s.R = p.r.asDiagonal();
  }
  sol.ok = riccati_sweep(stages, V_N, 0.0, false, sol.K, sol.k).ok;
  return sol;
}

}  // namespace quadlab
