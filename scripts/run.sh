#!/usr/bin/env bash
# Builds ROVIS desk and runs the main job: for now the headless demo on the simulated desk
# (simulate a scene, detect the books, print their poses against the ground truth).
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
source "$here/deps.sh"
rovis_install_missing
rovis_build --target rovis-cli
exec "$here/../build/app/rovis-cli" demo "$@"
