// Closed-loop LQR steps per second on the nonlinear model, with the study's pushes on.
#include <benchmark/benchmark.h>

#include "quadlab/plan.hpp"
#include "quadlab/scenarios.hpp"

namespace {

void BM_ClosedLoopHoverLqr(benchmark::State& state) {
  quadlab::Spec spec = *quadlab::scenario_spec("hover");
  spec.disturbance.enabled = true;
  const quadlab::Plan plan = quadlab::make_plan(spec, spec.initial_state);
  const quadlab::PlanarQuadrotor model(spec.model);
  for (auto _ : state) {
    const quadlab::Trajectory tr =
        quadlab::simulate(model, plan.policy, spec.initial_state, plan.problem.z_des, spec.disturbance);
    benchmark::DoNotOptimize(tr.z.back());
  }
  state.SetItemsProcessed(state.iterations() * plan.policy.size());
}

}  // namespace

BENCHMARK(BM_ClosedLoopHoverLqr)->Unit(benchmark::kMicrosecond);
