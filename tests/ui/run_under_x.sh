#!/usr/bin/env bash
# Runs a GUI test binary on X: the current display if there is one, else a private Xvfb
# (xvfb-run -a picks a free display number). Mesa's llvmpipe renders Qt's and VTK's OpenGL.
set -euo pipefail
export QT_QPA_PLATFORM=xcb
export LIBGL_ALWAYS_SOFTWARE=1
if [ -n "${DISPLAY:-}" ] && [ -z "${ROVIS_FORCE_XVFB:-}" ]; then
  exec "$@"
fi
if ! command -v xvfb-run >/dev/null; then
  echo "run_under_x.sh: no DISPLAY and no xvfb-run (apt-get install xvfb xauth)" >&2
  exit 1
fi
exec xvfb-run -a -s "-screen 0 1920x1080x24 -nolisten tcp" "$@"
