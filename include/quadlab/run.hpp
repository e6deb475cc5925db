#pragma once
// A whole headless run: plan from step 0, then fly the plan's policy on the nonlinear model with
// the spec's pushes; for MPC, the receding-horizon loop of mpc_run.hpp. This is what
// `quadlab run` and POST /api/runs compute.
#include <optional>

#include "quadlab/mpc_run.hpp"
#include "quadlab/plan.hpp"
#include "quadlab/simulate.hpp"

namespace quadlab {

struct RunResult {
  Plan plan;  // MPC: the first window's plan
  Trajectory trajectory;
  Metrics metrics;  // against the whole problem 0..N
  std::optional<MpcStats> mpc;  // MPC only: the re-solves after the first plan
};

inline RunResult run(const Spec& spec, const IterationCallback& callback = {}) {
  RunResult r;
  if (spec.controller.type == ControllerType::mpc) {
    MpcRun m = fly_mpc(spec, callback);
    r.plan = std::move(m.first);
    r.trajectory = std::move(m.trajectory);
    r.mpc = m.stats;
    r.metrics = evaluate(r.trajectory, make_problem(spec, spec.initial_state));
    return r;
  }
  r.plan = make_plan(spec, spec.initial_state, 0, callback);
  const PlanarQuadrotor model(spec.model);
  r.trajectory = simulate(model, r.plan.policy, spec.initial_state, r.plan.problem.z_des, spec.disturbance);
  r.metrics = evaluate(r.trajectory, r.plan.problem);
  return r;
}

}  // namespace quadlab
