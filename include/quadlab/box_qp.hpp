#pragma once
// Box-constrained QP  min ½ xᵀH x + gᵀx  s.t. lo ≤ x ≤ hi  for the two rotor controls, by the
// projected-Newton method of Tassa, Mansard & Todorov, "Control-Limited Differential Dynamic
// Programming" (ICRA 2014), Algorithm 3. It is the QP that the box-constrained backward pass solves
// for the feedforward step k at each stage.
#include <algorithm>
#include <array>
#include <cmath>

#include "quadlab/types.hpp"

namespace quadlab {

struct BoxQpResult {
  Vec2 x = Vec2::Zero();
  std::array<bool, 2> free{true, true};  // not clamped at a bound at the solution
  bool ok = true;                        // false: H restricted to the free set is not PD
  int iterations = 0;
};

namespace detail {

inline Vec2 clamp(const Vec2& x, const Vec2& lo, const Vec2& hi) { return x.cwiseMax(lo).cwiseMin(hi); }

inline double qp_value(const Mat2& H, const Vec2& g, const Vec2& x) { return x.dot(g) + 0.5 * x.dot(H * x); }

// Newton direction on the free set with clamped entries held: solves H_ff d_f = −(g + H x_c)_f − ...
// i.e. the minimiser over the free coordinates, returned as a step from x. False if H_ff is not PD.
inline bool free_newton_step(const Mat2& H, const Vec2& g, const Vec2& x, const std::array<bool, 2>& free,
                             Vec2& step) {
  Vec2 x_clamped = x;
  for (int i = 0; i < 2; ++i)
    if (free[i]) x_clamped[i] = 0.0;
  const Vec2 grad_c = g + H * x_clamped;  // gradient with the free part removed
  step.setZero();
  if (free[0] && free[1]) {
    Mat2 H_inv;
    if (!spd_inverse(H, H_inv)) return false;
    step = -H_inv * grad_c - x;
  } else {
    const int i = free[0] ? 0 : 1;
    if (!(H(i, i) > 0.0)) return false;
    step[i] = -grad_c[i] / H(i, i) - x[i];
  }
  return true;
}

// KKT conditions of the box QP: zero gradient on free coordinates, outward gradient at bounds.
inline bool kkt_holds(const Mat2& H, const Vec2& g, const Vec2& lo, const Vec2& hi, const Vec2& x) {
  const Vec2 grad = g + H * x;
  const double tol = 1e-7 * (1.0 + g.cwiseAbs().maxCoeff() + H.cwiseAbs().maxCoeff() * x.cwiseAbs().maxCoeff());
  for (int i = 0; i < 2; ++i) {
    if (x[i] <= lo[i] ? grad[i] < -tol : x[i] >= hi[i] ? grad[i] > tol : std::abs(grad[i]) > tol) return false;
  }
  return true;
}

// The exact minimiser in two dimensions: the best feasible stationary point over the nine faces
// of the box (each coordinate free, at lo or at hi).
inline Vec2 face_enumeration(const Mat2& H, const Vec2& g, const Vec2& lo, const Vec2& hi) {
  Vec2 best_x = clamp(Vec2::Zero(), lo, hi);
  double best = qp_value(H, g, best_x);
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      Vec2 x(a == 1 ? lo[0] : hi[0], b == 1 ? lo[1] : hi[1]);
      if (a == 0 && b == 0) {
        Mat2 H_inv;
        if (!spd_inverse(H, H_inv)) continue;
        x = -H_inv * g;
      } else if (a == 0) {
        if (!(H(0, 0) > 0.0)) continue;
        x[0] = -(g[0] + H(0, 1) * x[1]) / H(0, 0);
      } else if (b == 0) {
        if (!(H(1, 1) > 0.0)) continue;
        x[1] = -(g[1] + H(1, 0) * x[0]) / H(1, 1);
      }
      if (!std::isfinite(x[0]) || !std::isfinite(x[1])) continue;
      if ((x.array() < lo.array()).any() || (x.array() > hi.array()).any()) continue;
      const double v = qp_value(H, g, x);
      if (v < best) {
        best = v;
        best_x = x;
      }
    }
  }
  return best_x;
}

// The free set at x: a coordinate is clamped when it sits at a bound and the gradient pushes outward.
inline void mark_free(const Mat2& H, const Vec2& g, const Vec2& lo, const Vec2& hi, BoxQpResult& r) {
  const Vec2 grad = g + H * r.x;
  for (int i = 0; i < 2; ++i)
    r.free[i] = !((r.x[i] <= lo[i] && grad[i] > 0.0) || (r.x[i] >= hi[i] && grad[i] < 0.0));
}

// The exact minimiser for a positive definite H, given H⁻¹. The problem is then strictly convex:
// the minimum is the Newton point −H⁻¹g if that lies in the box, and otherwise on the boundary,
// i.e. on one of the four edges, where it is the edge's 1-D minimiser clamped to the edge.
inline void box_qp_convex(const Mat2& H, const Mat2& H_inv, const Vec2& g, const Vec2& lo, const Vec2& hi,
                          BoxQpResult& r) {
  r.x = -(H_inv * g);
  if ((r.x.array() >= lo.array()).all() && (r.x.array() <= hi.array()).all()) {
    r.free = {true, true};
    return;
  }
  double best = INFINITY;
  for (int i = 0; i < 2; ++i) {  // edge: coordinate i held at a bound, j = 1 − i free
    const int j = 1 - i;
    for (const double bound : {lo[i], hi[i]}) {
      if (!std::isfinite(bound)) continue;
      Vec2 x;
      x[i] = bound;
      x[j] = std::clamp(-(g[j] + H(j, i) * bound) / H(j, j), lo[j], hi[j]);
      const double v = qp_value(H, g, x);
      if (v < best) {
        best = v;
        r.x = x;
      }
    }
  }
  mark_free(H, g, lo, hi, r);
}

}  // namespace detail

// x0 warm-starts the search (the previous iteration's k is a good guess). A positive definite H
// (the usual case: Quu + μI) takes the closed form instead, exact and about ten times cheaper.
inline BoxQpResult box_qp(const Mat2& H, const Vec2& g, const Vec2& lo, const Vec2& hi, const Vec2& x0,
                          int max_iterations = 50) {
  if (Mat2 H_inv; spd_inverse(H, H_inv)) {
    BoxQpResult r;
    detail::box_qp_convex(H, H_inv, g, lo, hi, r);
    return r;
  }
  constexpr double kMinGradNorm = 1e-8, kMinRelImprove = 1e-8, kArmijo = 0.1, kStepDecrease = 0.6,
                   kMinStep = 1e-22;
  BoxQpResult r;
  r.x = detail::clamp(x0, lo, hi);
  double value = detail::qp_value(H, g, r.x);
  double old_value = 0.0;
  for (r.iterations = 0; r.iterations < max_iterations; ++r.iterations) {
    if (r.iterations > 0 && old_value - value < kMinRelImprove * std::abs(old_value)) break;
    old_value = value;
    const Vec2 grad = g + H * r.x;
    for (int i = 0; i < 2; ++i) {
      const bool clamped = (r.x[i] <= lo[i] && grad[i] > 0.0) || (r.x[i] >= hi[i] && grad[i] < 0.0);
      r.free[i] = !clamped;
    }
    if (!r.free[0] && !r.free[1]) break;  // every coordinate at a bound, pushing outward
    double grad_norm = 0.0;
    for (int i = 0; i < 2; ++i)
      if (r.free[i]) grad_norm += grad[i] * grad[i];
    if (std::sqrt(grad_norm) < kMinGradNorm) break;

    Vec2 search;
    if (!detail::free_newton_step(H, g, r.x, r.free, search)) {
      r.ok = false;
      return r;
    }
    const double slope = search.dot(grad);
    if (slope >= 0.0) break;  // no descent left: numerically converged

    // Projected Armijo backtracking along the Newton direction.
    double step = 1.0;
    Vec2 candidate = detail::clamp(r.x + step * search, lo, hi);
    double candidate_value = detail::qp_value(H, g, candidate);
    while ((candidate_value - value) / (step * slope) < kArmijo) {
      step *= kStepDecrease;
      if (step < kMinStep) break;
      candidate = detail::clamp(r.x + step * search, lo, hi);
      candidate_value = detail::qp_value(H, g, candidate);
    }
    if (step < kMinStep) break;
    r.x = candidate;
    value = candidate_value;
  }
  // Projected Newton can stall short of the optimum when H is ill-conditioned; in two dimensions
  // the exact answer is cheap, so fall back to it whenever the KKT conditions fail.
  if (!detail::kkt_holds(H, g, lo, hi, r.x)) r.x = detail::face_enumeration(H, g, lo, hi);
  // Report the free set at the solution, which the feedback gain K needs.
  detail::mark_free(H, g, lo, hi, r);
  return r;
}

}  // namespace quadlab
