#pragma once
// The planar quadrotor (ERRATA.md, "Model"): continuous dynamics f(z, u), the discrete step
// z₊ = F(z, u) by explicit Euler or RK4, and the analytic Jacobians A = ∂F/∂z, B = ∂F/∂u.
#include <cmath>
#include <optional>

#include "quadlab/enum_names.hpp"
#include "quadlab/types.hpp"

namespace quadlab {

enum class Integrator { euler, rk4 };

template <>
struct EnumNames<Integrator> {
  static constexpr std::array<std::string_view, 2> names{"euler", "rk4"};
};

struct ModelParams {
  double mass = 0.6;      // m, kg
  double inertia = 0.15;  // I, kg·m²
  double arm = 0.2;       // r, m, centre to rotor
  double gravity = 9.81;  // g, m/s²
  double dt = 0.01;       // s per discrete step
  Integrator integrator = Integrator::euler;  // the study's default
};

// Linearisation of the discrete step: z₊ ≈ F(z*, u*) + A (z − z*) + B (u − u*).
struct Jacobians {
  Mat6 A;
  Mat62 B;
};

// The same A and B of the Euler step, kept as their eight non-trivial numbers: A = I plus dt at
// (x, vx), (y, vy), (θ, ω) and A_vx_theta, A_vy_theta in column θ; B has three non-zero rows,
// vx: (B_vx, B_vx), vy: (B_vy, B_vy), ω: (B_omega, −B_omega). The Riccati step multiplies by them
// in closed form (riccati.hpp), a few hundred flops instead of a dense stage's thousand.
struct EulerJacobians {
  double dt = 0.0;
  double A_vx_theta = 0.0, A_vy_theta = 0.0;  // −dt (u1+u2) cosθ/m, −dt (u1+u2) sinθ/m
  double B_vx = 0.0, B_vy = 0.0, B_omega = 0.0;  // −dt sinθ/m, dt cosθ/m, dt r/I

  Jacobians dense() const {
    Jacobians J{Mat6::Identity(), Mat62::Zero()};
    J.A(kX, kVx) = J.A(kY, kVy) = J.A(kTheta, kOmega) = dt;
    J.A(kVx, kTheta) = A_vx_theta;
    J.A(kVy, kTheta) = A_vy_theta;
    J.B.row(kVx).setConstant(B_vx);
    J.B.row(kVy).setConstant(B_vy);
    J.B(kOmega, 0) = B_omega;
    J.B(kOmega, 1) = -B_omega;
    return J;
  }
};

// sinθ and cosθ of a state, which the step, its Jacobians and the next iteration all need.
struct SinCos {
  double s = 0.0, c = 1.0;
};
inline SinCos sincos_theta(const Vec6& z) { return {std::sin(z[kTheta]), std::cos(z[kTheta])}; }

class PlanarQuadrotor {
 public:
  explicit PlanarQuadrotor(const ModelParams& params = {})
      : p_(params),
        inv_mass_(1.0 / params.mass),
        weight_(params.mass * params.gravity),
        arm_over_inertia_(params.arm / params.inertia) {}

  const ModelParams& params() const { return p_; }

  // ż = f(z, u), eqs. 1–6 with the torque r(u1 − u2)/I.
  Vec6 f(const Vec6& z, const Vec2& u) const { return f(z, u, sincos_theta(z)); }

  // ∂f/∂z and ∂f/∂u of the continuous dynamics.
  void f_jacobians(const Vec6& z, const Vec2& u, Mat6& Fz, Mat62& Fu) const {
    const double thrust = u[0] + u[1];
    const double s_m = std::sin(z[kTheta]) * inv_mass_, c_m = std::cos(z[kTheta]) * inv_mass_;
    Fz.setZero();
    Fz(kX, kVx) = 1.0;
    Fz(kVx, kTheta) = -thrust * c_m;
    Fz(kY, kVy) = 1.0;
    Fz(kVy, kTheta) = -thrust * s_m;
    Fz(kTheta, kOmega) = 1.0;
    Fu.setZero();
    Fu(kVx, 0) = Fu(kVx, 1) = -s_m;
    Fu(kVy, 0) = Fu(kVy, 1) = c_m;
    Fu(kOmega, 0) = arm_over_inertia_;
    Fu(kOmega, 1) = -arm_over_inertia_;
  }

  // One discrete step z₊ = F(z, u) with the configured integrator.
  Vec6 step(const Vec6& z, const Vec2& u) const {
    return p_.integrator == Integrator::euler ? z + p_.dt * f(z, u) : rk4_step(z, u);
  }

  // A = ∂F/∂z, B = ∂F/∂u of the discrete step (analytic, for both integrators).
  Jacobians linearize(const Vec6& z, const Vec2& u) const {
    Jacobians J;
    if (p_.integrator == Integrator::euler) {
      f_jacobians(z, u, J.A, J.B);
      J.A *= p_.dt;
      J.A.diagonal().array() += 1.0;
      J.B *= p_.dt;
    } else {
      rk4_jacobians(z, u, J.A, J.B);
    }
    return J;
  }

  // The Euler step and its structured Jacobians from a given sinθ, cosθ of z (iLQR computes
  // them once per stage in the rollout and reuses them in the backward pass).
  bool is_euler() const { return p_.integrator == Integrator::euler; }
  // Same operations, in the same order, as step() and linearize(): the results are bit-identical.
  Vec6 euler_step(const Vec6& z, const Vec2& u, SinCos sc) const {
    return z + p_.dt * f(z, u, sc);
  }
  EulerJacobians euler_jacobians(const Vec2& u, SinCos sc) const {
    const double h = p_.dt, thrust = u[0] + u[1], s_m = sc.s * inv_mass_, c_m = sc.c * inv_mass_;
    return {h * 1.0, h * (-thrust * c_m), h * (-thrust * s_m), h * (-s_m), h * c_m, h * arm_over_inertia_};
  }

  // u* = mg/2 per rotor (§1.2; ERRATA: not mg).
  Vec2 hover() const { return Vec2::Constant(p_.mass * p_.gravity / 2.0); }

  // Can the vehicle rest (v = 0, ω = 0) at orientation θ, and with which u? Rest needs
  // (u1+u2) sinθ = 0, (u1+u2) cosθ = mg and u1 = u2: only θ ≡ 0 (mod 2π) works (§1.3–1.4).
  std::optional<Vec2> equilibrium(double theta, double tol = 1e-9) const {
    if (std::abs(std::sin(theta)) > tol || std::cos(theta) <= 0.0) return std::nullopt;
    return Vec2::Constant(p_.mass * p_.gravity / (2.0 * std::cos(theta)));
  }

 private:
  // f with sinθ, cosθ given: the one definition that f and the Euler step share.
  Vec6 f(const Vec6& z, const Vec2& u, SinCos sc) const {
    const double thrust = u[0] + u[1];
    Vec6 dz;
    dz << z[kVx], -thrust * (sc.s * inv_mass_), z[kVy], (thrust * sc.c - weight_) * inv_mass_, z[kOmega],
        arm_over_inertia_ * (u[0] - u[1]);
    return dz;
  }

  Vec6 rk4_step(const Vec6& z, const Vec2& u) const {
    const double h = p_.dt;
    const Vec6 k1 = f(z, u);
    const Vec6 k2 = f(z + 0.5 * h * k1, u);
    const Vec6 k3 = f(z + 0.5 * h * k2, u);
    const Vec6 k4 = f(z + h * k3, u);
    return z + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }

  // Chain rule through the four RK4 stages: stage i is evaluated at zᵢ = z + cᵢ h kᵢ₋₁.
  void rk4_jacobians(const Vec6& z, const Vec2& u, Mat6& A, Mat62& B) const {
    const double h = p_.dt;
    Mat6 Fz;
    Mat62 Fu;
    const Vec6 k1 = f(z, u);
    f_jacobians(z, u, Fz, Fu);
    const Mat6 dk1z = Fz;
    const Mat62 dk1u = Fu;

    const Vec6 z2 = z + 0.5 * h * k1;
    const Vec6 k2 = f(z2, u);
    f_jacobians(z2, u, Fz, Fu);
    const Mat6 dk2z = Fz * (Mat6::Identity() + 0.5 * h * dk1z);
    const Mat62 dk2u = Fz * (0.5 * h * dk1u) + Fu;

    const Vec6 z3 = z + 0.5 * h * k2;
    const Vec6 k3 = f(z3, u);
    f_jacobians(z3, u, Fz, Fu);
    const Mat6 dk3z = Fz * (Mat6::Identity() + 0.5 * h * dk2z);
    const Mat62 dk3u = Fz * (0.5 * h * dk2u) + Fu;

    const Vec6 z4 = z + h * k3;
    f_jacobians(z4, u, Fz, Fu);
    const Mat6 dk4z = Fz * (Mat6::Identity() + h * dk3z);
    const Mat62 dk4u = Fz * (h * dk3u) + Fu;

    A = Mat6::Identity() + (h / 6.0) * (dk1z + 2.0 * dk2z + 2.0 * dk3z + dk4z);
    B = (h / 6.0) * (dk1u + 2.0 * dk2u + 2.0 * dk3u + dk4u);
  }

  ModelParams p_;
  // Multiplications on the rollout's serial chain z_n → u_n → z_n+1 instead of divisions (13
  // cycles of latency each). The weight mg is subtracted before scaling by 1/m, so that hover
  // thrust, u1 + u2 = 2 · (mg/2) = mg exactly, is an exact equilibrium for any m and g.
  double inv_mass_, weight_, arm_over_inertia_;
};

}  // namespace quadlab
