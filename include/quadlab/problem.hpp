#pragma once
// The optimal-control problem a spec poses, stage by stage: for n = 0..N the reference z_des,n and
// the weight Q_n; R and the control reference u* (hover); the thrust box.
//   J = Σ_{n<N} ½(z̄ₙᵀ Qₙ z̄ₙ + ūₙᵀ R ūₙ) + ½ z̄_Nᵀ Q_N z̄_N,   z̄ = z − z_des,n,  ū = u − u*.
// A window of the spec's steps (MPC) may replace the terminal ½ z̄ᵀ diag(q_N) z̄ by a full
// ½ z̄ᵀ P z̄ (P_terminal: the infinite-horizon LQR value standing in for the steps cut off).
#include <cmath>
#include <numbers>
#include <optional>
#include <span>
#include <vector>

#include "quadlab/model.hpp"
#include "quadlab/spec.hpp"

namespace quadlab {

struct Problem {
  Vec6 z0 = Vec6::Zero();
  std::vector<Vec6> z_des;  // N + 1
  std::vector<Vec6> q;      // N + 1 diagonals of Q_n
  Vec2 r = Vec2::Ones();    // diagonal of R
  Vec2 u_ref = Vec2::Zero();  // u* (hover)
  Vec2 u_min = Vec2::Constant(-INFINITY);
  Vec2 u_max = Vec2::Constant(INFINITY);
  std::optional<Mat6> P_terminal;  // symmetric PSD; when set, the terminal Hessian instead of diag(q[N])

  int horizon() const { return static_cast<int>(z_des.size()) - 1; }
  bool limited() const { return (u_min.array() > -INFINITY).any() || (u_max.array() < INFINITY).any(); }

  double stage_cost(int n, const Vec6& z, const Vec2& u) const {
    const Vec6 dz = z - z_des[n];
    const Vec2 du = u - u_ref;
    return 0.5 * (dz.cwiseProduct(q[n]).dot(dz) + du.cwiseProduct(r).dot(du));
  }
  double terminal_cost(const Vec6& z) const {
    const int N = horizon();
    const Vec6 dz = z - z_des[N];
    if (P_terminal) return 0.5 * dz.dot(*P_terminal * dz);
    return 0.5 * dz.cwiseProduct(q[N]).dot(dz);
  }
  // The terminal cost's Hessian and gradient at z (iLQR's V_N).
  Mat6 terminal_hessian() const {
    if (P_terminal) return *P_terminal;
    return q[horizon()].asDiagonal();
  }
  Vec6 terminal_gradient(const Vec6& z) const {
    const Vec6 dz = z - z_des[horizon()];
    if (P_terminal) return *P_terminal * dz;
    return q[horizon()].cwiseProduct(dz);
  }
  double cost(std::span<const Vec6> z, std::span<const Vec2> u) const {
    double J = 0.0;
    for (int n = 0; n < horizon(); ++n) J += stage_cost(n, z[n], u[n]);
    return J + terminal_cost(z[horizon()]);
  }
};

// The circle of ERRATA "Tracking": x = R cos φ, y = R sin φ, φ = 2πn/period, with the matching
// velocities (the study rounds R·2π/(period·dt) to 0.628 for R = 1, period 10 s).
inline Vec6 circle_point(const ReferenceSpec& ref, double dt, int n) {
  const double phi = 2.0 * std::numbers::pi * n / ref.period_steps;
  const double speed = ref.radius * 2.0 * std::numbers::pi / (ref.period_steps * dt);
  Vec6 z;
  z << ref.radius * std::cos(phi), -speed * std::sin(phi), ref.radius * std::sin(phi), speed * std::cos(phi),
      ref.theta, 0.0;
  return z;
}

// The schedule segment covering absolute step n of a horizon N, or nullptr.
inline const Segment* segment_at(const std::vector<Segment>& schedule, int n, int N) {
  for (const Segment& s : schedule)
    if ((s.from <= n && n < s.to) || (n == N && s.to == N)) return &s;
  return nullptr;
}

// The reference at absolute step n.
inline Vec6 reference_at(const Spec& spec, int n) {
  switch (spec.reference.type) {
    case ReferenceType::circle: return circle_point(spec.reference, spec.model.dt, n);
    case ReferenceType::schedule:
      if (const Segment* s = segment_at(spec.controller.schedule, n, spec.horizon)) return s->target;
      return spec.reference.target;
    case ReferenceType::setpoint: break;
  }
  return spec.reference.target;
}

inline Vec6 weight_at(const Spec& spec, int n) {
  if (const Segment* s = segment_at(spec.controller.schedule, n, spec.horizon)) return s->Q;
  return spec.controller.Q;
}

inline constexpr int kToHorizon = -1;  // make_problem's `end`: the spec's horizon N

// Fills p with the problem over the absolute steps start..end (end = kToHorizon: N) from state z0:
// stage i is step start + i, with that step's reference and weight; P_terminal is cleared. Reuses
// p's storage, so a caller that keeps one Problem (MPC) does not allocate once it is large enough.
inline void make_problem_into(Problem& p, const Spec& spec, const Vec6& z0, int start = 0, int end = kToHorizon) {
  if (end == kToHorizon) end = spec.horizon;
  p.z0 = z0;
  p.z_des.resize(end - start + 1);
  p.q.resize(end - start + 1);
  for (int n = start; n <= end; ++n) {
    p.z_des[n - start] = reference_at(spec, n);
    p.q[n - start] = weight_at(spec, n);
  }
  p.r = spec.controller.R;
  p.u_ref = PlanarQuadrotor(spec.model).hover();
  p.u_min = spec.controller.u_min;
  p.u_max = spec.controller.u_max;
  p.P_terminal.reset();
}

// The problem over the steps start..end (default: the remaining steps start..N), from state z0
// (start = 0 for a whole run; a live session re-solves from its current step; MPC solves windows).
inline Problem make_problem(const Spec& spec, const Vec6& z0, int start = 0, int end = kToHorizon) {
  Problem p;
  make_problem_into(p, spec, z0, start, end);
  return p;
}

}  // namespace quadlab
