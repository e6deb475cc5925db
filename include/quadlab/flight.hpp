#pragma once
// A plan as it flies, for a whole receding-horizon run (mpc_run.hpp) and a live session alike:
// the plan's policy over its steps, the hold law once the horizon N has passed, and between them
// (a receding-horizon window whose successor is late) an LQR about the reference. A re-solve that
// takes effect at a later step waits as the pending flight and takes over at its start step.
#include <algorithm>
#include <memory>
#include <vector>

#include "quadlab/plan.hpp"
#include "quadlab/simulate.hpp"
#include "quadlab/spec.hpp"

namespace quadlab {

struct Flight {
  std::shared_ptr<const Spec> spec;  // what it was solved for; the vehicle flies this spec's model
  Plan plan;
  HoldLaw hold;
};

// A plan that may be flown: every gain and control finite.
inline bool finite_policy(const Plan& plan) {
  for (const Mat26& K : plan.policy.K)
    if (!K.allFinite()) return false;
  for (const Vec2& u : plan.policy.u_ref)
    if (!u.allFinite()) return false;
  return true;
}

// A re-solve that may replace the flying plan: it did not diverge and its policy is finite.
inline bool may_fly(const Plan& plan) { return plan.solver.status != SolveStatus::diverged && finite_policy(plan); }

// The law that flies step n (≥ the plan's start) and its stage: the plan's policy, the hold law
// past the horizon, or, past the end of a window whose successor is late, an LQR about the
// reference built in `scratch`.
inline const Policy& law_at(const Flight& f, int n, int& stage, Policy& scratch) {
  const Spec& spec = *f.spec;
  stage = 0;
  if (n >= spec.horizon) return f.hold.policy;
  const int i = n - f.plan.start_step;
  if (i >= 0 && i < f.plan.policy.size()) {
    stage = i;
    return f.plan.policy;
  }
  const Vec2 u_hover = PlanarQuadrotor(spec.model).hover();
  scratch = stationary_policy(reference_at(spec, n), u_hover, f.hold.lqr.K, spec.controller.u_min, spec.controller.u_max);
  return scratch;
}

// One step n of the closed loop flying f (closed_loop_step): u_n, with z advanced in place.
inline Vec2 fly_step(const PlanarQuadrotor& model, const Flight& f, int n, Vec6& z, Pushes& pushes) {
  Policy scratch;
  int stage = 0;
  const Policy& law = law_at(f, n, stage, scratch);
  return closed_loop_step(model, law, stage, n, z, pushes);
}

// Whether the pending flight (if any) has taken over by step n.
inline bool takes_over(const Flight* pending, int n) { return pending != nullptr && n >= pending->plan.start_step; }

// The flight that flies step n: the pending one from its start step, else the active one.
inline const Flight& flying_at(const Flight& active, const Flight* pending, int n) {
  return takes_over(pending, n) ? *pending : active;
}

// The state `steps` steps after z at step n, flying `active` and, from its start step, `pending`,
// push-free: where the vehicle will be when a re-solve started now takes effect.
inline Vec6 predict_state(const Flight& active, const Vec6& z, int n, int steps, const Flight* pending = nullptr) {
  if (steps <= 0) return z;
  Pushes none(DisturbanceSpec{});
  Vec6 x = z;
  for (int k = 0; k < steps && in_state_range(x); ++k) {
    const Flight& f = flying_at(active, pending, n + k);
    fly_step(PlanarQuadrotor(f.spec->model), f, n + k, x, none);
  }
  return x;
}

// Where f meant the vehicle to be at step n: its planned trajectory, or the hold target past it.
inline Vec6 planned_state(const Flight& f, int n) {
  if (n >= f.spec->horizon) return f.hold.target;
  const int i = n - f.plan.start_step;
  if (i >= 0 && i < static_cast<int>(f.plan.z.size())) return f.plan.z[i];
  return reference_at(*f.spec, n);
}

namespace detail {

template <class T>
void drop_front(std::vector<T>& v, int count) {
  v.erase(v.begin(), v.begin() + std::min<std::size_t>(count, v.size()));
}

}  // namespace detail

// A plan that arrived after its start step, re-aligned in place to the vehicle: it starts at step
// n from the state z, so it is never flown from a past state. A trajectory plan (iLQR, MPC) keeps
// its gains and feeds back around its own push-free flight from z; a reference plan (LQR, TV-LQR)
// is trimmed and its prediction redone from z.
inline void realign(Flight& f, const Vec6& z, int n) {
  Plan& p = f.plan;
  const int late = n - p.start_step;
  if (late <= 0 || n >= f.spec->horizon) return;
  Policy& policy = p.policy;
  detail::drop_front(policy.z_ref, late);
  detail::drop_front(policy.u_ref, late);
  detail::drop_front(policy.K, late);
  detail::drop_front(p.problem.z_des, late);
  detail::drop_front(p.problem.q, late);
  p.problem.z0 = z;
  p.start_step = n;
  const Trajectory flown = simulate(PlanarQuadrotor(f.spec->model), policy, z, p.problem.z_des, DisturbanceSpec{});
  p.z = flown.z;
  p.u = flown.u;
  const ControllerType type = f.spec->controller.type;
  if (type != ControllerType::lqr && type != ControllerType::tvlqr) {
    policy.z_ref.assign(flown.z.begin(), flown.z.end() - 1);
    policy.u_ref = flown.u;
  }
}

}  // namespace quadlab
