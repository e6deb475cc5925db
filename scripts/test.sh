#!/usr/bin/env bash
# Every test: set up, build, then the C++ suites (core, API) under ctest and the browser tests in
# headless Chromium against the real server; the API, nginx and browser suites once more with a
# token.
#   scripts/test.sh                              everything (what CI runs)
#   scripts/test.sh --sanitize address,undefined  the C++ suites under ASan + UBSan (build-asan/)
#   scripts/test.sh --sanitize thread             the session and API suites under TSan (build-tsan/; what CI runs)
#   scripts/test.sh --sanitize thread session|api  one of them
set -euo pipefail
cd "$(dirname "$0")/.."

# Runs `copies` of a gtest binary at once, each with its own log: `repeat` copies run the whole
# suite (with the extra flags), `shard` copies split it (GTEST_TOTAL_SHARDS). Fails if any copy
# does, showing that copy's log; else prints each copy's summary line.
parallel_suite() {
  local binary="$1" copies="$2" mode="$3" pids=() failed=0 k
  shift 3
  for ((k = 0; k < copies; k++)); do
    if [ "$mode" = shard ]; then
      GTEST_TOTAL_SHARDS=$copies GTEST_SHARD_INDEX=$k "$binary" --gtest_brief=1 "$@" >"$binary.$k.log" 2>&1 &
    else
      "$binary" --gtest_brief=1 "$@" >"$binary.$k.log" 2>&1 &
    fi
    pids+=($!)
  done
  for ((k = 0; k < copies; k++)); do
    if wait "${pids[$k]}"; then
      echo "$(basename "$binary") [$mode $k]: $(grep -c '^\[  PASSED  \]' "$binary.$k.log") passing runs, $(grep '^\[==========\]' "$binary.$k.log" | tail -1)"
    else
      failed=1; echo "$(basename "$binary") [$mode $k] FAILED:"; tail -60 "$binary.$k.log"
    fi
  done
  return $failed
}

if [ "${1:-}" = "--sanitize" ]; then
  sanitizers="${2:?--sanitize needs address,undefined or thread}"
  scripts/setup.sh --no-web
  # Debug-level optimisation and line tables only keep the instrumented builds quick to compile on
  # 2 cores; the reports still name file and line.
  case "$sanitizers" in
    thread)  # TSan (gcc): the suites with threads (the session layer; sessions and the HTTP layer in the API suite).
      dir=build-tsan; suites="${3:-session api}"; targets=(--target)
      for suite in $suites; do
        case "$suite" in session|api) targets+=("quadlab_${suite}_tests");; *) echo "test.sh: no TSan suite '$suite' (session, api)" >&2; exit 2;; esac
      done
      config=(-DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1");;
    *)  # ASan + UBSan (clang): every C++ suite, and the libFuzzer targets in the same build (scripts/fuzz.sh).
      dir=build-asan; targets=()
      config=(-DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DQUADLAB_FUZZ=ON);;
  esac
  # The instrumented builds are of the portable instruction set (they check the code, not the ISA).
  scripts/configure.sh "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo "${config[@]}" -DQUADLAB_ARCH=baseline \
        -DQUADLAB_SANITIZE="$sanitizers" -DQUADLAB_BUILD_TESTS=ON -DQUADLAB_BUILD_BENCH=OFF
  cmake --build "$dir" -j"$(nproc)" "${targets[@]}"
  # halt_on_error: a report fails the test that caused it.
  export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1"
  if [ "$sanitizers" = thread ]; then
    # The API suite mostly waits on its clocks, so it runs as 2 gtest shards side by side. The
    # session suite runs 20 times as 2 copies of 10 repeats, one per core (a run is 10 s of wall
    # time for 4 s of CPU): 5 copies at once starved an MPC test's re-planner (12 windows in 20
    # steps, against the 15 it asks for; once in CI).
    for suite in $suites; do
      if [ "$suite" = session ]; then
        parallel_suite "$dir/tests/session/quadlab_session_tests" 2 repeat --gtest_repeat=10
      else
        parallel_suite "$dir/tests/api/quadlab_api_tests" 2 shard
      fi
    done
  else
    (cd "$dir" && ctest --output-on-failure -j3)
  fi
  exit 0
fi

scripts/setup.sh
scripts/build.sh -DQUADLAB_BUILD_TESTS=ON -DQUADLAB_BUILD_BENCH=OFF
(cd build && ctest --output-on-failure -j3)
python3 tests/proxy/test_nginx.py build/server/quadlab
(cd web && npm run test:unit --silent)
(cd web && QUADLAB_BIN="$PWD/../build/server/quadlab" npm run test:e2e --silent)
# Again against servers that require a token (issue 25): the API suite (2 shards side by side),
# nginx in front, and the browser, which logs in through the /?token= link.
token="test-token-$(od -An -N8 -tx1 /dev/urandom | tr -d ' \n')"
QUADLAB_TEST_TOKEN="$token" parallel_suite build/tests/api/quadlab_api_tests 2 shard
python3 tests/proxy/test_nginx.py build/server/quadlab --token
(cd web && QUADLAB_E2E_TOKEN="$token" QUADLAB_BIN="$PWD/../build/server/quadlab" npm run test:e2e --silent)
