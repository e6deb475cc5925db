#pragma once
// The one backward Riccati sweep that both TV-LQR tracking and iLQR's backward pass use.
// Each stage is a linear-quadratic problem in deviation coordinates (δz, δu):
//   stage cost  ½ δzᵀ diag(q) δz + lzᵀ δz + ½ δuᵀ R δu + luᵀ δu
//   dynamics    δz₊ = A δz + B δu + c      (c: the defect of a reference that is not flyable)
// and the sweep returns the affine policy δu = K δz + k at every stage.
#include <span>

#include "quadlab/box_qp.hpp"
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

// One step back from V at n+1 to V at n (in place). mu is the Levenberg–Marquardt term added to
// Quu. With `boxed`, k solves the box QP of Tassa et al. 2014 and K is zero on clamped controls;
// k's incoming value warm-starts that QP.
inline bool riccati_step(const LqStage& s, Value& V, double mu, bool boxed, Mat26& K, Vec2& k,
                         SweepResult& acc) {
  const Vec6 Vx_next = V.Vx + V.Vxx * s.c;
  Mat6 VxxA;
  VxxA.noalias() = V.Vxx * s.A;
  Mat62 VxxB;
  VxxB.noalias() = V.Vxx * s.B;
  Mat6 Qxx;
  Qxx.noalias() = s.A.transpose() * VxxA;
  Qxx.diagonal() += s.q;
  Mat62 Qxu;  // = Quxᵀ = Aᵀ Vxx B; Eigen multiplies 6×6 by 6×2 far faster than 2×6 by 6×6
  Qxu.noalias() = s.A.transpose() * VxxB;
  const Mat26 Qux = Qxu.transpose();
  Mat2 Quu = s.R;
  Quu.noalias() += s.B.transpose() * VxxB;
  Vec6 Qx = s.lz;
  Qx.noalias() += s.A.transpose() * Vx_next;
  Vec2 Qu = s.lu;
  Qu.noalias() += s.B.transpose() * Vx_next;

  Mat2 Quu_reg = Quu;
  Quu_reg.diagonal().array() += mu;
  if (!boxed) {
    Mat2 S_inv;
    if (!spd_inverse(Quu_reg, S_inv)) return false;
    k.noalias() = -S_inv * Qu;
    K.noalias() = -S_inv * Qux;
  } else {
    const BoxQpResult qp = box_qp(Quu_reg, Qu, s.du_min, s.du_max, k);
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
  // Qx + Quxᵀk − μKᵀk, and likewise Vxx = Qxx + QuxᵀK − μKᵀK: three fewer products per stage.
  V.Vx = Qx;
  V.Vx.noalias() += Qux.transpose() * k;
  V.Vxx = Qxx;
  V.Vxx.noalias() += Qux.transpose() * K;
  if (mu != 0.0) {
    V.Vx.noalias() -= mu * (K.transpose() * k);
    V.Vxx.noalias() -= mu * (K.transpose() * K);
  }
  V.Vxx = 0.5 * (V.Vxx + V.Vxx.transpose()).eval();  // keep it symmetric against round-off
  acc.dV_linear += k.dot(Qu);
  acc.dV_quadratic += 0.5 * k.dot(Quu * k);
  return true;
}

// The full sweep from the terminal value V_N back to stage 0, filling K[n], k[n] for n < N.
inline SweepResult riccati_sweep(std::span<const LqStage> stages, const Value& V_N, double mu, bool boxed,
                                 std::span<Mat26> K, std::span<Vec2> k) {
  SweepResult result;
  Value V = V_N;
  for (int n = static_cast<int>(stages.size()) - 1; n >= 0; --n) {
    if (!riccati_step(stages[n], V, mu, boxed, K[n], k[n], result)) {
      result.ok = false;
      result.failed_stage = n;
      return result;
    }
  }
  return result;
}

}  // namespace quadlab
