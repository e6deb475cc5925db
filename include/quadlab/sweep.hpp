#pragma once
// Monte-Carlo robustness sweeps: one closed-loop run (run.hpp) per (grid cell, seed), a row of
// metrics per run, and per-cell aggregates computed from the rows.
//
// A sweep is a list of resolved cell specs (the server builds them from a base spec and a grid over
// spec paths) and a list of push seeds. Its runs are numbered k = cell · S + s (S = seeds.size(),
// s the seed's index), so a row depends only on (cell, seed) and any split of 0..K−1 into shards
// gives the same rows. Aggregates sort each cell's rows by seed first, so they do not depend on the
// order rows arrive in, and merging shards gives exactly the aggregates of one run.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <vector>

#include "quadlab/nearest_rank.hpp"
#include "quadlab/run.hpp"

namespace quadlab {

struct SweepSettings {
  double success_tolerance = 0.1;  // m: a run succeeds when its final error is below this and it is not lost
  double lost_distance = 10.0;     // m: a position error beyond this at any step means the run is lost
};

struct Sweep {
  std::vector<Spec> cells;           // one complete, validated spec per grid cell
  std::vector<std::uint64_t> seeds;  // disturbance.seed of each run of a cell; distinct
  SweepSettings settings;

  long long runs() const { return static_cast<long long>(cells.size()) * static_cast<long long>(seeds.size()); }
};

// Run k of a sweep with S seeds per cell: cell k / S, seed index k % S.
struct RunIndex {
  int cell = 0;
  int seed_index = 0;
};
inline RunIndex run_index(long long k, std::size_t seeds) {
  const auto S = static_cast<long long>(seeds);
  return {static_cast<int>(k / S), static_cast<int>(k % S)};
}

// Shard i of n (0 ≤ i < n) takes runs [⌊iK/n⌋, ⌊(i+1)K/n⌋): contiguous, so a shard plans few cells.
struct RunRange {
  long long begin = 0;
  long long end = 0;
};
inline RunRange shard_range(long long runs, int i, int n) {
  return {runs * i / n, runs * (i + 1) / n};
}

// One run's row. Any metric that is not finite (a blown-up run) is stored as +∞, so rows order
// totally and a row written as text and read back aggregates the same.
struct SweepRow {
  int cell = 0;
  std::uint64_t seed = 0;
  double cost = 0.0;                // J of the flown trajectory
  double max_position_error = 0.0;  // m, max over n of ‖(x, y)_n − (x, y)_des,n‖
  double rms_position_error = 0.0;  // m
  double max_abs_u = 0.0;           // N, max over steps and rotors of |u|
  int saturated_steps = 0;          // steps with a rotor at a thrust limit
  double final_error = 0.0;         // m, ‖(x, y)_N − (x, y)_des,N‖
  // Left the state range (some |z_n| component ≥ kStateLimit, or not finite) or strayed more than
  // settings.lost_distance from the reference at some step.
  bool lost = false;
  bool success = false;             // !lost and final_error < settings.success_tolerance
  SolveStatus status = SolveStatus::converged;  // the plan's solver
  int iterations = 0;

  friend bool operator==(const SweepRow&, const SweepRow&) = default;
};

namespace detail {
inline double finite_or_inf(double x) { return std::isfinite(x) ? x : INFINITY; }
}  // namespace detail

// The row of a run whose plan is `plan` (make_plan(spec, spec.initial_state)), flown with the
// pushes of `seed`. Equals the row of run(spec with disturbance.seed = seed): the plan does not
// depend on the pushes, so a sweep plans each cell once and flies it for every seed. The loop is
// simulate() and evaluate() fused, with their operations in their order (so the doubles are the
// same), keeping no trajectory: no allocation and one pass per run.
inline SweepRow fly_row(const Spec& spec, const Plan& plan, int cell, std::uint64_t seed, const SweepSettings& settings) {
  DisturbanceSpec d = spec.disturbance;
  d.seed = seed;
  const PlanarQuadrotor model(spec.model);
  const Problem& p = plan.problem;
  const int N = plan.policy.size();
  Pushes pushes(d);
  constexpr double kAtLimit = 1e-9;  // as evaluate() counts a rotor at its limit
  double J = 0.0, sum_sq = 0.0, max_sq = 0.0, u_lo = INFINITY, u_hi = -INFINITY;
  int saturated = 0;
  bool in_range = true;
  const auto track = [&](int n, const Vec6& z) {
    const double e2 = position_error_sq(z, p.z_des[n]);
    max_sq = std::max(max_sq, e2);
    sum_sq += e2;
    in_range = in_range && in_state_range(z);
  };
  Vec6 z = spec.initial_state;
  for (int i = 0; i < N; ++i) {
    track(i, z);
    const Vec6 z_i = z;
    const Vec2 u = closed_loop_step(model, plan.policy, i, i, z, pushes);
    J += p.stage_cost(i, z_i, u);
    u_lo = std::min(u_lo, u.minCoeff());
    u_hi = std::max(u_hi, u.maxCoeff());
    saturated += (((u - p.u_min).array() <= kAtLimit).any() || ((p.u_max - u).array() <= kAtLimit).any()) ? 1 : 0;
  }
  track(N, z);
  J = J + p.terminal_cost(z);
  if (N == 0) u_lo = u_hi = 0.0;

  SweepRow row;
  row.cell = cell;
  row.seed = seed;
  row.cost = detail::finite_or_inf(J);
  row.max_position_error = detail::finite_or_inf(std::sqrt(max_sq));
  row.rms_position_error = detail::finite_or_inf(std::sqrt(sum_sq / static_cast<double>(N + 1)));
  row.max_abs_u = detail::finite_or_inf(std::max(std::abs(u_lo), std::abs(u_hi)));
  row.saturated_steps = saturated;
  row.final_error = detail::finite_or_inf(std::sqrt(position_error_sq(z, p.z_des[N])));
  row.lost = !(row.max_position_error <= settings.lost_distance) || !in_range;
  row.success = !row.lost && row.final_error < settings.success_tolerance;
  row.status = plan.solver.status;
  row.iterations = plan.solver.iterations;
  return row;
}

// MPC re-solves during the flight, so its plan depends on the pushes: each of its (cell, seed)
// runs is a whole run().
inline SweepRow run_row(const Spec& spec, int cell, std::uint64_t seed, const SweepSettings& settings) {
  Spec seeded = spec;
  seeded.disturbance.seed = seed;
  const RunResult r = run(seeded);
  const Metrics& m = r.metrics;
  const Trajectory& tr = r.trajectory;
  bool in_range = true;
  for (const Vec6& z : tr.z) in_range = in_range && in_state_range(z);
  SweepRow row;
  row.cell = cell;
  row.seed = seed;
  row.cost = detail::finite_or_inf(m.cost);
  row.max_position_error = detail::finite_or_inf(m.max_position_error);
  row.rms_position_error = detail::finite_or_inf(m.rms_position_error);
  row.max_abs_u = detail::finite_or_inf(std::max(std::abs(m.u_min_seen), std::abs(m.u_max_seen)));
  row.saturated_steps = m.saturated_steps;
  const Vec6& z = tr.z.back();
  const Vec6& z_des = tr.z_des.back();
  row.final_error = detail::finite_or_inf(std::sqrt(position_error_sq(z, z_des)));
  row.lost = !(row.max_position_error <= settings.lost_distance) || !in_range;
  row.success = !row.lost && row.final_error < settings.success_tolerance;
  row.status = r.plan.solver.status;
  row.iterations = r.plan.solver.iterations + static_cast<int>(r.mpc ? r.mpc->iterations : 0);
  return row;
}

// The last cell a worker planned, so consecutive runs of one cell plan it once.
struct PlanCache {
  int cell = -1;
  Plan plan;
};

// Runs [range.begin, range.end) of the sweep in order, calling on_row(k, row) after each;
// stop() (if set) is asked before each run, and true ends the range early. Returns the runs done.
template <class OnRow>
long long run_sweep_range(const Sweep& sweep, RunRange range, PlanCache& cache, OnRow&& on_row,
                          const std::function<bool()>& stop = {}) {
  long long done = 0;
  for (long long k = range.begin; k < range.end; ++k) {
    if (stop && stop()) break;
    const RunIndex at = run_index(k, sweep.seeds.size());
    const Spec& spec = sweep.cells[at.cell];
    if (spec.controller.type == ControllerType::mpc) {
      on_row(k, run_row(spec, at.cell, sweep.seeds[at.seed_index], sweep.settings));
      ++done;
      continue;
    }
    if (cache.cell != at.cell) {
      cache.plan = make_plan(spec, spec.initial_state);
      cache.cell = at.cell;
    }
    on_row(k, fly_row(spec, cache.plan, at.cell, sweep.seeds[at.seed_index], sweep.settings));
    ++done;
  }
  return done;
}

// ---- Aggregates ----------------------------------------------------------------------------

// mean, p50, p95 and max of one metric over a cell's runs. Percentiles are exact order
// statistics (nearest rank): p_q = the ⌈q·n⌉-th smallest value, so each is one of the rows'
// values. The mean sums in seed order.
struct Summary {
  double mean = 0.0;
  double p50 = 0.0;
  double p95 = 0.0;
  double max = 0.0;

  friend bool operator==(const Summary&, const Summary&) = default;
};

inline Summary summarize(std::vector<double> values) {
  Summary s;
  if (values.empty()) return s;
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / static_cast<double>(values.size());
  std::sort(values.begin(), values.end());
  s.p50 = nearest_rank(values, 0.50);
  s.p95 = nearest_rank(values, 0.95);
  s.max = values.back();
  return s;
}

// The metrics a cell is summarized over, in the order the codec writes them.
enum class SweepMetric { cost, max_position_error, rms_position_error, max_abs_u, saturated_steps, final_error, iterations };
inline constexpr int kSweepMetrics = 7;
template <> struct EnumNames<SweepMetric> {
  static constexpr std::array<std::string_view, kSweepMetrics> names{
      "cost", "max_position_error", "rms_position_error", "max_abs_u", "saturated_steps", "final_error", "iterations"};
};

inline double metric_of(const SweepRow& r, SweepMetric m) {
  switch (m) {
    case SweepMetric::cost: return r.cost;
    case SweepMetric::max_position_error: return r.max_position_error;
    case SweepMetric::rms_position_error: return r.rms_position_error;
    case SweepMetric::max_abs_u: return r.max_abs_u;
    case SweepMetric::saturated_steps: return r.saturated_steps;
    case SweepMetric::final_error: return r.final_error;
    case SweepMetric::iterations: return r.iterations;
  }
  return 0.0;
}

struct CellAggregate {
  int cell = 0;
  int runs = 0;
  int lost = 0;
  int successes = 0;
  double success_rate = 0.0;  // successes / runs
  std::array<Summary, kSweepMetrics> metrics{};  // indexed by SweepMetric

  const Summary& operator[](SweepMetric m) const { return metrics[static_cast<int>(m)]; }
  friend bool operator==(const CellAggregate&, const CellAggregate&) = default;
};

// The aggregate of one cell's rows, in any order (they are sorted by seed here).
inline CellAggregate aggregate_cell(std::vector<SweepRow> rows) {
  std::sort(rows.begin(), rows.end(), [](const SweepRow& a, const SweepRow& b) { return a.seed < b.seed; });
  CellAggregate a;
  a.cell = rows.empty() ? 0 : rows.front().cell;
  a.runs = static_cast<int>(rows.size());
  for (const SweepRow& r : rows) {
    a.lost += r.lost ? 1 : 0;
    a.successes += r.success ? 1 : 0;
  }
  a.success_rate = rows.empty() ? 0.0 : static_cast<double>(a.successes) / a.runs;
  std::vector<double> values(rows.size());
  for (int m = 0; m < kSweepMetrics; ++m) {
    for (std::size_t i = 0; i < rows.size(); ++i) values[i] = metric_of(rows[i], static_cast<SweepMetric>(m));
    a.metrics[m] = summarize(values);
  }
  return a;
}

// Rows in, aggregates out, in any arrival order. When runs_per_cell is known, a cell is
// summarized as soon as its last row arrives and its rows are dropped, so a sweep that delivers
// rows in run order holds about one cell's rows at a time; finish() summarizes what is left.
// A second row for the same (cell, seed) is refused (add returns false).
class SweepAggregator {
 public:
  explicit SweepAggregator(int runs_per_cell = 0) : runs_per_cell_(runs_per_cell) {}

  bool add(const SweepRow& row) {
    if (done_.count(row.cell)) return false;
    std::vector<SweepRow>& rows = pending_[row.cell];
    for (const SweepRow& r : rows)
      if (r.seed == row.seed) return false;
    rows.push_back(row);
    ++rows_;
    if (runs_per_cell_ > 0 && static_cast<int>(rows.size()) == runs_per_cell_) {
      done_.emplace(row.cell, aggregate_cell(std::move(rows)));
      pending_.erase(row.cell);
    }
    return true;
  }

  long long rows() const { return rows_; }

  // Every cell seen, by cell index.
  std::vector<CellAggregate> finish() {
    for (auto& [cell, rows] : pending_) done_.emplace(cell, aggregate_cell(std::move(rows)));
    pending_.clear();
    std::vector<CellAggregate> out;
    out.reserve(done_.size());
    for (const auto& [cell, a] : done_) out.push_back(a);
    return out;
  }

 private:
  int runs_per_cell_;
  long long rows_ = 0;
  std::map<int, std::vector<SweepRow>> pending_;
  std::map<int, CellAggregate> done_;
};

}  // namespace quadlab
