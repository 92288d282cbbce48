#!/bin/bash
# Instructions executed by the fast quality surface (rovis::control::fastSurface, inclusive; the
# full step-1 grid) on the desk ROI of simulated scene S at 500 lx, counted by valgrind's
# callgrind: a figure that does not change with the load or speed of the machine, unlike the
# benchmark's times (this VM's vary by a factor up to 1.8 between periods). Compare two builds
# of rovis-cli with it. About a minute per scene.
#   scripts/surface_instructions.sh [S] [path/to/rovis-cli]   (default 1, build/app/rovis-cli)
set -euo pipefail
seed=${1:-1}
cli=${2:-build/app/rovis-cli}
command -v valgrind >/dev/null || { echo "valgrind is not installed (apt-get install valgrind)" >&2; exit 1; }
[ -x "$cli" ] || { echo "no rovis-cli at $cli: build it first (scripts/run.sh builds it)" >&2; exit 1; }
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$cli" simulate --seed "$seed" --lux 500 --out "$dir/scene" >/dev/null
valgrind --tool=callgrind --callgrind-out-file="$dir/cg.out" \
  --toggle-collect='rovis::control::fastSurface*' "$cli" surface --calib "$dir/scene/calib.yml" \
  --left "$dir/scene/left.png" --csv "$dir/y.csv" --png "$dir/y.png" >/dev/null 2>&1
total=$(callgrind_annotate "$dir/cg.out" 2>/dev/null | awk '/PROGRAM TOTALS/ && !seen++ {gsub(",", "", $1); print $1}')
echo "fastSurface on scene $seed: $total instructions ($(( total / 1000000 )) M)"
