#!/usr/bin/env bash
# Installs the Debian 12 packages the build needs, only those that are missing. Sourced by
# scripts/run.sh and scripts/test.sh.
set -euo pipefail

ROVIS_PACKAGES=(
  cmake ninja-build g++ ccache pkg-config
  libopencv-dev libeigen3-dev nlohmann-json3-dev
  libgtest-dev libbenchmark-dev
)

rovis_install_missing() {
  local missing=()
  for p in "${ROVIS_PACKAGES[@]}" "$@"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -gt 0 ]; then
    echo "rovis: installing missing packages: ${missing[*]}"
    local sudo=""
    [ "$(id -u)" -ne 0 ] && sudo="sudo"
    $sudo apt-get update -q
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
  fi
}

rovis_build() {
  local top
  top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
  cmake -S "$top" -B "$top/build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$top/build" -j"$(nproc)" "$@"
}
