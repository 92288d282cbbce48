#!/usr/bin/env bash
# Builds ROVIS desk and runs the operator application `rovis` on the simulated rig. Without a
# display (no $DISPLAY and no Wayland) it says so and runs the headless demo (`rovis-cli demo`)
# instead. Arguments go to whichever runs (e.g. `--seed 6 --lux 200` for either).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source "$here/deps.sh"
rovis_install_missing
if [ -z "${DISPLAY:-}" ] && [ -z "${WAYLAND_DISPLAY:-}" ]; then
  echo "rovis: no display (\$DISPLAY and \$WAYLAND_DISPLAY are empty): running the headless demo instead"
  rovis_build --target rovis-cli
  exec "$here/../build/app/rovis-cli" demo "$@"
fi
rovis_build --target rovis
# VTK's OpenGL needs GLX: the xcb platform also under Wayland (through Xwayland).
export QT_QPA_PLATFORM="${QT_QPA_PLATFORM:-xcb}"
exec "$here/../build/app/rovis" "$@"
