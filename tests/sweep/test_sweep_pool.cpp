// The pool against the sequential core loop (the oracle): the same rows, in run order, for any
// thread count; cancel stops within a run; a worker's exception reaches the caller.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "quadlab/scenarios.hpp"
#include "sweep_pool.hpp"

namespace {

using namespace quadlab;
using quadlab::server::run_sweep_pool;
using quadlab::server::SweepPoolOptions;
using quadlab::server::SweepProgress;

Sweep sweep(int cells, int seeds, int horizon) {
  Sweep sw;
  for (int c = 0; c < cells; ++c) {
    Spec s = *scenario_spec("hover");
    s.horizon = horizon;
    s.disturbance.enabled = true;
    s.controller.R = Vec2::Constant(1.0 + c);
    sw.cells.push_back(s);
  }
  for (int s = 1; s <= seeds; ++s) sw.seeds.push_back(static_cast<std::uint64_t>(s));
  return sw;
}

TEST(SweepPool, RowsEqualTheSequentialLoopInRunOrderForAnyThreadCount) {
  const Sweep sw = sweep(3, 7, 200);
  std::vector<SweepRow> expected;
  PlanCache cache;
  run_sweep_range(sw, {0, sw.runs()}, cache, [&](long long, const SweepRow& r) { expected.push_back(r); });
  for (int jobs : {1, 2, 3, 8}) {
    for (const RunRange range : {RunRange{0, sw.runs()}, RunRange{5, 17}}) {
      std::vector<SweepRow> rows;
      std::vector<long long> ks;
      SweepPoolOptions o;
      o.jobs = jobs;
      SweepProgress last;
      const long long n = run_sweep_pool(sw, range, o, [&](long long k, const SweepRow& r) {
        ks.push_back(k);
        rows.push_back(r);
      }, [&](const SweepProgress& p) { last = p; });
      EXPECT_EQ(n, range.end - range.begin);
      ASSERT_EQ(rows.size(), static_cast<std::size_t>(n));
      for (long long i = 0; i < n; ++i) {
        EXPECT_EQ(ks[i], range.begin + i) << jobs;
        EXPECT_EQ(rows[i], expected[range.begin + i]) << jobs << " threads, run " << range.begin + i;
      }
      EXPECT_EQ(last.done, n);
      EXPECT_EQ(last.total, n);
    }
  }
}

TEST(SweepPool, CancelStopsWithinARunAndDeliversAContiguousPrefix) {
  const Sweep sw = sweep(1, 400, 20000);  // 400 runs of 20000 steps: ≈ 0.2 s on 2 threads, so a cancel after run 3 leaves most undone
  std::atomic<bool> cancel{false};
  SweepPoolOptions o;
  o.jobs = 2;
  o.cancel = &cancel;
  long long next = 0;
  bool in_order = true;
  std::chrono::steady_clock::time_point cancelled_at;
  const long long n = run_sweep_pool(sw, {0, sw.runs()}, o, [&](long long k, const SweepRow&) {
    in_order = in_order && k == next++;
    if (k == 3) {
      cancelled_at = std::chrono::steady_clock::now();
      cancel = true;
    }
  });
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - cancelled_at).count();
  EXPECT_TRUE(in_order);
  EXPECT_GE(n, 4);
  EXPECT_LT(n, sw.runs());
  EXPECT_EQ(n, next);
  EXPECT_LT(ms, 100.0);  // each worker finishes at most the run it is in (one 20000-step run ≈ 1 ms)
}

TEST(SweepPool, AnExceptionInACallbackReachesTheCaller) {
  const Sweep sw = sweep(2, 50, 100);
  SweepPoolOptions o;
  o.jobs = 2;
  EXPECT_THROW(run_sweep_pool(sw, {0, sw.runs()}, o, [](long long k, const SweepRow&) {
    if (k == 10) throw std::runtime_error("disk full");
  }), std::runtime_error);
}

// The gate shared with interactive solves: workers hold every slot while nobody waits, give one
// to an interactive request within its wait (a full gate of interactive slots still refuses at
// once), and take it back when the request is done.
TEST(SweepPool, WorkersYieldTheirGateSlotsToInteractiveRequests) {
  using quadlab::server::SolveGate;
  SolveGate gate(2);
  {
    const SolveGate::Slot a(gate), b(gate);
    const auto t0 = std::chrono::steady_clock::now();
    const SolveGate::Slot c(gate);
    EXPECT_FALSE(c.ok());
    EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::milliseconds(50));
  }
  const Sweep sw = sweep(1, 100000, 1000);
  std::atomic<bool> cancel{false};
  std::atomic<long long> rows{0};
  SweepPoolOptions options;
  options.jobs = 2;
  options.cancel = &cancel;
  options.gate = &gate;
  options.worker_nice = 5;
  std::thread pool([&] { run_sweep_pool(sw, {0, sw.runs()}, options, [&](long long, const SweepRow&) { ++rows; }); });
  const auto wait_until = [](auto pred) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (!pred() && std::chrono::steady_clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    return pred();
  };
  EXPECT_TRUE(wait_until([&] { return gate.batch() == 2; }));
  {
    const SolveGate::Slot interactive(gate);
    EXPECT_TRUE(interactive.ok());
  }
  EXPECT_TRUE(wait_until([&] { return gate.batch() == 2; }));
  cancel = true;
  pool.join();
  EXPECT_EQ(gate.running(), 0);
  EXPECT_GT(rows.load(), 0);
}

}  // namespace
