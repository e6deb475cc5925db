#pragma once
// A whole headless run: plan from step 0, then fly the plan's policy on the nonlinear model with
// the spec's pushes. This is what `quadlab run` and POST /api/runs compute.
#include "quadlab/plan.hpp"
#include "quadlab/simulate.hpp"

namespace quadlab {

struct RunResult {
  Plan plan;
  Trajectory trajectory;
  Metrics metrics;
};

inline RunResult run(const Spec& spec, const IterationCallback& callback = {}) {
  RunResult r;
  r.plan = make_plan(spec, spec.initial_state, 0, callback);
  const PlanarQuadrotor model(spec.model);
  r.trajectory = simulate(model, r.plan.policy, spec.initial_state, r.plan.problem.z_des, spec.disturbance);
  r.metrics = evaluate(r.trajectory, r.plan.problem);
  return r;
}

}  // namespace quadlab
