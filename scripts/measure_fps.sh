#!/usr/bin/env bash
# The live view's update rate on the simulated rig at 1024x768: images shown per second and
# chain results per second, open loop then closed loop (SECONDS each, default 15, after a 3 s
# warm-up). Private Xvfb; the machine should be otherwise idle.
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ROVIS_FORCE_XVFB=1 "$top/tests/ui/run_under_x.sh" "$top/build/app/rovis" --no-settings --seed 6 \
  --measure-fps "${1:-15}"
