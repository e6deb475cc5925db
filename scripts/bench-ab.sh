#!/usr/bin/env bash
# Interleaved A/B of benchmark binaries on a shared machine: ROUNDS rounds, each running every
# binary in turn (3 repetitions each), then the least and the median CPU time of every benchmark
# per binary. The least is the figure to compare: other load only ever adds time.
#   scripts/bench-ab.sh ROUNDS FILTER BINARY...
#   e.g. scripts/bench-ab.sh 6 'Ilqr|Dare' build-before/bench/quadlab_bench build/bench/quadlab_bench
set -euo pipefail
rounds="${1:?rounds}" filter="${2:?benchmark filter}"
shift 2
[ "$#" -ge 1 ] || { echo "bench-ab.sh: give at least one benchmark binary" >&2; exit 2; }
rows=$(mktemp)
trap 'rm -f "$rows"' EXIT
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
for ((r = 0; r < rounds; r++)); do
  for k in $(seq 1 "$#"); do
    "${!k}" --benchmark_filter="$filter" --benchmark_repetitions=3 --benchmark_format=csv 2>/dev/null |
      grep '^"BM' | grep -v '_mean"\|_median"\|_stddev"\|_cv"' | awk -F, -v b="$k" '{gsub(/"/, "", $1); print b, $1, $4, $5}' >>"$rows"
  done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
python3 - "$rows" "$@" <<'PY'
import collections, statistics, sys
times, units, order = collections.defaultdict(list), {}, []
for line in open(sys.argv[1]):
    binary, name, cpu, unit = line.split()
    times[(name, int(binary))].append(float(cpu))
    units[name] = unit
    if name not in order:
        order.append(name)
for k, path in enumerate(sys.argv[2:], 1):
    print(f"[{k}] {path}")
for name in order:
    cells = [f"[{k}] least {min(v):.4g} median {statistics.median(v):.4g}" for k in range(1, len(sys.argv) - 1)
             if (v := times[(name, k)])]
    print(f"{name:28s} {units[name]:3s} " + "   ".join(cells))
PY
