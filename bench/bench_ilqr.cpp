// iLQR on the study's vertical and flip tasks: full solve and time per iteration.
#include <benchmark/benchmark.h>

#include "quadlab/plan.hpp"
#include "quadlab/scenarios.hpp"

namespace {

using namespace quadlab;

void solve(benchmark::State& state, const char* name, InitialControls init, bool limited) {
  Spec spec = *scenario_spec(name);
  if (limited) {
    spec.controller.u_min = Vec2::Zero();
    spec.controller.u_max = Vec2::Constant(10.0);
  }
  const Problem problem = make_problem(spec, spec.initial_state);
  const Vec2 u0 = init == InitialControls::hover ? problem.u_ref : Vec2::Zero();
  const std::vector<Vec2> u_init(problem.horizon(), u0);
  IlqrSettings settings;
  settings.max_iterations = spec.controller.max_iterations;
  settings.tolerance = spec.controller.tolerance;
  IlqrSolver solver(PlanarQuadrotor(spec.model), settings);
  int iterations = 0;
  for (auto _ : state) {
    const Solution& sol = solver.solve(problem, u_init);
    iterations = sol.iterations;
    benchmark::DoNotOptimize(sol.cost);
  }
  // Inverted rates print as times with their own unit (e.g. "240.1us"): time per solver
  // iteration, and per stage and iteration (N stages in each).
  const double stages = static_cast<double>(problem.horizon());
  state.counters["iterations"] = iterations;
  state.counters["time_per_iteration"] = benchmark::Counter(
      iterations, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  state.counters["time_per_stage_iteration"] = benchmark::Counter(
      iterations * stages, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_IlqrVerticalFromHover(benchmark::State& s) { solve(s, "vertical", InitialControls::hover, false); }
void BM_IlqrVerticalFromZeros(benchmark::State& s) { solve(s, "vertical", InitialControls::zeros, false); }
void BM_IlqrFlipFromHover(benchmark::State& s) { solve(s, "flip", InitialControls::hover, false); }
void BM_IlqrFlipFromZeros(benchmark::State& s) { solve(s, "flip", InitialControls::zeros, false); }
void BM_IlqrFlipLimited0To10(benchmark::State& s) { solve(s, "flip", InitialControls::hover, true); }

}  // namespace

BENCHMARK(BM_IlqrVerticalFromHover)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IlqrVerticalFromZeros)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IlqrFlipFromHover)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IlqrFlipFromZeros)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IlqrFlipLimited0To10)->Unit(benchmark::kMillisecond);
