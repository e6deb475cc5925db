// One TV-LQR sweep along the study's circle (N = 1000): linearise + backward Riccati sweep.
#include <benchmark/benchmark.h>

#include "quadlab/scenarios.hpp"
#include "quadlab/tvlqr.hpp"

namespace {

void BM_TvlqrCircleSweep(benchmark::State& state) {
  const quadlab::Spec spec = *quadlab::scenario_spec("circle");
  const quadlab::Problem problem = quadlab::make_problem(spec, spec.initial_state);
  const quadlab::PlanarQuadrotor model(spec.model);
  for (auto _ : state) {
    const quadlab::TvlqrSolution s = quadlab::tvlqr(model, problem);
    benchmark::DoNotOptimize(s.K.data());
  }
  state.SetItemsProcessed(state.iterations() * problem.horizon());
}

}  // namespace

BENCHMARK(BM_TvlqrCircleSweep)->Unit(benchmark::kMicrosecond);
