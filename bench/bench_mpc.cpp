// MPC: one warm re-solve of a 100-step window (the live session's per-step cost with the
// circle's defaults: one iteration), and a whole hover run with pushes (999 such re-solves).
#include <benchmark/benchmark.h>

#include "quadlab/mpc.hpp"
#include "quadlab/run.hpp"
#include "quadlab/scenarios.hpp"

namespace {

using namespace quadlab;

// Re-solves at steps 1, 2, …, 800 (then again from 1), each from 5 cm off the circle in x and y:
// the warm start is the previous window shifted by one step, as in a live loop.
void BM_MpcResolveCircle100Warm1(benchmark::State& state) {
  Spec spec = *scenario_spec("circle");
  spec.controller.type = ControllerType::mpc;
  MpcPlanner planner(spec);
  planner.solve(spec.initial_state, 0);
  Vec6 offset = Vec6::Zero();
  offset[kX] = 0.05;
  offset[kY] = -0.05;
  int n = 0;
  int iterations = 0;
  for (auto _ : state) {
    n = n % 800 + 1;
    const Vec6 z = reference_at(spec, n) + offset;
    const Plan& plan = planner.solve(z, n);
    iterations = plan.solver.iterations;
    benchmark::DoNotOptimize(plan.solver.cost);
  }
  state.counters["window"] = spec.controller.mpc.horizon;
  state.counters["iterations"] = iterations;
}

void BM_MpcRunHover(benchmark::State& state) {
  Spec spec = *scenario_spec("hover");
  spec.controller.type = ControllerType::mpc;
  spec.disturbance.enabled = true;
  int replans = 0;
  for (auto _ : state) {
    const RunResult r = run(spec);
    replans = r.mpc->replans;
    benchmark::DoNotOptimize(r.metrics.cost);
  }
  state.counters["replans"] = replans;
}

}  // namespace

BENCHMARK(BM_MpcResolveCircle100Warm1)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_MpcRunHover)->Unit(benchmark::kMillisecond);
