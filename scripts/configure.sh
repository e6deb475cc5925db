#!/usr/bin/env bash
# Configures a build folder for Ninja:  scripts/configure.sh DIR [CMAKE ARGS...]
# Ninja compiles a target's sources while the libraries it links are still being built, which
# Make does not: a fresh build with tests and benchmarks took 424 s on 2 cores, against 580 s.
# A folder configured before with another generator starts over (CMake cannot switch in place).
set -euo pipefail
cd "$(dirname "$0")/.."
dir="${1:?build folder}"
shift
if [ -f "$dir/CMakeCache.txt" ] && ! grep -q '^CMAKE_GENERATOR:INTERNAL=Ninja$' "$dir/CMakeCache.txt"; then
  rm -rf "$dir/CMakeCache.txt" "$dir/CMakeFiles"
fi
cmake -G Ninja -S . -B "$dir" "$@" >/dev/null
