#pragma once
// The one backward Riccati sweep that both TV-LQR tracking and iLQR's backward pass use.
// Each stage is a linear-quadratic problem in deviation coordinates (δz, δu):
//   stage cost  ½ δzᵀ diag(q) δz + lzᵀ δz + ½ δuᵀ R δu + luᵀ δu
//   dynamics    δz₊ = A δz + B δu + c      (c: the defect of a reference that is not flyable)
// and the sweep returns the affine policy δu = K δz + k at every stage.
#include <span>

#include "quadlab/box_qp.hpp"
#include "quadlab/model.hpp"
#include "quadlab/types.hpp"

namespace quadlab {

struct LqStage {
  Mat6 A = Mat6::Identity();
  Mat62 B = Mat62::Zero();
  Vec6 c = Vec6::Zero();
  Vec6 q = Vec6::Zero();  // diagonal of the state Hessian Q_n
  Vec6 lz = Vec6::Zero();
  Mat2 R = Mat2::Identity();
  Vec2 lu = Vec2::Zero();
  Vec2 du_min = Vec2::Constant(-INFINITY);  // box on δu, used only by a boxed sweep
  Vec2 du_max = Vec2::Constant(INFINITY);
};

// Quadratic value function V(δz) = ½ δzᵀ Vxx δz + Vxᵀ δz (constant dropped).
struct Value {
  Vec6 Vx = Vec6::Zero();
  Mat6 Vxx = Mat6::Zero();
};

struct SweepResult {
  bool ok = true;         // false: Quu + μI was not positive definite at failed_stage
  int failed_stage = -1;
  double dV_linear = 0.0;     // Σ kᵀQu: the expected cost change is α dV_linear + α² dV_quadratic
  double dV_quadratic = 0.0;  // Σ ½ kᵀQuu k
};

// A stage of iLQR on the Euler quadrotor: the LqStage fields with A, B in structured form and no
// defect (iLQR linearises about its own rollout, so c = 0).
struct EulerLqStage {
  EulerJacobians AB;
  Vec6 q = Vec6::Zero();
  Vec6 lz = Vec6::Zero();
  Mat2 R = Mat2::Identity();
  Vec2 lu = Vec2::Zero();
  Vec2 du_min = Vec2::Constant(-INFINITY);
  Vec2 du_max = Vec2::Constant(INFINITY);
};

// The dynamics part of the stage's Q-function, from V at n+1:
//   Qxx = AᵀVxxA, Qxu = AᵀVxxB, Quu = BᵀVxxB, Qx = Aᵀv, Qu = Bᵀv,  v = Vx + Vxx c.
struct QExpansion {
  Mat6 Qxx;
  Mat62 Qxu;
  Mat2 Quu;
  Vec6 Qx;
  Vec2 Qu;
};

inline void expand(const LqStage& s, const Value& V, QExpansion& Q) {
  const Vec6 v = V.Vx + V.Vxx * s.c;
  Mat6 VxxA;
  VxxA.noalias() = V.Vxx * s.A;
  Mat62 VxxB;
  VxxB.noalias() = V.Vxx * s.B;
  Q.Qxx.noalias() = s.A.transpose() * VxxA;
  Q.Qxu.noalias() = s.A.transpose() * VxxB;  // Eigen multiplies 6×6 by 6×2 far faster than 2×6 by 6×6
  Q.Quu.noalias() = s.B.transpose() * VxxB;
  Q.Qx.noalias() = s.A.transpose() * v;
  Q.Qu.noalias() = s.B.transpose() * v;
}

// Right-multiplication by the structured A adds scaled columns: (MA).col(j) = M.col(j) + Σᵢ A(i,j) M.col(i)
// over the off-diagonal A(i,j). Columns ω, θ, vy, vx in that order, so every source column is unchanged.
inline void times_A(const EulerJacobians& J, Mat6& M) {
  M.col(kOmega) += J.dt * M.col(kTheta);
  M.col(kTheta) += J.A_vx_theta * M.col(kVx) + J.A_vy_theta * M.col(kVy);
  M.col(kVy) += J.dt * M.col(kY);
  M.col(kVx) += J.dt * M.col(kX);
}

// Closed-form products for the Euler quadrotor (model.hpp, EulerJacobians). With B = [β + γ, β − γ],
// β = B_vx e_vx + B_vy e_vy, γ = B_omega e_ω, every product with B is two sparse dot products.
inline void expand(const EulerLqStage& s, const Value& V, QExpansion& Q) {
  const EulerJacobians& J = s.AB;
  const Mat6& P = V.Vxx;
  Mat6 PA = P;
  times_A(J, PA);
  Q.Qxx = PA.transpose();  // = AᵀP, as P is symmetric
  const Vec6 AtPb = J.B_vx * Q.Qxx.col(kVx) + J.B_vy * Q.Qxx.col(kVy);  // AᵀPβ
  const Vec6 AtPg = J.B_omega * Q.Qxx.col(kOmega);                      // AᵀPγ
  Q.Qxu.col(0) = AtPb + AtPg;
  Q.Qxu.col(1) = AtPb - AtPg;
  times_A(J, Q.Qxx);  // AᵀPA
  const double bb = J.B_vx * (J.B_vx * P(kVx, kVx) + 2.0 * J.B_vy * P(kVx, kVy)) + J.B_vy * J.B_vy * P(kVy, kVy);
  const double bg = J.B_omega * (J.B_vx * P(kVx, kOmega) + J.B_vy * P(kVy, kOmega));
  const double gg = J.B_omega * J.B_omega * P(kOmega, kOmega);
  Q.Quu << bb + 2.0 * bg + gg, bb - gg, bb - gg, bb - 2.0 * bg + gg;
  const Vec6& v = V.Vx;  // Aᵀv: the transpose of times_A, on rows
  Q.Qx = v;
  Q.Qx[kOmega] += J.dt * v[kTheta];
  Q.Qx[kTheta] += J.A_vx_theta * v[kVx] + J.A_vy_theta * v[kVy];
  Q.Qx[kVy] += J.dt * v[kY];
  Q.Qx[kVx] += J.dt * v[kX];
  const double bv = J.B_vx * v[kVx] + J.B_vy * v[kVy], gv = J.B_omega * v[kOmega];
  Q.Qu << bv + gv, bv - gv;
}

// One step back from V at n+1 to V at n (in place). mu is the Levenberg–Marquardt term added to
// Quu. With `boxed`, k solves the box QP of Tassa et al. 2014 and K is zero on clamped controls;
// k's incoming value warm-starts that QP. Stage is LqStage (dense A, B) or EulerLqStage.
template <class Stage>
inline bool riccati_step(const Stage& s, Value& V, double mu, bool boxed, Mat26& K, Vec2& k, SweepResult& acc) {
  QExpansion Q;
  expand(s, V, Q);
  Q.Qxx.diagonal() += s.q;
  Q.Quu += s.R;
  Q.Qx += s.lz;
  Q.Qu += s.lu;
  const Mat26 Qux = Q.Qxu.transpose();

  Mat2 Quu_reg = Q.Quu;
  Quu_reg.diagonal().array() += mu;
  if (!boxed) {
    Mat2 S_inv;
    if (!spd_inverse(Quu_reg, S_inv)) return false;
    k.noalias() = -S_inv * Q.Qu;
    K.noalias() = -S_inv * Qux;
  } else {
    const BoxQpResult qp = box_qp(Quu_reg, Q.Qu, s.du_min, s.du_max, k);
    if (!qp.ok) return false;
    k = qp.x;
    Mat2 S_inv;
    if (qp.free[0] && qp.free[1] && spd_inverse(Quu_reg, S_inv)) {
      K.noalias() = -S_inv * Qux;
    } else {
      K.setZero();  // a clamped control does not respond to δz to first order
      for (int i = 0; i < 2; ++i)
        if (qp.free[i]) K.row(i) = -Qux.row(i) / Quu_reg(i, i);
    }
  }

  // Value update. With S = Quu + μI the gain solves S k = −Qu, S K = −Qux (on the free rows;
  // zero rows where clamped), so Tassa's Qx + KᵀQuu k + KᵀQu + Quxᵀk reduces exactly to
  // Qx + (Qux − μK)ᵀk, and likewise Vxx = Qxx + (Qux − μK)ᵀK: one 6×2·2×6 product per stage.
  const Mat26 W = Qux - mu * K;
  V.Vx = Q.Qx;
  V.Vx.noalias() += W.transpose() * k;
  V.Vxx = Q.Qxx;
  V.Vxx.noalias() += W.transpose() * K;
  // Keep it symmetric against round-off: mirror the lower triangle (a copy, no arithmetic).
  V.Vxx.template triangularView<Eigen::StrictlyUpper>() = V.Vxx.transpose();
  acc.dV_linear += k.dot(Q.Qu);
  acc.dV_quadratic += 0.5 * k.dot(Q.Quu * k);
  return true;
}

// The full sweep from the terminal value V_N back to stage 0, filling K[n], k[n] for n < N.
// stage_at(n) returns stage n (an LqStage from an array, or an EulerLqStage built on the fly).
template <class StageAt>
inline SweepResult riccati_sweep(int N, StageAt&& stage_at, const Value& V_N, double mu, bool boxed,
                                 std::span<Mat26> K, std::span<Vec2> k) {
  SweepResult result;
  Value V = V_N;
  for (int n = N - 1; n >= 0; --n) {
    if (!riccati_step(stage_at(n), V, mu, boxed, K[n], k[n], result)) {
      result.ok = false;
      result.failed_stage = n;
      return result;
    }
  }
  return result;
}

inline SweepResult riccati_sweep(std::span<const LqStage> stages, const Value& V_N, double mu, bool boxed,
                                 std::span<Mat26> K, std::span<Vec2> k) {
  return riccati_sweep(
      static_cast<int>(stages.size()), [&](int n) -> const LqStage& { return stages[n]; }, V_N, mu, boxed, K, k);
}

}  // namespace quadlab
