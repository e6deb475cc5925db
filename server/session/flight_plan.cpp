#include "flight_plan.hpp"

#include <algorithm>

namespace quadlab::server {

bool finite_policy(const Plan& plan) {
  for (const Mat26& K : plan.policy.K)
    if (!K.allFinite()) return false;
  for (const Vec2& u : plan.policy.u_ref)
    if (!u.allFinite()) return false;
  return true;
}

std::shared_ptr<FlightPlan> plan_flight(std::shared_ptr<const Spec> spec, std::uint64_t revision,
                                        std::uint64_t spec_revision, const Vec6& z, int n,
                                        const IterationCallback& callback, std::span<const Vec2> warm_u) {
  auto fp = std::make_shared<FlightPlan>();
  fp->spec = spec;
  fp->revision = revision;
  fp->spec_revision = spec_revision;
  fp->hold = hold_law(*spec);
  if (n < spec->horizon) {
    fp->plan = make_plan(*spec, z, n, callback, warm_u);
  } else {
    // Past the horizon only the hold law flies; a re-solve there just re-tunes it.
    fp->plan.start_step = n;
    fp->plan.z = {z};
    fp->plan.lqr = fp->hold.lqr;
    fp->plan.solver.status = lqr_status(fp->hold.lqr);
    fp->plan.solver.iterations = fp->hold.lqr.iterations;
  }
  return fp;
}

const Policy& law_at(const FlightPlan& fp, int n, int& stage, Policy& scratch) {
  const Spec& spec = *fp.spec;
  stage = 0;
  if (n >= spec.horizon) return fp.hold.policy;
  const int i = n - fp.plan.start_step;
  if (i >= 0 && i < fp.plan.policy.size()) {
    stage = i;
    return fp.plan.policy;
  }
  const Vec2 u_hover = PlanarQuadrotor(spec.model).hover();
  scratch = stationary_policy(reference_at(spec, n), u_hover, fp.hold.lqr.K, spec.controller.u_min, spec.controller.u_max);
  return scratch;
}

Vec6 predict_state(const FlightPlan& fp, const Vec6& z, int n, int steps) {
  const PlanarQuadrotor model(fp.spec->model);
  Pushes none(DisturbanceSpec{});
  Policy scratch;
  Vec6 x = z;
  for (int k = 0; k < steps && in_state_range(x); ++k) {
    int stage = 0;
    const Policy& law = law_at(fp, n + k, stage, scratch);
    closed_loop_step(model, law, stage, n + k, x, none);
  }
  return x;
}

Vec6 planned_state(const FlightPlan& fp, int n) {
  if (n >= fp.spec->horizon) return fp.hold.target;
  const int i = n - fp.plan.start_step;
  if (i >= 0 && i < static_cast<int>(fp.plan.z.size())) return fp.plan.z[i];
  return reference_at(*fp.spec, n);
}

namespace {

template <class T>
void drop_front(std::vector<T>& v, int count) {
  v.erase(v.begin(), v.begin() + std::min<std::size_t>(count, v.size()));
}

}  // namespace

std::shared_ptr<FlightPlan> realign(const FlightPlan& fp, const Vec6& z, int n) {
  auto out = std::make_shared<FlightPlan>(fp);
  Plan& p = out->plan;
  const int late = n - p.start_step;
  if (late <= 0 || n >= fp.spec->horizon) return out;
  Policy& policy = p.policy;
  drop_front(policy.z_ref, late);
  drop_front(policy.u_ref, late);
  drop_front(policy.K, late);
  drop_front(p.problem.z_des, late);
  drop_front(p.problem.q, late);
  p.problem.z0 = z;
  p.start_step = n;
  // The nominal from z: flown push-free with the plan's own law.
  const ControllerType type = fp.spec->controller.type;
  const bool trajectory_plan = type != ControllerType::lqr && type != ControllerType::tvlqr;
  const PlanarQuadrotor model(fp.spec->model);
  p.z.assign(1, z);
  p.u.clear();
  Vec6 x = z;
  for (int i = 0; i < policy.size(); ++i) {
    const Vec2 u = policy.control(i, x);
    if (trajectory_plan) {
      policy.z_ref[i] = x;
      policy.u_ref[i] = u;
    }
    x = model.step(x, u);
    p.z.push_back(x);
    p.u.push_back(u);
  }
  return out;
}

}  // namespace quadlab::server
