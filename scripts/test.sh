#!/usr/bin/env bash
# Builds ROVIS desk and runs every test (GoogleTest suites through CTest).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source "$here/deps.sh"
rovis_install_missing
rovis_build
cd "$here/../build"
ctest --output-on-failure -j"$(nproc)" "$@"
