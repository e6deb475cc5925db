#pragma once
// The one backward Riccati sweep, riccati_sweep, that TV-LQR tracking and iLQR's backward pass
// both run. Each stage is a linear-quadratic problem in deviation coordinates (δz, δu):
//   stage cost  ½ δzᵀ diag(q) δz + lzᵀ δz + ½ δuᵀ R δu + luᵀ δu
//   dynamics    δz₊ = A δz + B δu + c      (c: the defect of a reference that is not flyable)
// and the sweep returns the affine policy δu = K δz + k at every stage. It asks a stage provider
// for each stage and takes one riccati_step per stage type: a dense LqStage (any A, B), or an
// EulerLqStage, the Euler quadrotor's A, B in closed form, which the caller forms as the sweep
// reaches it (no stage array). Both steps compute the same Q-function, gains and value update.
#include <span>

// The Euler step's AVX2 + FMA kernel, compiled where the build targets x86-64-v3 (and tested
// against the scalar step there). It agrees with the scalar step to a few ulps a step, not bit
// for bit, which moves the last printed digits of some results (README examples), so the sweep
// runs it only with QUADLAB_FAST_MATH_KERNELS defined (cmake -DQUADLAB_FAST_MATH_KERNELS=ON);
// by default it runs the exact scalar step.
#if defined(__AVX2__) && defined(__FMA__)
#include <immintrin.h>
#define QUADLAB_RICCATI_AVX2 1
#else
#define QUADLAB_RICCATI_AVX2 0
#endif
#if QUADLAB_RICCATI_AVX2 && defined(QUADLAB_FAST_MATH_KERNELS)
#define QUADLAB_RICCATI_USE_AVX2 1
#else
#define QUADLAB_RICCATI_USE_AVX2 0
#endif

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

// A stage on the Euler quadrotor: the LqStage fields with A, B in structured form. iLQR
// linearises about its own rollout (no defect); TV-LQR sets `affine` and the defect c.
struct EulerLqStage {
  EulerJacobians AB;
  Vec6 q = Vec6::Zero();
  Vec6 lz = Vec6::Zero();
  Mat2 R = Mat2::Identity();
  Vec2 lu = Vec2::Zero();
  Vec2 du_min = Vec2::Constant(-INFINITY);
  Vec2 du_max = Vec2::Constant(INFINITY);
  bool affine = false;  // c is non-zero
  Vec6 c = Vec6::Zero();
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

// The gain and value update shared by both stage types, from the Q-function with Qxu stored by
// columns (Qxu.col(i) = Qux.row(i)ᵀ). With S = Quu + μI the gain solves S k = −Qu, S K = −Qux
// (on the free rows; zero rows where clamped), so Tassa's Qx + KᵀQuu k + KᵀQu + Quxᵀk reduces
// exactly to Qx + (Qux − μK)ᵀk, and likewise Vxx = Qxx + (Qux − μK)ᵀK: Kᵀ and (Qux − μK)ᵀ are
// kept as 6×2 so that the update is twelve 6-vector multiply-adds.
// Qxx and Qx may be V's own members (the update is elementwise).
[[gnu::always_inline]] inline bool gains_and_value(const Mat6& Qxx, const Mat62& Qxu, const Mat2& Quu, const Vec6& Qx,
                                                   const Vec2& Qu, double mu, bool boxed, const Vec2& du_min,
                                                   const Vec2& du_max, Value& V, Mat26& K, Vec2& k,
                                                   SweepResult& acc) {
  Mat2 S = Quu;
  S(0, 0) += mu;
  S(1, 1) += mu;
  Mat62 Kt;  // Kᵀ
  Mat2 S_inv;
  if (!boxed) {
    if (!spd_inverse(S, S_inv)) return false;
    k = -(S_inv * Qu);
    Kt.col(0) = -(S_inv(0, 0) * Qxu.col(0) + S_inv(0, 1) * Qxu.col(1));
    Kt.col(1) = -(S_inv(1, 0) * Qxu.col(0) + S_inv(1, 1) * Qxu.col(1));
  } else {
    const BoxQpResult qp = box_qp(S, Qu, du_min, du_max, k);
    if (!qp.ok) return false;
    k = qp.x;
    if (qp.free[0] && qp.free[1] && spd_inverse(S, S_inv)) {
      Kt.col(0) = -(S_inv(0, 0) * Qxu.col(0) + S_inv(0, 1) * Qxu.col(1));
      Kt.col(1) = -(S_inv(1, 0) * Qxu.col(0) + S_inv(1, 1) * Qxu.col(1));
    } else {
      Kt.setZero();  // a clamped control does not respond to δz to first order
      for (int i = 0; i < 2; ++i)
        if (qp.free[i]) Kt.col(i) = -Qxu.col(i) / S(i, i);
    }
  }
  K = Kt.transpose();
  const Mat62 Wt = Qxu - mu * Kt;  // (Qux − μK)ᵀ
  V.Vx = Qx + Wt.col(0) * k[0] + Wt.col(1) * k[1];
  for (int j = 0; j < 6; ++j) V.Vxx.col(j) = Qxx.col(j) + Wt.col(0) * Kt(j, 0) + Wt.col(1) * Kt(j, 1);
  // Keep it symmetric against round-off: mirror the lower triangle (a copy, no arithmetic).
  for (int j = 1; j < 6; ++j)
    for (int i = 0; i < j; ++i) V.Vxx(i, j) = V.Vxx(j, i);
  acc.dV_linear += k.dot(Qu);
  acc.dV_quadratic += 0.5 * (k[0] * (Quu(0, 0) * k[0] + Quu(0, 1) * k[1]) + k[1] * (Quu(1, 0) * k[0] + Quu(1, 1) * k[1]));
  return true;
}

// One step back from V at n+1 to V at n (in place). mu is the Levenberg–Marquardt term added to
// Quu. With `boxed`, k solves the box QP of Tassa et al. 2014 and K is zero on clamped controls;
// k's incoming value warm-starts that QP. This is the dense stage (any A, B).
inline bool riccati_step(const LqStage& s, Value& V, double mu, bool boxed, Mat26& K, Vec2& k, SweepResult& acc) {
  QExpansion Q;
  expand(s, V, Q);
  Q.Qxx.diagonal() += s.q;
  Q.Quu += s.R;
  Q.Qx += s.lz;
  Q.Qu += s.lu;
  return gains_and_value(Q.Qxx, Q.Qxu, Q.Quu, Q.Qx, Q.Qu, mu, boxed, s.du_min, s.du_max, V, K, k, acc);
}

namespace detail {

// The Euler step's gains (riccati_step below): k and the rows K0, K1 of K from S = Quu + μI, Qu
// and the columns of Qxu. A positive definite S (the usual case) solves the box QP in closed form
// with the S⁻¹ that the gain then reuses; otherwise box_qp decides whether the free set alone is
// still convex.
[[gnu::always_inline]] inline bool euler_gains(const Mat2& S, double Qu0, double Qu1, const double (&Qxu0)[6],
                                               const double (&Qxu1)[6], bool boxed, const Vec2& du_min,
                                               const Vec2& du_max, Vec2& k, double (&K0)[6], double (&K1)[6]) {
  const Vec2 Qu(Qu0, Qu1);
  Mat2 S_inv;
  bool full = true;
  if (!boxed) {
    if (!spd_inverse(S, S_inv)) return false;
    k[0] = -(S_inv(0, 0) * Qu0 + S_inv(0, 1) * Qu1);
    k[1] = -(S_inv(1, 0) * Qu0 + S_inv(1, 1) * Qu1);
  } else {
    BoxQpResult qp;
    const bool convex = spd_inverse(S, S_inv);
    if (convex) {
      box_qp_convex(S, S_inv, Qu, du_min, du_max, qp);
    } else {
      qp = box_qp(S, Qu, du_min, du_max, k);
      if (!qp.ok) return false;
    }
    k = qp.x;
    full = qp.free[0] && qp.free[1] && convex;
    if (!full) {  // a clamped control does not respond to δz to first order
      const double f0 = qp.free[0] ? -1.0 / S(0, 0) : 0.0, f1 = qp.free[1] ? -1.0 / S(1, 1) : 0.0;
      for (int j = 0; j < 6; ++j) {
        K0[j] = f0 * Qxu0[j];
        K1[j] = f1 * Qxu1[j];
      }
    }
  }
  if (full) {
    for (int j = 0; j < 6; ++j) {
      K0[j] = -(S_inv(0, 0) * Qxu0[j] + S_inv(0, 1) * Qxu1[j]);
      K1[j] = -(S_inv(1, 0) * Qxu0[j] + S_inv(1, 1) * Qxu1[j]);
    }
  }
  return true;
}

// The Euler step's value update, in place in V; M = Vxx A by columns (M[j][i] = (Vxx A)(i, j)).
[[gnu::always_inline]] inline void euler_value(const EulerJacobians& J, const Vec6& q, const double (&M)[6][6],
                                               const double (&Qx)[6], const double (&Qxu0)[6],
                                               const double (&Qxu1)[6], double mu, const Vec2& k,
                                               const double (&K0)[6], const double (&K1)[6], Value& V) {
  const double h = J.dt, a1 = J.A_vx_theta, a2 = J.A_vy_theta;
  Mat6& P = V.Vxx;
  // Qxx = AᵀM + diag(q), the upper triangle: (AᵀM)(i, j) = M(i, j) + Σ A(k, i) M(k, j) over k ≠ i.
  const auto AtM = [&](int i, int j) {
    const double* m = M[j];
    switch (i) {
      case kVx: return m[kVx] + h * m[kX];
      case kVy: return m[kVy] + h * m[kY];
      case kTheta: return m[kTheta] + a1 * m[kVx] + a2 * m[kVy];
      case kOmega: return m[kOmega] + h * m[kTheta];
      default: return m[i];
    }
  };
  // Value update: Tassa's Qx + KᵀQuu k + KᵀQu + Quxᵀk reduces exactly to Qx + (Qux − μK)ᵀk, and
  // likewise Vxx = Qxx + (Qux − μK)ᵀK, computed on the upper triangle and mirrored.
  double W0[6], W1[6];
  for (int j = 0; j < 6; ++j) {
    W0[j] = Qxu0[j] - mu * K0[j];
    W1[j] = Qxu1[j] - mu * K1[j];
  }
  for (int i = 0; i < 6; ++i) V.Vx[i] = Qx[i] + W0[i] * k[0] + W1[i] * k[1];
  for (int j = 0; j < 6; ++j) {
    for (int i = 0; i <= j; ++i) {
      const double x = AtM(i, j) + (i == j ? q[i] : 0.0) + W0[i] * K0[j] + W1[i] * K1[j];
      P(i, j) = x;
      P(j, i) = x;
    }
  }
}

}  // namespace detail

// One step back on the Euler quadrotor, all products with A and B in closed form, in place in V.
// A = I + sparse: dt at (x, vx), (y, vy), (θ, ω) and A_vx_theta, A_vy_theta in column θ; B has
// the rows vx: (B_vx, B_vx), vy: (B_vy, B_vy), ω: (B_omega, −B_omega) (model.hpp,
// EulerJacobians). The caller forms the stage as the sweep reaches it.
//
// The scalar step (any x86-64; the AVX2 kernel below replaces it on x86-64-v3): every entry of V
// is written and read one double at a time. Mixing scalar writes with the 2-wide reads of Eigen's
// column expressions (the row operations of AᵀM, the mirrored triangle) stalled each stage on
// failed store-to-load forwarding.
namespace detail {
[[gnu::always_inline]] inline bool euler_step_scalar(const EulerLqStage& s, Value& V, double mu, bool boxed, Mat26& K,
                                                     Vec2& k, SweepResult& acc) {
  const EulerJacobians& J = s.AB;
  const Vec6 *c = s.affine ? &s.c : nullptr, &q = s.q, &lz = s.lz;
  const Mat2& R = s.R;
  const Vec2 &lu = s.lu, &du_min = s.du_min, &du_max = s.du_max;
  const double h = J.dt, a1 = J.A_vx_theta, a2 = J.A_vy_theta, bx = J.B_vx, by = J.B_vy, bw = J.B_omega;
  Mat6& P = V.Vxx;
  // Quu = BᵀP B + R, from the six entries of P that B touches.
  const double bb = bx * (bx * P(kVx, kVx) + 2.0 * by * P(kVx, kVy)) + by * by * P(kVy, kVy);
  const double bg = bw * (bx * P(kVx, kOmega) + by * P(kVy, kOmega));
  const double gg = bw * bw * P(kOmega, kOmega);
  const double Quu00 = bb + 2.0 * bg + gg + R(0, 0), Quu01 = bb - gg + R(0, 1), Quu10 = bb - gg + R(1, 0),
               Quu11 = bb - 2.0 * bg + gg + R(1, 1);
  // v = Vx + P c (the defect, TV-LQR only); Qx = Aᵀv + lz, Qu = Bᵀv + lu.
  double v[6];
  for (int i = 0; i < 6; ++i) v[i] = V.Vx[i];
  if (c)
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) v[i] += P(i, j) * (*c)[j];
  double Qx[6];
  for (int i = 0; i < 6; ++i) Qx[i] = v[i] + lz[i];
  Qx[kOmega] += h * v[kTheta];
  Qx[kTheta] += a1 * v[kVx] + a2 * v[kVy];
  Qx[kVy] += h * v[kY];
  Qx[kVx] += h * v[kX];
  const double bv = bx * v[kVx] + by * v[kVy], gv = bw * v[kOmega];
  const double Qu0 = bv + gv + lu[0], Qu1 = bv - gv + lu[1];
  // M = P A: column j of A is e_j plus its off-diagonal entries.
  double M[6][6];  // M[j][i] = (PA)(i, j), by columns
  for (int i = 0; i < 6; ++i) {
    M[kX][i] = P(i, kX);
    M[kY][i] = P(i, kY);
    M[kVx][i] = P(i, kVx) + h * P(i, kX);
    M[kVy][i] = P(i, kVy) + h * P(i, kY);
    M[kTheta][i] = P(i, kTheta) + a1 * P(i, kVx) + a2 * P(i, kVy);
    M[kOmega][i] = P(i, kOmega) + h * P(i, kTheta);
  }
  // Qxu = AᵀP B = Mᵀ B: Qxu(j, ·) = β ± γ with β = B_vx M(vx, j) + B_vy M(vy, j), γ = B_omega M(ω, j).
  double Qxu0[6], Qxu1[6];
  for (int j = 0; j < 6; ++j) {
    const double beta = bx * M[j][kVx] + by * M[j][kVy], gamma = bw * M[j][kOmega];
    Qxu0[j] = beta + gamma;
    Qxu1[j] = beta - gamma;
  }
  // Gains. With S = Quu + μI the gain solves S k = −Qu, S K = −Qux (on the free rows; zero rows
  // where clamped).
  Mat2 S;
  S << Quu00 + mu, Quu01, Quu10, Quu11 + mu;
  double K0[6], K1[6];
  if (!detail::euler_gains(S, Qu0, Qu1, Qxu0, Qxu1, boxed, du_min, du_max, k, K0, K1)) return false;
  detail::euler_value(J, q, M, Qx, Qxu0, Qxu1, mu, k, K0, K1, V);
  for (int j = 0; j < 6; ++j) {
    K(0, j) = K0[j];
    K(1, j) = K1[j];
  }
  acc.dV_linear += k[0] * Qu0 + k[1] * Qu1;
  acc.dV_quadratic += 0.5 * (k[0] * (Quu00 * k[0] + Quu01 * k[1]) + k[1] * (Quu10 * k[0] + Quu11 * k[1]));
  return true;
}

#if QUADLAB_RICCATI_AVX2
// The same step with the 6-vectors in registers, a 4-wide packet (x, vx, y, vy) and a 2-wide one
// (θ, ω): the scalar step spent half its ~440 instructions on moves and spills. Entries are
// computed by the scalar step's operations, in its order where that costs nothing; where GCC
// contracts the scalar code into FMAs depends on what it is inlined into, so the two agree to a
// few ulps a step, not to the bit (tests/test_riccati_kernels.cpp). Lanes a row operation leaves
// alone are blended through unchanged rather than multiplied by zero. The whole columns of V are
// written and read, so the next stage's loads forward from these stores. What bounds it now is
// the serial chain P_n+1 → Quu → 1/det → K → P_n (about 60 cycles), not the FMA ports.
namespace avx2 {

struct V6 {
  __m256d lo;  // x, vx, y, vy
  __m128d hi;  // θ, ω
};

[[gnu::always_inline]] inline V6 load6(const double* p) { return {_mm256_loadu_pd(p), _mm_loadu_pd(p + 4)}; }
[[gnu::always_inline]] inline void store6(double* p, const V6& v) {
  _mm256_storeu_pd(p, v.lo);
  _mm_storeu_pd(p + 4, v.hi);
}

// The rows x, vx, y, vy of Aᵀm: vx += h x, vy += h y (fma(h, m_x, m_vx), as the scalar step).
[[gnu::always_inline]] inline __m256d at_lo(__m256d m, __m256d h) {
  return _mm256_blend_pd(m, _mm256_fmadd_pd(h, _mm256_movedup_pd(m), m), 0b1010);
}
// The rows θ, ω of Aᵀm: θ + a1 vx + a2 vy and ω + h θ. a1h = (a1, h), a2 = (a2, a2).
[[gnu::always_inline]] inline __m128d at_hi(const V6& m, __m128d a1h, __m128d a2) {
  const __m128d m01 = _mm256_castpd256_pd128(m.lo), m23 = _mm256_extractf128_pd(m.lo, 1);
  const __m128d t = _mm_fmadd_pd(a1h, _mm_shuffle_pd(m01, m.hi, 0b01), m.hi);  // (θ + a1 vx, ω + h θ)
  return _mm_blend_pd(_mm_fmadd_pd(a2, _mm_unpackhi_pd(m23, m23), t), t, 0b10);
}

[[gnu::always_inline]] inline bool euler_step(const EulerLqStage& s, Value& V, double mu, bool boxed, Mat26& K,
                                              Vec2& k, SweepResult& acc) {
  const EulerJacobians& J = s.AB;
  const double h = J.dt, a1 = J.A_vx_theta, a2 = J.A_vy_theta, bx = J.B_vx, by = J.B_vy, bw = J.B_omega;
  double* const P = V.Vxx.data();  // column j at P + 6 j
  const auto p = [P](int i, int j) { return P[6 * j + i]; };
  // Quu, v, Qx and Qu exactly as the scalar step (a few dozen scalar flops).
  const double bb = bx * (bx * p(kVx, kVx) + 2.0 * by * p(kVx, kVy)) + by * by * p(kVy, kVy);
  const double bg = bw * (bx * p(kVx, kOmega) + by * p(kVy, kOmega));
  const double gg = bw * bw * p(kOmega, kOmega);
  const double Quu00 = bb + 2.0 * bg + gg + s.R(0, 0), Quu01 = bb - gg + s.R(0, 1), Quu10 = bb - gg + s.R(1, 0),
               Quu11 = bb - 2.0 * bg + gg + s.R(1, 1);
  double v[6];
  for (int i = 0; i < 6; ++i) v[i] = V.Vx[i];
  if (s.affine)
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) v[i] += p(i, j) * s.c[j];
  double Qx[6];
  for (int i = 0; i < 6; ++i) Qx[i] = v[i] + s.lz[i];
  Qx[kOmega] += h * v[kTheta];
  Qx[kTheta] += a1 * v[kVx] + a2 * v[kVy];
  Qx[kVy] += h * v[kY];
  Qx[kVx] += h * v[kX];
  const double bv = bx * v[kVx] + by * v[kVy], gv = bw * v[kOmega];
  const double Qu0 = bv + gv + s.lu[0], Qu1 = bv - gv + s.lu[1];

  const __m256d hv = _mm256_set1_pd(h);
  const __m128d a1h = _mm_setr_pd(a1, h), a2v = _mm_set1_pd(a2);
  const V6 P0 = load6(P), P1 = load6(P + 6), P2 = load6(P + 12), P3 = load6(P + 18), P4 = load6(P + 24),
           P5 = load6(P + 30);
  const auto at = [&](const V6& m) { return V6{at_lo(m.lo, hv), at_hi(m, a1h, a2v)}; };
  // Qxu = AᵀP B: with P symmetric, row i of M = PA is Aᵀ (column i of P), so
  // Qxu(j, ·) = β ± γ, β = B_vx M(vx, j) + B_vy M(vy, j), γ = B_omega M(ω, j), over j at once.
  const V6 R1 = at(P1), R3 = at(P3), R5 = at(P5);
  const __m256d bxv = _mm256_set1_pd(bx), byv = _mm256_set1_pd(by), bwv = _mm256_set1_pd(bw);
  // GCC contracts the scalar a·b + c·d as fma(c, d, a·b): so do these.
  const __m256d beta_lo = _mm256_fmadd_pd(byv, R3.lo, _mm256_mul_pd(bxv, R1.lo));
  const __m128d beta_hi = _mm_fmadd_pd(_mm256_castpd256_pd128(byv), R3.hi, _mm_mul_pd(_mm256_castpd256_pd128(bxv), R1.hi));
  const V6 Qxu0{_mm256_fmadd_pd(bwv, R5.lo, beta_lo), _mm_fmadd_pd(_mm256_castpd256_pd128(bwv), R5.hi, beta_hi)};
  const V6 Qxu1{_mm256_fnmadd_pd(bwv, R5.lo, beta_lo), _mm_fnmadd_pd(_mm256_castpd256_pd128(bwv), R5.hi, beta_hi)};

  // Gains: k and the coefficients of K's rows in the columns of Qxu (euler_gains' cases).
  Mat2 S;
  S << Quu00 + mu, Quu01, Quu10, Quu11 + mu;
  Mat2 S_inv;
  bool full = true;
  double f0 = 0.0, f1 = 0.0;
  if (!boxed) {
    if (!spd_inverse(S, S_inv)) return false;
    k[0] = -(S_inv(0, 0) * Qu0 + S_inv(0, 1) * Qu1);
    k[1] = -(S_inv(1, 0) * Qu0 + S_inv(1, 1) * Qu1);
  } else {
    const Vec2 Qu(Qu0, Qu1);
    BoxQpResult qp;
    const bool convex = spd_inverse(S, S_inv);
    if (convex) {
      box_qp_convex(S, S_inv, Qu, s.du_min, s.du_max, qp);
    } else {
      qp = box_qp(S, Qu, s.du_min, s.du_max, k);
      if (!qp.ok) return false;
    }
    k = qp.x;
    full = qp.free[0] && qp.free[1] && convex;
    if (!full) {  // a clamped control does not respond to δz to first order
      f0 = qp.free[0] ? -1.0 / S(0, 0) : 0.0;
      f1 = qp.free[1] ? -1.0 / S(1, 1) : 0.0;
    }
  }
  V6 K0, K1;
  if (full) {
    // K = −S⁻¹ Qux as −adj(S) Qux / det(S): the adjugate's products do not wait for the
    // division, which is on the sweep's serial chain (P_n+1 → S → 1/det → K → P_n).
    const double b = 0.5 * (S(0, 1) + S(1, 0)), det = S(0, 0) * S(1, 1) - b * b;
    const __m256d nid = _mm256_set1_pd(-(1.0 / det)), bv4 = _mm256_set1_pd(b), av = _mm256_set1_pd(S(0, 0)),
                  dv = _mm256_set1_pd(S(1, 1));
    const auto lo = [](__m256d x) { return _mm256_castpd256_pd128(x); };
    K0 = {_mm256_mul_pd(nid, _mm256_fmsub_pd(dv, Qxu0.lo, _mm256_mul_pd(bv4, Qxu1.lo))),
          _mm_mul_pd(lo(nid), _mm_fmsub_pd(lo(dv), Qxu0.hi, _mm_mul_pd(lo(bv4), Qxu1.hi)))};
    K1 = {_mm256_mul_pd(nid, _mm256_fmsub_pd(av, Qxu1.lo, _mm256_mul_pd(bv4, Qxu0.lo))),
          _mm_mul_pd(lo(nid), _mm_fmsub_pd(lo(av), Qxu1.hi, _mm_mul_pd(lo(bv4), Qxu0.hi)))};
  } else {
    const __m256d g0 = _mm256_set1_pd(f0), g1 = _mm256_set1_pd(f1);
    K0 = {_mm256_mul_pd(g0, Qxu0.lo), _mm_mul_pd(_mm256_castpd256_pd128(g0), Qxu0.hi)};
    K1 = {_mm256_mul_pd(g1, Qxu1.lo), _mm_mul_pd(_mm256_castpd256_pd128(g1), Qxu1.hi)};
  }
  // K (2×6 by columns) interleaves the two rows.
  {
    const __m256d e = _mm256_unpacklo_pd(K0.lo, K1.lo), o = _mm256_unpackhi_pd(K0.lo, K1.lo);
    double* Kd = K.data();
    _mm256_storeu_pd(Kd, _mm256_permute2f128_pd(e, o, 0x20));
    _mm256_storeu_pd(Kd + 4, _mm256_permute2f128_pd(e, o, 0x31));
    _mm_storeu_pd(Kd + 8, _mm_unpacklo_pd(K0.hi, K1.hi));
    _mm_storeu_pd(Kd + 10, _mm_unpackhi_pd(K0.hi, K1.hi));
  }

  // Value update: Vx = Qx + (Qux − μK)ᵀk, Vxx = AᵀPA + diag(q) + (Qux − μK)ᵀK (euler_value).
  const __m256d muv = _mm256_set1_pd(mu);
  const __m128d mu2 = _mm256_castpd256_pd128(muv);
  const V6 W0{_mm256_fnmadd_pd(muv, K0.lo, Qxu0.lo), _mm_fnmadd_pd(mu2, K0.hi, Qxu0.hi)};
  const V6 W1{_mm256_fnmadd_pd(muv, K1.lo, Qxu1.lo), _mm_fnmadd_pd(mu2, K1.hi, Qxu1.hi)};
  {
    const __m256d k0 = _mm256_set1_pd(k[0]), k1 = _mm256_set1_pd(k[1]);
    const __m256d qx_lo = _mm256_setr_pd(Qx[0], Qx[1], Qx[2], Qx[3]);
    const __m128d qx_hi = _mm_setr_pd(Qx[4], Qx[5]);
    store6(V.Vx.data(), {_mm256_fmadd_pd(W1.lo, k1, _mm256_fmadd_pd(W0.lo, k0, qx_lo)),
                         _mm_fmadd_pd(W1.hi, _mm256_castpd256_pd128(k1),
                                      _mm_fmadd_pd(W0.hi, _mm256_castpd256_pd128(k0), qx_hi))});
  }
  // Column j of Qxx + W Kᵀ (upper triangle wanted): Aᵀ(PA e_j), plus q_j at row j (+0.0
  // elsewhere, as the scalar step adds), plus W0 K0_j + W1 K1_j.
  const __m256d q_lo = _mm256_loadu_pd(s.q.data()), zero = _mm256_setzero_pd();
  const __m128d q_hi = _mm_loadu_pd(s.q.data() + 4);
  // Entry j of a 6-vector in every lane, in registers (a store and reload would put a
  // store-to-load forwarding on the sweep's serial chain).
  const auto bcast = [](const V6& x, int j) {
    switch (j) {
      case 0: return _mm256_permute4x64_pd(x.lo, 0x00);
      case 1: return _mm256_permute4x64_pd(x.lo, 0x55);
      case 2: return _mm256_permute4x64_pd(x.lo, 0xAA);
      case 3: return _mm256_permute4x64_pd(x.lo, 0xFF);
      case 4: return _mm256_broadcastsd_pd(x.hi);
      default: return _mm256_broadcastsd_pd(_mm_unpackhi_pd(x.hi, x.hi));
    }
  };
  const auto col_lo = [&](__m256d m, __m256d qe, int j) {
    const __m256d x = _mm256_add_pd(at_lo(m, hv), qe);
    return _mm256_fmadd_pd(W1.lo, bcast(K1, j), _mm256_fmadd_pd(W0.lo, bcast(K0, j), x));
  };
  const auto col_hi = [&](const V6& m, __m128d qe, int j) {
    const __m128d x = _mm_add_pd(at_hi(m, a1h, a2v), qe);
    return _mm_fmadd_pd(W1.hi, _mm256_castpd256_pd128(bcast(K1, j)), _mm_fmadd_pd(W0.hi, _mm256_castpd256_pd128(bcast(K0, j)), x));
  };
  // M = PA by columns: e_j plus A's off-diagonal entries in column j.
  const __m256d M1 = _mm256_fmadd_pd(hv, P0.lo, P1.lo), M3 = _mm256_fmadd_pd(hv, P2.lo, P3.lo);
  const V6 M4{_mm256_fmadd_pd(_mm256_set1_pd(a2), P3.lo, _mm256_fmadd_pd(_mm256_set1_pd(a1), P1.lo, P4.lo)),
              _mm_fmadd_pd(a2v, P3.hi, _mm_fmadd_pd(_mm_set1_pd(a1), P1.hi, P4.hi))};
  const V6 M5{_mm256_fmadd_pd(hv, P4.lo, P5.lo), _mm_fmadd_pd(_mm256_castpd256_pd128(hv), P4.hi, P5.hi)};
  // Columns 0–3 need only their rows 0–3 (the rest is the mirror of columns 4, 5).
  const __m256d L0 = col_lo(P0.lo, _mm256_blend_pd(zero, q_lo, 0b0001), 0);
  const __m256d L1 = col_lo(M1, _mm256_blend_pd(zero, q_lo, 0b0010), 1);
  const __m256d L2 = col_lo(P2.lo, _mm256_blend_pd(zero, q_lo, 0b0100), 2);
  const __m256d L3 = col_lo(M3, _mm256_blend_pd(zero, q_lo, 0b1000), 3);
  const __m128d zero2 = _mm_setzero_pd();
  const __m256d L4 = col_lo(M4.lo, zero, 4), L5 = col_lo(M5.lo, zero, 5);
  const __m128d H4 = col_hi(M4, _mm_blend_pd(zero2, q_hi, 0b01), 4), H5 = col_hi(M5, _mm_blend_pd(zero2, q_hi, 0b10), 5);
  // Mirror the upper triangle: column j below its diagonal is row j above it.
  const __m256d t0 = _mm256_unpacklo_pd(L0, L1), t1 = _mm256_unpackhi_pd(L0, L1), t2 = _mm256_unpacklo_pd(L2, L3),
                t3 = _mm256_unpackhi_pd(L2, L3);
  const __m256d T0 = _mm256_permute2f128_pd(t0, t2, 0x20), T1 = _mm256_permute2f128_pd(t1, t3, 0x20),
                T2 = _mm256_permute2f128_pd(t0, t2, 0x31);
  const __m256d u = _mm256_unpacklo_pd(L4, L5), w = _mm256_unpackhi_pd(L4, L5);
  store6(P, {_mm256_blend_pd(L0, T0, 0b1110), _mm256_castpd256_pd128(u)});
  store6(P + 6, {_mm256_blend_pd(L1, T1, 0b1100), _mm256_castpd256_pd128(w)});
  store6(P + 12, {_mm256_blend_pd(L2, T2, 0b1000), _mm256_extractf128_pd(u, 1)});
  store6(P + 18, {L3, _mm256_extractf128_pd(w, 1)});
  store6(P + 24, {L4, _mm_unpacklo_pd(H4, H5)});
  store6(P + 30, {L5, H5});
  acc.dV_linear += k[0] * Qu0 + k[1] * Qu1;
  acc.dV_quadratic += 0.5 * (k[0] * (Quu00 * k[0] + Quu01 * k[1]) + k[1] * (Quu10 * k[0] + Quu11 * k[1]));
  return true;
}

}  // namespace avx2
#endif
}  // namespace detail

// The Euler step: the scalar step, or with QUADLAB_FAST_MATH_KERNELS on x86-64-v3 the AVX2 kernel.
[[gnu::always_inline]] inline bool riccati_step(const EulerLqStage& s, Value& V, double mu, bool boxed, Mat26& K,
                                                Vec2& k, SweepResult& acc) {
#if QUADLAB_RICCATI_USE_AVX2
  return detail::avx2::euler_step(s, V, mu, boxed, K, k, acc);
#else
  return detail::euler_step_scalar(s, V, mu, boxed, K, k, acc);
#endif
}

// The sweep from the terminal value V_N back to stage 0, filling K[n], k[n] for n < N. The stage
// provider stage_at(n) returns stage n: an LqStage from an array, or an EulerLqStage formed on
// the fly. Always inlined, like the two hand-written loops it replaced: the provider's arithmetic
// then meets the step's as it did there (the same FMA contractions under -march=x86-64-v3, so the
// same results bit for bit), and an EulerLqStage stays in registers.
template <class StageAt>
[[gnu::always_inline]] inline SweepResult riccati_sweep(int N, StageAt&& stage_at, const Value& V_N, double mu,
                                                        bool boxed, std::span<Mat26> K, std::span<Vec2> k) {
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
