#!/usr/bin/env bash
# Load test of the quadlab server on 127.0.0.1: starts `quadlab serve`, drives it, prints the
# figures as JSON, stops it. Bounded: each phase runs --seconds (default 5), and the whole run is
# killed after 5 minutes whatever happens.
#   tests/load/load.sh [--binary build/server/quadlab] [--seconds 5] [--json figures.json]
set -euo pipefail
cd "$(dirname "$0")/../.."
exec timeout --kill-after=10 300 python3 tests/load/load.py "$@"
