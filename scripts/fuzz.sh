#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, clang with ASan + UBSan, in build-asan/: the same build
# as scripts/test.sh --sanitize address,undefined) and runs each for SECONDS (default 60) from the
# seed corpus in tests/fuzz/corpus/<target>/, all at once (on 2 cores, 3 targets share them).
#   scripts/fuzz.sh [SECONDS] [TARGET...]     e.g. scripts/fuzz.sh 30   (CI: 3 targets side by side, 30 s)
# New inputs go to build-asan/fuzz/corpus/<target>/ (the seeds stay as they are); a crash, leak,
# sanitizer report, failed property or input slower than 10 s stops the run, leaves the input in
# build-asan/fuzz/artifacts/<target>/ and fails the script. Reproduce one with
#   build-asan/tests/fuzz/fuzz_<target> build-asan/fuzz/artifacts/<target>/crash-...
set -euo pipefail
cd "$(dirname "$0")/.."

seconds="${1:-60}"; shift || true
targets=("$@"); [ ${#targets[@]} -gt 0 ] || targets=(json_parse spec scan_head)
dir=build-asan

scripts/setup.sh --no-web
scripts/configure.sh "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++-14 \
      -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DQUADLAB_FUZZ=ON \
      -DQUADLAB_SANITIZE=address,undefined -DQUADLAB_ARCH=baseline -DQUADLAB_BUILD_TESTS=ON -DQUADLAB_BUILD_BENCH=OFF
cmake --build "$dir" -j"$(nproc)" $(printf -- '--target fuzz_%s ' "${targets[@]}")

export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
# The targets run side by side (each is one process on one core): SECONDS of wall time in all.
pids=()
for t in "${targets[@]}"; do
  corpus="$dir/fuzz/corpus/$t" artifacts="$dir/fuzz/artifacts/$t"
  mkdir -p "$corpus" "$artifacts"
  echo "fuzz: $t for ${seconds} s"
  "$dir/tests/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -max_len=8192 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "$corpus" "tests/fuzz/corpus/$t" >"$dir/fuzz/$t.log" 2>&1 &
  pids+=($!)
done
status=0
for k in "${!targets[@]}"; do
  t="${targets[$k]}" log="$dir/fuzz/${targets[$k]}.log" corpus="$dir/fuzz/corpus/${targets[$k]}"
  if wait "${pids[$k]}"; then
    result=ok
  else
    result=FAILED; status=1
    grep -E "ERROR|SUMMARY|fuzz property failed|Test unit written" "$log" | head -20 || true
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(grep -oE 'cov: [0-9]+' "$log" | tail -1 || true)
  echo "fuzz: $t $result: ${runs:-?} executions, ${rate:-?} exec/s, ${cov:-cov: ?}, corpus $(ls "$corpus" | wc -l) (log: $log)"
done
exit $status
