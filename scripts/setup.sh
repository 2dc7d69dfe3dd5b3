#!/usr/bin/env bash
# Installs the Debian 12 packages airgrain needs (only those missing), then configures and builds.
# Idempotent: a second call installs nothing and rebuilds only what changed (ccache when present).
# Usage: scripts/setup.sh [build-dir]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"

packages=(build-essential cmake pkg-config ccache libdeal.ii-dev libeigen3-dev libcgal-dev
          libhdf5-dev libgtest-dev libgmock-dev libbenchmark-dev libpng-dev liggghts openmpi-bin)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "airgrain setup: installing missing Debian packages: ${missing[*]}"
  sudo_cmd=()
  if [[ $(id -u) -ne 0 ]]; then sudo_cmd=(sudo); fi
  "${sudo_cmd[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends \
    "${missing[@]}"
fi

launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"
  # hits across clones in other folders (CI builds a fresh clone elsewhere)
  export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}"
fi
if [[ ! -f "$build/CMakeCache.txt" ]]; then
  cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release "${launcher[@]}"
fi
jobs="$(nproc)"
cmake --build "$build" -j "$jobs"
