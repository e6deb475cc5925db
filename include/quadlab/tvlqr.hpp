#pragma once
// Time-varying LQR tracking (§3): linearise along the reference (z_des,n, u*), then one backward
// Riccati sweep in error coordinates z̄ = z − z_des,n, ū = u − u*. A reference that is not exactly
// flyable (the circle at θ = 0) leaves a defect c_n = F(z_des,n, u*) − z_des,n+1, which gives the
// affine term: ū = K_n z̄ + k_n.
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
  Value V_N;
  V_N.Vxx = p.q[N].asDiagonal();
  TvlqrSolution sol;
  sol.K.assign(N, Mat26::Zero());
  sol.k.assign(N, Vec2::Zero());
  sol.ok = riccati_sweep(stages, V_N, 0.0, false, sol.K, sol.k).ok;
  return sol;
}

}  // namespace quadlab
