#!/usr/bin/env bash
# Builds the C++ (Release, into build/) and the web app (into web/dist).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/configure.sh build -DCMAKE_BUILD_TYPE=Release "$@"
cmake --build build -j"$(nproc)"
(cd web && npm run build --silent)
