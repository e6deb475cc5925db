#pragma once
// Runs a range of a sweep's runs (quadlab/sweep.hpp) on a pool of threads. Core and threads only:
// rows come out through a callback, in run order, so their encoding belongs to the caller.
#include <atomic>
#include <chrono>
#include <functional>

#include "quadlab/sweep.hpp"
#include "solve_gate.hpp"

namespace quadlab::server {

struct SweepProgress {
  long long done = 0;   // runs finished in the range
  long long total = 0;  // runs in the range
  double elapsed_s = 0.0;
  double eta_s = 0.0;   // done > 0: elapsed × (total − done) / done; else 0
};

struct SweepPoolOptions {
  int jobs = 0;  // threads; 0: std::thread::hardware_concurrency()
  std::chrono::milliseconds progress_every{250};  // on_progress at least this often while running
  const std::atomic<bool>* cancel = nullptr;      // set: workers stop before their next run
  // Set: each worker holds one of the gate's batch slots per run and yields it at a run boundary
  // to a waiting interactive request (solve_gate.hpp). Null (the CLI): the workers just run.
  SolveGate* gate = nullptr;
  int worker_nice = 0;  // > 0: each worker thread raises its niceness by this, so live sessions win the CPU
};

// Runs `range` of `sweep`. Workers take chunks of consecutive runs (each keeps its last cell's
// plan); on_row(k, row) is called for k = range.begin, range.begin + 1, ... in that order, one call
// at a time, from the workers. on_progress is called from the calling thread, every
// progress_every and once at the end. Returns the runs delivered: the whole range, or on cancel
// the runs before the first one not done. An exception in a worker (or a callback) stops the
// others and is rethrown here.
long long run_sweep_pool(const Sweep& sweep, RunRange range, const SweepPoolOptions& options,
                         const std::function<void(long long, const SweepRow&)>& on_row,
                         const std::function<void(const SweepProgress&)>& on_progress = {});

}  // namespace quadlab::server
