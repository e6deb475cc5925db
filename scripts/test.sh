#!/usr/bin/env bash
# Every test: set up, build, then the C++ suites (core, API) under ctest and the browser tests in
# headless Chromium against the real server.
#   scripts/test.sh                              everything (what CI runs)
#   scripts/test.sh --sanitize address,undefined  the C++ suites under ASan + UBSan (build-asan/)
#   scripts/test.sh --sanitize thread             the session and API suites under TSan (build-tsan/)
#   scripts/test.sh --sanitize thread session     the session suite alone under TSan (what CI runs)
set -euo pipefail
cd "$(dirname "$0")/.."

if [ "${1:-}" = "--sanitize" ]; then
  sanitizers="${2:?--sanitize needs address,undefined or thread}"
  scripts/setup.sh --no-web
  # Debug-level optimisation and line tables only keep the instrumented builds quick to compile on
  # 2 cores; the reports still name file and line.
  case "$sanitizers" in
    thread)  # TSan (gcc): the suites with threads (the session layer; sessions and the HTTP layer in the API suite).
      dir=build-tsan; targets=(--target quadlab_session_tests)
      [ "${3:-}" = session ] || targets+=(quadlab_api_tests)
      config=(-DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1");;
    *)  # ASan + UBSan (clang): every C++ suite, and the libFuzzer targets in the same build (scripts/fuzz.sh).
      dir=build-asan; targets=()
      config=(-DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" -DQUADLAB_FUZZ=ON);;
  esac
  # A build directory configured with another compiler starts over.
  if [ -f "$dir/CMakeCache.txt" ]; then
    is_clang=$(grep -c '^CMAKE_CXX_COMPILER:.*clang' "$dir/CMakeCache.txt" || true)
    if [ "$is_clang" != "$([ "$dir" = build-asan ] && echo 1 || echo 0)" ]; then rm -rf "$dir/CMakeCache.txt" "$dir/CMakeFiles"; fi
  fi
  cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo "${config[@]}" \
        -DQUADLAB_SANITIZE="$sanitizers" -DQUADLAB_BUILD_TESTS=ON -DQUADLAB_BUILD_BENCH=OFF >/dev/null
  cmake --build "$dir" -j"$(nproc)" "${targets[@]}"
  # halt_on_error: a report fails the test that caused it.
  export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  export TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1"
  if [ "$sanitizers" = thread ]; then
    "$dir"/tests/session/quadlab_session_tests --gtest_brief=1 --gtest_repeat=20
    [ "${3:-}" = session ] || "$dir"/tests/api/quadlab_api_tests --gtest_brief=1
  else
    (cd "$dir" && ctest --output-on-failure -j2)
  fi
  exit 0
fi

scripts/setup.sh
scripts/build.sh -DQUADLAB_BUILD_TESTS=ON -DQUADLAB_BUILD_BENCH=OFF
(cd build && ctest --output-on-failure -j2)
python3 tests/proxy/test_nginx.py build/server/quadlab
(cd web && npm run test:unit --silent)
(cd web && QUADLAB_BIN="$PWD/../build/server/quadlab" npm run test:e2e --silent)
