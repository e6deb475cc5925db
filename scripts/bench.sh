#!/usr/bin/env bash
# The benchmarks (Google Benchmark), with medians over repetitions.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/configure.sh build -DCMAKE_BUILD_TYPE=Release -DQUADLAB_BUILD_BENCH=ON
cmake --build build -j"$(nproc)" --target quadlab_bench
# The machine is shared: print its load before and after, and read CPU time when it is high.
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
build/bench/quadlab_bench --benchmark_repetitions=5 --benchmark_report_aggregates_only=true "$@"
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
