// The DARE at hover, by structure-preserving doubling.
#include <benchmark/benchmark.h>

#include "quadlab/plan.hpp"
#include "quadlab/scenarios.hpp"

namespace {

void BM_DareHover(benchmark::State& state) {
  const quadlab::Spec spec = *quadlab::scenario_spec("hover");
  for (auto _ : state) {
    const quadlab::LqrSolution s = quadlab::hover_lqr(spec.model, spec.controller.Q, spec.controller.R);
    benchmark::DoNotOptimize(s.K);
  }
}

}  // namespace

BENCHMARK(BM_DareHover)->Unit(benchmark::kMicrosecond);
