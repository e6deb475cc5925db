#!/usr/bin/env bash
# Installs what quadlab needs on Debian bookworm (apt, as root or with sudo), then the web app's
# npm packages. Safe to run again: it skips what is already there.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake ninja-build pkg-config libeigen3-dev nlohmann-json3-dev libcli11-dev
          libcpp-httplib-dev libssl-dev zlib1g-dev libbrotli-dev libgtest-dev libgmock-dev
          libbenchmark-dev chromium
          clang-14 libclang-rt-14-dev  # the ASan/UBSan build and the libFuzzer targets (scripts/fuzz.sh)
          nginx python3                # the reverse-proxy test (tests/proxy; its service is not used), the soak
          curl jq                      # the README's examples (tests/readme)
          slurm-wlm munge)             # the one-node Slurm test of sweeps (tests/slurm; no service is enabled)
command -v node >/dev/null 2>&1 || packages+=(nodejs npm)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  echo "setup: installing ${missing[*]}"
  $SUDO apt-get -o DPkg::Lock::Timeout=600 update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get -o DPkg::Lock::Timeout=600 install -y -qq "${missing[@]}"
fi

# The lockfile pins the web packages; npm ci only when it changed since the last install.
[ "${1:-}" = "--no-web" ] && exit 0
if [ ! -f web/node_modules/.package-lock.json ] || [ web/package-lock.json -nt web/node_modules/.package-lock.json ]; then
  (cd web && npm ci --no-audit --no-fund)
fi
