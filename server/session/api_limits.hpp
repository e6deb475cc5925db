#pragma once
// The request limits of the API, written once: the codec validates against them, the OpenAPI
// schemas and the configs' defaults take them from here (docs/API.md states them). In the lowest
// layer, so the sweep layer's config can use them too. A live session's bounds: live_limits.hpp.
#include <cstddef>

namespace quadlab::server {

inline constexpr int kMaxHorizon = 100000;
// iLQR iterations of one solve (controller.max_iterations, controller.mpc.max_iterations).
inline constexpr int kMaxIlqrIterations = 1000;
// iLQR work cap, in steps × iterations: horizon × max_iterations above this is a 422 on
// controller.max_iterations, so no request holds a core for long. The worst accepted request, a
// box-DDP flip of 100000 steps × 40 iterations in [0, 10], takes 1.95 s of CPU (user time, 2-core
// dev machine); with kMaxScheduleSegments, LQR and TV-LQR over 100000 steps take 0.25 and 0.43 s.
// The study's tasks (1000 steps × 100 iterations) use 2.5% of it. Controller mpc counts its whole
// run against the same budget (spec_validate.cpp, mpc_resolve_work; docs/API.md, "MPC work").
inline constexpr long long kIlqrWorkBudget = 4'000'000;
// Each step looks its segment up in the schedule, so a long one multiplies every pass over the
// horizon; the study's schedules have three.
inline constexpr std::size_t kMaxScheduleSegments = 100;

// Comparisons: variants per request, characters per variant name.
inline constexpr int kMaxCompareVariants = 8;
inline constexpr std::size_t kMaxVariantName = 64;

// Sweep documents; beyond them parse_sweep answers 422 naming the field.
inline constexpr int kMaxSweepCells = 10'000;          // the grid's product, field "grid"
inline constexpr int kMaxSweepSeeds = 100'000;         // field "seeds"
inline constexpr long long kMaxSweepRuns = 1'000'000;  // cells × seeds, field "seeds"
// Σ over cells of horizon × seeds, field "seeds": 10⁹ closed-loop steps is about 2 minutes of one
// core for LQR hover (bench/bench_sweep.cpp).
inline constexpr long long kMaxSweepSteps = 1'000'000'000;
// Sweeps a server keeps (finished ones evicted oldest first; beyond, 429) and runs at once.
inline constexpr int kMaxSweeps = 8;
inline constexpr int kMaxRunningSweeps = 1;

}  // namespace quadlab::server
