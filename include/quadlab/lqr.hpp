#pragma once
// Infinite-horizon discrete LQR: solve the DARE  P = Q + AᵀPA − AᵀPB (BᵀPB + R)⁻¹ BᵀPA  and return
// K = −(BᵀPB + R)⁻¹BᵀPA (the study's sign, §2.3), so that ū = K z̄ and z̄₊ = (A + BK) z̄.
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <array>
#include <cmath>
#include <complex>

#include "quadlab/types.hpp"

namespace quadlab {

struct LqrSettings {
  double tolerance = 1e-12;   // stop once ‖P_{k+1} − P_k‖ ≤ tolerance · ‖P_{k+1}‖, or is bounded so (below)
  int max_iterations = 100;   // doubling steps; each squares the contraction, so ~20 suffice
};

struct LqrSolution {
  Mat26 K = Mat26::Zero();
  Mat6 P = Mat6::Zero();
  std::array<std::complex<double>, 6> eigenvalues{};  // of the closed loop A + BK
  double spectral_radius = 0.0;
  bool converged = false;
  int iterations = 0;
  double residual = 0.0;  // max-abs DARE residual at the returned P
};

// S⁻¹ X for a symmetric positive definite 2×2 S, in closed form. Eigen's LLT sends a 2×6 right-hand
// side through its general blocked triangular solver, which cost more than the arithmetic.
inline Mat26 solve2(const Mat2& S, const Mat26& X) {
  Mat2 S_inv;
  if (!spd_inverse(S, S_inv)) return S.llt().solve(X);  // not PD: LLT's answer, as before
  return S_inv * X;
}

// DARE residual  Q + AᵀPA − AᵀPB (BᵀPB + R)⁻¹ BᵀPA − P  (zero at the solution).
inline Mat6 dare_residual(const Mat6& A, const Mat62& B, const Mat6& Q, const Mat2& R, const Mat6& P) {
  const Mat26 BtPA = B.transpose() * P * A;
  const Mat2 S = R + B.transpose() * P * B;
  return Q + A.transpose() * P * A - BtPA.transpose() * solve2(S, BtPA) - P;
}

// The gain for a given P.
inline Mat26 lqr_gain(const Mat6& A, const Mat62& B, const Mat2& R, const Mat6& P) {
  const Mat2 S = R + B.transpose() * P * B;
  return -solve2(S, B.transpose() * P * A);
}

using Mat12x6 = Eigen::Matrix<double, 12, 6>;

// Solves Wᵀ Xᵀ = Tᵀ in place (so X = W⁻¹ [R1 R2] for T = [R1ᵀ; R2ᵀ]), given Wt = Wᵀ, by Gaussian
// elimination with partial pivoting in fixed-size loops. On the transposes every row operation
// runs on contiguous columns, twelve entries of T at once (three 4-wide multiply-adds on
// x86-64-v3). Eigen's PartialPivLU::solve sends 6×6 right-hand sides through its general blocked
// triangular solver and packing kernels, which took most of the DARE's time.
inline bool solve6_transposed(Mat6 Wt, Mat12x6& T) {
  double inv[6];
  for (int c = 0; c < 6; ++c) {
    int piv = c;
    for (int r = c + 1; r < 6; ++r)
      if (std::abs(Wt(c, r)) > std::abs(Wt(c, piv))) piv = r;
    if (!(Wt(c, piv) != 0.0)) return false;
    if (piv != c) {
      Wt.col(c).swap(Wt.col(piv));
      T.col(c).swap(T.col(piv));
    }
    inv[c] = 1.0 / Wt(c, c);  // the pivot is final here: back substitution reuses it
    for (int r = c + 1; r < 6; ++r) {
      const double f = Wt(c, r) * inv[c];
      Wt.col(r) -= f * Wt.col(c);  // entries above c are L's, never read again: whole columns vectorise
      T.col(r) -= f * T.col(c);
    }
  }
  for (int c = 5; c >= 0; --c) {
    T.col(c) *= inv[c];
    for (int r = 0; r < c; ++r) T.col(r) -= Wt(c, r) * T.col(c);
  }
  return true;
}

// Structure-preserving doubling (Chu, Fan, Lin 2005): iterates A_k, G_k, H_k with H_k → P,
// squaring the closed-loop contraction each step. The plain Riccati recursion needs thousands of
// steps at dt = 0.01, where the closed-loop poles sit near 1.
inline LqrSolution solve_dare(const Mat6& A, const Mat62& B, const Mat6& Q, const Mat2& R,
                              const LqrSettings& settings = {}) {
  LqrSolution s;
  // G and H are symmetric (to rounding: the steps' products are not symmetrised), so
  // Wᵀ = (I + G H)ᵀ = I + H G and Gᵀ = G: the solve works on transposes without transposing
  // anything but A_k. P is symmetrised once, at the end.
  Mat6 Ak = A;
  Mat6 G = B * solve2(R, B.transpose());
  G = 0.5 * (G + G.transpose()).eval();
  Mat6 H = 0.5 * (Q + Q.transpose());
  Mat12x6 T;
  for (s.iterations = 1; s.iterations <= settings.max_iterations; ++s.iterations) {
    T.topRows<6>() = Ak.transpose();
    T.bottomRows<6>() = G;
    Mat6 Wt = H * G;
    Wt.diagonal().array() += 1.0;
    if (!solve6_transposed(Wt, T)) {  // T becomes [WAᵀ; WGᵀ]: WA = W⁻¹A_k, WG = W⁻¹G_k
      H.setConstant(NAN);  // singular: reported below as not converged
      break;
    }
    const auto WA = T.topRows<6>().transpose();
    const auto WG = T.bottomRows<6>().transpose();
    // [A_k; A_kᵀH] WA as one 12-row product: 12-row columns take 4-wide packets where 6-row ones
    // take 2-wide (the same arithmetic, element by element).
    Mat12x6 L;
    L.topRows<6>() = Ak;
    L.bottomRows<6>().noalias() = Ak.transpose() * H;
    Mat12x6 LWA;
    LWA.noalias() = L.lazyProduct(WA);  // beyond 20 rows + columns + depth Eigen would pack for GEMM
    H += LWA.bottomRows<6>();
    const double change = LWA.bottomRows<6>().norm();
    const double size = H.norm();
    if (!std::isfinite(change) || !std::isfinite(size)) {  // blown up: reported below
      H.setConstant(NAN);
      break;
    }
    if (change <= settings.tolerance * size) {
      s.converged = true;
      break;
    }
    // The next step would add A_{k+1}ᵀ H (I + G H)⁻¹ A_{k+1}. With G, H positive semi-definite,
    // H (I + G H)⁻¹ = (H⁻¹ + G)⁻¹ ⪯ H, so that step changes H by at most ‖A_{k+1}‖² ‖H‖
    // (Frobenius norms): once ‖A_{k+1}‖² is below the tolerance, it would stop there anyway.
    if (LWA.topRows<6>().squaredNorm() <= settings.tolerance) {
      s.converged = true;
      break;
    }
    const Mat6 AkWG = Ak * WG;  // G and A_k only once H goes on
    G += AkWG * Ak.transpose();
    Ak = LWA.topRows<6>();
  }
  s.P = 0.5 * (H + H.transpose());
  if (!s.P.allFinite()) {  // an unstabilisable pair: the doubling blew up
    s.converged = false;
    s.spectral_radius = INFINITY;
    s.residual = INFINITY;
    return s;
  }
  s.iterations = std::min(s.iterations, settings.max_iterations);
  s.K = lqr_gain(A, B, R, s.P);
  s.residual = dare_residual(A, B, Q, R, s.P).cwiseAbs().maxCoeff();
  // The poles of a sampled system sit near 1 (z = e^{λ dt}); their offsets from 1 carry the
  // information, so they are found as eigenvalues of A + BK − I: QR's error scales with the norm
  // of the matrix it is given (test_lqr: the median error falls from 7 ulps of 1 to under one).
  Mat6 Acl_minus_I = A + B * s.K;
  Acl_minus_I.diagonal().array() -= 1.0;
  const Eigen::EigenSolver<Mat6> eig(Acl_minus_I, false);
  for (int i = 0; i < 6; ++i) {
    s.eigenvalues[i] = eig.eigenvalues()[i] + 1.0;
    s.spectral_radius = std::max(s.spectral_radius, std::abs(s.eigenvalues[i]));
  }
  // Doubling can also settle on a non-stabilising root (an unstable mode nothing actuates); the
  // LQR answer is the stabilising one.
  if (s.spectral_radius >= 1.0) s.converged = false;
  return s;
}

}  // namespace quadlab
