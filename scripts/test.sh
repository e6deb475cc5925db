#!/usr/bin/env bash
# Every test: set up, build, then the C++ suites (core, API) under ctest and the browser tests in
# headless Chromium against the real server.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh -DQUADLAB_BUILD_TESTS=ON -DQUADLAB_BUILD_BENCH=OFF
(cd build && ctest --output-on-failure -j2)
(cd web && QUADLAB_BIN="$PWD/../build/server/quadlab" npm run test:e2e --silent)
