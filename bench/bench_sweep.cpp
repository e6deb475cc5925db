// Sweeps on the thread pool (server/sweep): 1000 pushed LQR hover runs of 10 s, wall time, and
// closed-loop steps per second per core, to hold against BM_ClosedLoopHoverLqr (one core, the
// policy flown alone, no metrics).
#include <benchmark/benchmark.h>

#include "quadlab/scenarios.hpp"
#include "quadlab/sweep.hpp"
#include "sweep_pool.hpp"

namespace {

quadlab::Sweep hover_sweep(int seeds) {
  quadlab::Sweep sw;
  quadlab::Spec spec = *quadlab::scenario_spec("hover");  // LQR, 1000 steps of 10 ms
  spec.disturbance.enabled = true;
  sw.cells = {spec};
  for (int s = 1; s <= seeds; ++s) sw.seeds.push_back(static_cast<std::uint64_t>(s));
  return sw;
}

// Arg: threads. Real time: the figure is wall-clock for the whole sweep.
void BM_Sweep1000HoverRuns(benchmark::State& state) {
  const quadlab::Sweep sw = hover_sweep(1000);
  quadlab::server::SweepPoolOptions options;
  options.jobs = static_cast<int>(state.range(0));
  long long steps = 0;
  for (auto _ : state) {
    double cost = 0.0;
    quadlab::server::run_sweep_pool(sw, {0, sw.runs()}, options,
                                    [&](long long, const quadlab::SweepRow& row) { cost += row.cost; });
    benchmark::DoNotOptimize(cost);
    steps += sw.runs() * sw.cells[0].horizon;
  }
  // Closed-loop steps per wall second, all threads together; steps per core-second is
  // 10⁶ / the CPU column (the process's CPU time: every worker's, not only this thread's).
  state.SetItemsProcessed(steps);
}

}  // namespace

BENCHMARK(BM_Sweep1000HoverRuns)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();
