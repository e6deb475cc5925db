#!/usr/bin/env bash
# The dashboard: set up, build, and serve it. Prints the URL; Ctrl-C stops it.
#   scripts/run.sh [--port 8080] [--host 127.0.0.1]
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh -DQUADLAB_BUILD_TESTS=OFF -DQUADLAB_BUILD_BENCH=OFF
exec build/server/quadlab serve --web-root web/dist "$@"
