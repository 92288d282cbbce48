#!/usr/bin/env bash
# Screenshots of the main window on the simulated rig (scene 6, one book highlighted) into
# docs/screenshots/: main-window.png and main-window-high-contrast.png. Uses a private Xvfb.
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
out="$top/docs/screenshots"
mkdir -p "$out"
run() { ROVIS_FORCE_XVFB=1 "$top/tests/ui/run_under_x.sh" "$top/build/app/rovis" --no-settings \
          --seed 6 --after 9000 --select 2 "$@"; }
run --screenshot "$out/main-window.png"
run --high-contrast --screenshot "$out/main-window-high-contrast.png"
run --lang de --screenshot "$out/main-window-de.png"
