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
  double tolerance = 1e-12;   // stop when ‖P_{k+1} − P_k‖ ≤ tolerance · ‖P_{k+1}‖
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

// DARE residual  Q + AᵀPA − AᵀPB (BᵀPB + R)⁻¹ BᵀPA − P  (zero at the solution).
inline Mat6 dare_residual(const Mat6& A, const Mat62& B, const Mat6& Q, const Mat2& R, const Mat6& P) {
  const Mat26 BtPA = B.transpose() * P * A;
  const Mat2 S = R + B.transpose() * P * B;
  return Q + A.transpose() * P * A - BtPA.transpose() * S.llt().solve(BtPA) - P;
}

// The gain for a given P.
inline Mat26 lqr_gain(const Mat6& A, const Mat62& B, const Mat2& R, const Mat6& P) {
  const Mat2 S = R + B.transpose() * P * B;
  return -S.llt().solve(B.transpose() * P * A);
}

// Solves W X = [R1 R2] for two 6×6 right-hand sides by Gaussian elimination with partial pivoting,
// in fixed-size loops. Eigen's PartialPivLU::solve sends a 6×6 right-hand side through its general
// blocked triangular solver and packing kernels, which took most of the DARE's time. The
// elimination runs on the transposes, so that its row operations touch contiguous columns (the
// same arithmetic, element by element).
inline bool solve6_two(const Mat6& W, Mat6& R1, Mat6& R2) {
  Mat6 Wt = W.transpose(), T1 = R1.transpose(), T2 = R2.transpose();
  for (int c = 0; c < 6; ++c) {
    int piv = c;
    for (int r = c + 1; r < 6; ++r)
      if (std::abs(Wt(c, r)) > std::abs(Wt(c, piv))) piv = r;
    if (!(Wt(c, piv) != 0.0)) return false;
    if (piv != c) {
      Wt.col(c).swap(Wt.col(piv));
      T1.col(c).swap(T1.col(piv));
      T2.col(c).swap(T2.col(piv));
    }
    const double inv = 1.0 / Wt(c, c);
    for (int r = c + 1; r < 6; ++r) {
      const double f = Wt(c, r) * inv;
      if (f == 0.0) continue;
      for (int j = c + 1; j < 6; ++j) Wt(j, r) -= f * Wt(j, c);
      T1.col(r) -= f * T1.col(c);
      T2.col(r) -= f * T2.col(c);
    }
  }
  for (int c = 5; c >= 0; --c) {
    const double inv = 1.0 / Wt(c, c);
    T1.col(c) *= inv;
    T2.col(c) *= inv;
    for (int r = 0; r < c; ++r) {
      T1.col(r) -= Wt(c, r) * T1.col(c);
      T2.col(r) -= Wt(c, r) * T2.col(c);
    }
  }
  R1 = T1.transpose();
  R2 = T2.transpose();
  return true;
}

// Structure-preserving doubling (Chu, Fan, Lin 2005): iterates A_k, G_k, H_k with H_k → P,
// squaring the closed-loop contraction each step. The plain Riccati recursion needs thousands of
// steps at dt = 0.01, where the closed-loop poles sit near 1.
inline LqrSolution solve_dare(const Mat6& A, const Mat62& B, const Mat6& Q, const Mat2& R,
                              const LqrSettings& settings = {}) {
  LqrSolution s;
  Mat6 Ak = A;
  Mat6 G = B * R.llt().solve(B.transpose());
  Mat6 H = Q;
  const Mat6 I = Mat6::Identity();
  for (s.iterations = 1; s.iterations <= settings.max_iterations; ++s.iterations) {
    Mat6 WA = Ak;  // becomes (I + G H)⁻¹ A_k
    Mat6 WG = G;   // becomes (I + G H)⁻¹ G_k
    if (!solve6_two((I + G * H).eval(), WA, WG)) {
      H.setConstant(NAN);  // singular: reported below as not converged
      break;
    }
    const Mat6 H_next = H + Ak.transpose() * H * WA;
    G = G + Ak * WG * Ak.transpose();
    G = 0.5 * (G + G.transpose()).eval();
    Ak = Ak * WA;
    const double change = (H_next - H).norm();
    H = 0.5 * (H_next + H_next.transpose());
    if (!H.allFinite()) break;
    if (change <= settings.tolerance * H.norm()) {
      s.converged = true;
      break;
    }
  }
  s.P = H;
  if (!s.P.allFinite()) {  // an unstabilisable pair: the doubling blew up
    s.converged = false;
    s.spectral_radius = INFINITY;
    s.residual = INFINITY;
    return s;
  }
  s.iterations = std::min(s.iterations, settings.max_iterations);
  s.K = lqr_gain(A, B, R, s.P);
  s.residual = dare_residual(A, B, Q, R, s.P).cwiseAbs().maxCoeff();
  const Eigen::EigenSolver<Mat6> eig(A + B * s.K, false);
  for (int i = 0; i < 6; ++i) {
    s.eigenvalues[i] = eig.eigenvalues()[i];
    s.spectral_radius = std::max(s.spectral_radius, std::abs(s.eigenvalues[i]));
  }
  // Doubling can also settle on a non-stabilising root (an unstable mode nothing actuates); the
  // LQR answer is the stabilising one.
  if (s.spectral_radius >= 1.0) s.converged = false;
  return s;
}

}  // namespace quadlab
