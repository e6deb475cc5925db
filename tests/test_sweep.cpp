// Sweeps: rows against run.hpp, determinism under sharding and arrival order, aggregates against
// hand-computed values.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "quadlab/scenarios.hpp"
#include "quadlab/sweep.hpp"

namespace {

using namespace quadlab;

Spec pushed_hover(double magnitude = 1.0, int horizon = 300) {
  Spec s = *scenario_spec("hover");
  s.horizon = horizon;
  s.disturbance.enabled = true;
  s.disturbance.magnitude = magnitude;
  return s;
}

// Two cells (R = 1 and R = 10) × 5 seeds.
Sweep small_sweep() {
  Sweep sw;
  sw.cells = {pushed_hover(), pushed_hover()};
  sw.cells[1].controller.R = Vec2::Constant(10.0);
  sw.seeds = {3, 1, 4, 15, 9};
  return sw;
}

std::vector<SweepRow> rows_of(const Sweep& sw, RunRange range) {
  std::vector<SweepRow> rows;
  PlanCache cache;
  run_sweep_range(sw, range, cache, [&](long long, const SweepRow& r) { rows.push_back(r); });
  return rows;
}

TEST(Sweep, RowIsTheMetricsOfRunWithThatSeed) {
  const Sweep sw = small_sweep();
  const std::vector<SweepRow> rows = rows_of(sw, {0, sw.runs()});
  ASSERT_EQ(rows.size(), 10u);
  for (const SweepRow& row : rows) {
    Spec spec = sw.cells[row.cell];
    spec.disturbance.seed = row.seed;
    const RunResult r = run(spec);  // the oracle: one whole run, planned and flown from scratch
    EXPECT_EQ(row.cost, r.metrics.cost);
    EXPECT_EQ(row.max_position_error, r.metrics.max_position_error);
    EXPECT_EQ(row.rms_position_error, r.metrics.rms_position_error);
    EXPECT_EQ(row.max_abs_u, std::max(std::abs(r.metrics.u_min_seen), std::abs(r.metrics.u_max_seen)));
    EXPECT_EQ(row.saturated_steps, r.metrics.saturated_steps);
    const Vec6 e = r.trajectory.z.back() - r.trajectory.z_des.back();
    EXPECT_DOUBLE_EQ(row.final_error, std::sqrt(e[kX] * e[kX] + e[kY] * e[kY]));
    EXPECT_EQ(row.status, r.plan.solver.status);
    EXPECT_EQ(row.iterations, r.plan.solver.iterations);
    EXPECT_FALSE(row.lost);
  }
  // Run order: cell-major, seeds in the sweep's order.
  EXPECT_EQ(rows[0].cell, 0);
  EXPECT_EQ(rows[0].seed, 3u);
  EXPECT_EQ(rows[5].cell, 1);
  EXPECT_EQ(rows[6].seed, 1u);
  // Different seeds push differently.
  EXPECT_NE(rows[0].cost, rows[1].cost);
}

// MPC re-plans in flight, so a sweep cannot plan its cell once: each row is the whole run (red
// when an MPC cell went through the plan-once path: it flew one 100-step window and then the
// fall-back LQR, so its cost differed from run()'s).
TEST(Sweep, AnMpcRowIsTheWholeMpcRunWithThatSeed) {
  Sweep sw;
  sw.cells = {pushed_hover(1.0, 200)};
  sw.cells[0].controller.type = ControllerType::mpc;
  sw.seeds = {2, 5};
  const std::vector<SweepRow> rows = rows_of(sw, {0, sw.runs()});
  ASSERT_EQ(rows.size(), 2u);
  for (const SweepRow& row : rows) {
    Spec spec = sw.cells[0];
    spec.disturbance.seed = row.seed;
    const RunResult r = run(spec);
    ASSERT_TRUE(r.mpc);
    EXPECT_EQ(row.cost, r.metrics.cost);
    EXPECT_EQ(row.max_position_error, r.metrics.max_position_error);
    EXPECT_EQ(row.saturated_steps, r.metrics.saturated_steps);
    EXPECT_EQ(row.iterations, r.plan.solver.iterations + r.mpc->iterations);
  }
  EXPECT_NE(rows[0].cost, rows[1].cost);
}

TEST(Sweep, RowOfASaturatingRunIsTheMetricsOfRunToo) {
  Sweep sw;
  sw.cells = {pushed_hover(2.0)};
  sw.cells[0].controller.u_min = Vec2::Constant(2.0);  // hover is 2.943 N a rotor: pushes hit both limits
  sw.cells[0].controller.u_max = Vec2::Constant(3.5);
  sw.seeds = {1, 2, 3};
  for (const SweepRow& row : rows_of(sw, {0, sw.runs()})) {
    Spec spec = sw.cells[0];
    spec.disturbance.seed = row.seed;
    const RunResult r = run(spec);
    EXPECT_GT(row.saturated_steps, 0);
    EXPECT_EQ(row.saturated_steps, r.metrics.saturated_steps);
    EXPECT_EQ(row.cost, r.metrics.cost);
    EXPECT_EQ(row.max_abs_u, std::max(std::abs(r.metrics.u_min_seen), std::abs(r.metrics.u_max_seen)));
    EXPECT_EQ(row.rms_position_error, r.metrics.rms_position_error);
  }
}

TEST(Sweep, SameSweepTwiceGivesIdenticalRows) {
  const Sweep sw = small_sweep();
  EXPECT_EQ(rows_of(sw, {0, sw.runs()}), rows_of(sw, {0, sw.runs()}));
}

TEST(Sweep, ShardsCoverTheRunsOnceAndMergeToTheSingleRun) {
  const Sweep sw = small_sweep();
  const std::vector<SweepRow> whole = rows_of(sw, {0, sw.runs()});
  for (int n : {1, 2, 3, 4, 7, 10, 13}) {
    std::vector<SweepRow> joined;
    long long expect_begin = 0;
    for (int i = 0; i < n; ++i) {
      const RunRange r = shard_range(sw.runs(), i, n);
      EXPECT_EQ(r.begin, expect_begin) << i << "/" << n;
      expect_begin = r.end;
      const std::vector<SweepRow> part = rows_of(sw, r);  // a fresh plan cache, as on another machine
      joined.insert(joined.end(), part.begin(), part.end());
    }
    EXPECT_EQ(expect_begin, sw.runs());
    EXPECT_EQ(joined, whole) << n << " shards";
  }
  // 2 shards merged in a shuffled order == 1 shard, exactly.
  SweepAggregator one(5), merged(5);
  for (const SweepRow& r : whole) one.add(r);
  std::vector<SweepRow> a = rows_of(sw, shard_range(sw.runs(), 0, 2)), b = rows_of(sw, shard_range(sw.runs(), 1, 2));
  a.insert(a.end(), b.begin(), b.end());
  std::shuffle(a.begin(), a.end(), std::mt19937(7));
  for (const SweepRow& r : a) EXPECT_TRUE(merged.add(r));
  EXPECT_FALSE(merged.add(a.front()));  // a shard given twice
  EXPECT_EQ(merged.finish(), one.finish());
}

SweepRow synthetic(int cell, std::uint64_t seed, double v, bool lost, bool success) {
  SweepRow r;
  r.cell = cell;
  r.seed = seed;
  r.cost = v;
  r.max_position_error = 2 * v;
  r.rms_position_error = v / 4;
  r.max_abs_u = 10 + v;
  r.saturated_steps = static_cast<int>(v);
  r.final_error = v / 100;
  r.iterations = 1;
  r.lost = lost;
  r.success = success;
  return r;
}

TEST(Sweep, AggregatesMatchHandComputedOrderStatistics) {
  // Cell 0: cost 1..20 (seed s has cost s), in reverse order of arrival.
  // mean 10.5; p50 = ⌈0.5·20⌉ = 10th smallest = 10; p95 = ⌈0.95·20⌉ = 19th = 19; max 20.
  // Cell 1: costs {3, 1, 2}: mean 2; p50 = ⌈1.5⌉ = 2nd = 2; p95 = ⌈2.85⌉ = 3rd = 3.
  SweepAggregator agg;
  for (int s = 20; s >= 1; --s) agg.add(synthetic(0, s, s, s == 20, s <= 15));
  agg.add(synthetic(1, 7, 3, false, true));
  agg.add(synthetic(1, 8, 1, false, true));
  agg.add(synthetic(1, 9, 2, false, false));
  const std::vector<CellAggregate> cells = agg.finish();
  ASSERT_EQ(cells.size(), 2u);
  const CellAggregate& c0 = cells[0];
  EXPECT_EQ(c0.runs, 20);
  EXPECT_EQ(c0.lost, 1);
  EXPECT_EQ(c0.successes, 15);
  EXPECT_DOUBLE_EQ(c0.success_rate, 0.75);
  EXPECT_EQ(c0[SweepMetric::cost], (Summary{10.5, 10, 19, 20}));
  EXPECT_EQ(c0[SweepMetric::max_position_error], (Summary{21, 20, 38, 40}));
  EXPECT_EQ(c0[SweepMetric::saturated_steps], (Summary{10.5, 10, 19, 20}));
  EXPECT_DOUBLE_EQ(c0[SweepMetric::final_error].p95, 0.19);
  EXPECT_EQ(c0[SweepMetric::iterations], (Summary{1, 1, 1, 1}));
  const CellAggregate& c1 = cells[1];
  EXPECT_EQ(c1.cell, 1);
  EXPECT_EQ(c1[SweepMetric::cost], (Summary{2, 2, 3, 3}));
  EXPECT_EQ(c1[SweepMetric::max_abs_u], (Summary{12, 12, 13, 13}));
  EXPECT_DOUBLE_EQ(c1.success_rate, 2.0 / 3.0);
}

TEST(Sweep, ACompleteCellIsSummarizedAsItsLastRowArrives) {
  SweepAggregator agg(2);
  EXPECT_TRUE(agg.add(synthetic(0, 1, 1, false, true)));
  EXPECT_TRUE(agg.add(synthetic(0, 2, 3, false, true)));
  EXPECT_FALSE(agg.add(synthetic(0, 2, 3, false, true)));  // already summarized
  const std::vector<CellAggregate> cells = agg.finish();
  ASSERT_EQ(cells.size(), 1u);
  EXPECT_EQ(cells[0][SweepMetric::cost], (Summary{2, 1, 3, 3}));
}

TEST(Sweep, HardPushesLoseTheVehicleAndNoPushesSucceed) {
  Sweep sw;
  sw.cells = {pushed_hover(200.0), pushed_hover(0.0)};
  sw.seeds = {1};
  const std::vector<SweepRow> rows = rows_of(sw, {0, 2});
  EXPECT_TRUE(rows[0].lost);
  EXPECT_GT(rows[0].max_position_error, sw.settings.lost_distance);
  EXPECT_FALSE(rows[0].success);
  EXPECT_FALSE(rows[1].lost);
  EXPECT_TRUE(rows[1].success);
  EXPECT_LT(rows[1].final_error, 1e-9);
}

TEST(Sweep, StopEndsTheRangeEarly) {
  const Sweep sw = small_sweep();
  PlanCache cache;
  int calls = 0;
  const long long done = run_sweep_range(sw, {0, sw.runs()}, cache, [](long long, const SweepRow&) {},
                                         [&] { return ++calls > 3; });
  EXPECT_EQ(done, 3);
}

}  // namespace
