#!/usr/bin/env bash
# Installs the Debian 12 packages the build needs, only those that are missing. Sourced by
# scripts/run.sh and scripts/test.sh.
set -euo pipefail

ROVIS_PACKAGES=(
  cmake ninja-build g++ ccache pkg-config
  libopencv-dev libeigen3-dev nlohmann-json3-dev
  libgtest-dev libbenchmark-dev
  # The operator GUI (rovis): Qt 6 widgets + OpenGL widgets, lrelease/lupdate for the
  # translations, VTK 9 (its non-Qt modules only are used), and for the GUI tests and
  # screenshots an X server with Mesa's llvmpipe.
  qt6-base-dev libqt6opengl6-dev qt6-tools-dev qt6-tools-dev-tools qt6-l10n-tools libgl-dev libvtk9-dev
  xvfb xauth libgl1-mesa-dri libglx-mesa0 python3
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
  # The GUI is required here (the option would otherwise turn itself off without Qt6/VTK).
  cmake -S "$top" -B "$top/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DROVIS_BUILD_GUI=ON >/dev/null
  cmake --build "$top/build" -j"$(nproc)" "$@"
}
