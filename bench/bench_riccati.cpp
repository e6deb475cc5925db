// The backward Riccati sweep alone on the Euler quadrotor: the stages of the converged flip
// (free, and boxed with thrust in [0, 10]), formed on the fly as IlqrSolver::backwardPass forms
// them, at μ = 0.01. Time per stage is the figure the README's GFLOP/s is computed from.
#include <benchmark/benchmark.h>

#include <vector>

#include "quadlab/plan.hpp"
#include "quadlab/riccati.hpp"
#include "quadlab/scenarios.hpp"

namespace {

using namespace quadlab;

void sweep(benchmark::State& state, bool limited) {
  Spec spec = *scenario_spec("flip");
  if (limited) {
    spec.controller.u_min = Vec2::Zero();
    spec.controller.u_max = Vec2::Constant(10.0);
  }
  const Plan plan = make_plan(spec, spec.initial_state);
  const Problem& p = plan.problem;
  const PlanarQuadrotor model(spec.model);
  const int N = p.horizon();
  std::vector<SinCos> sc(N);
  for (int n = 0; n < N; ++n) sc[n] = sincos_theta(plan.z[n]);
  std::vector<Mat26> K(N);
  std::vector<Vec2> k(N, Vec2::Zero());
  Value V_N;
  V_N.Vxx = p.terminal_hessian();
  V_N.Vx = p.terminal_gradient(plan.z[N]);
  const Mat2 R = p.r.asDiagonal();
  const bool boxed = p.limited();
  for (auto _ : state) {
    const auto stage_at = [&](int n) { return euler_lq_stage(model, p, n, plan.z[n], plan.u[n], sc[n], R, boxed); };
    const SweepResult r = riccati_sweep(N, stage_at, V_N, 0.01, boxed, K, k);
    benchmark::DoNotOptimize(r.dV_linear);
    benchmark::ClobberMemory();
  }
  state.counters["time_per_stage"] =
      benchmark::Counter(N, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}

void BM_RiccatiSweepFlip(benchmark::State& s) { sweep(s, false); }
void BM_RiccatiSweepFlipBoxed(benchmark::State& s) { sweep(s, true); }

}  // namespace

BENCHMARK(BM_RiccatiSweepFlip)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_RiccatiSweepFlipBoxed)->Unit(benchmark::kMicrosecond);
