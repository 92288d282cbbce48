#!/usr/bin/env bash
# The seven sets a change to the chain is checked on (docs/paper-notes.md, nineteenth and
# twentieth sessions): scenes 1-100, seeds 101-200 and 201-300 at 500 lx, scenes 1-100 with
# other sensor noise (--noise-seed 1000) and in full window daylight, the 60 dark pairs of the
# closed loop (15-60 lx), and the VTK renders of scenes 1-100. About 5 minutes on 2 cores.
#   scripts/measure_sets.sh OUTDIR [BINDIR]   run them with BINDIR's rovis-cli and
#                                             rovis_vtk_scenes (default: build/app, build/bench)
#   scripts/measure_sets.sh --compare A B     per-scene books found / false detections of two
#                                             such OUTDIRs, times left out: "same" or the diff
set -euo pipefail
top="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
sets=(sim seeds s201 noise day dark vtk)

strip_times() { sed -E 's/, [0-9.]+ ms.*//; s/[0-9.]+ ms per stereo pair//' "$1"; }

if [ "${1:-}" = "--compare" ]; then
  [ $# -eq 3 ] || { echo "usage: $0 --compare OUTDIR_A OUTDIR_B" >&2; exit 2; }
  status=0
  for s in "${sets[@]}"; do
    for d in "$2" "$3"; do
      [ -f "$d/$s.txt" ] || { echo "$d/$s.txt is missing: run $0 $d first" >&2; exit 1; }
    done
    if diff <(strip_times "$2/$s.txt") <(strip_times "$3/$s.txt") >/dev/null; then
      echo "$s: same"
    else
      echo "$s: differs"
      diff <(strip_times "$2/$s.txt") <(strip_times "$3/$s.txt") | head -20 || true
      status=1
    fi
  done
  exit $status
fi

if [ $# -lt 1 ] || [ $# -gt 2 ] || [ "${1#-}" != "$1" ]; then
  echo "usage: $0 OUTDIR [BINDIR] | --compare A B" >&2
  exit 2
fi
out=$1
if [ $# -eq 2 ]; then
  cli=$2/rovis-cli
  vtk=$2/rovis_vtk_scenes
else
  cli=$top/build/app/rovis-cli
  vtk=$top/build/bench/rovis_vtk_scenes
fi
for b in "$cli" "$vtk"; do
  [ -x "$b" ] || { echo "no $b: build it first (scripts/test.sh builds both)" >&2; exit 1; }
done
mkdir -p "$out"
keep() { grep -E "^summary|^scene|^pair|^closed|^open loop" || true; }
# Two at a time (the machine's two cores); each writes its own file.
"$cli" demo --scenes 100 2>&1 | keep > "$out/sim.txt" &
"$cli" demo --seed 101 --scenes 100 2>&1 | keep > "$out/seeds.txt"
wait
"$cli" demo --seed 201 --scenes 100 2>&1 | keep > "$out/s201.txt" &
"$cli" demo --scenes 100 --noise-seed 1000 2>&1 | keep > "$out/noise.txt"
wait
"$cli" demo --scenes 100 --daylight 1 2>&1 | keep > "$out/day.txt" &
"$cli" evaluate --pairs 60 --min-lux 15 --max-lux 60 --methods closed --out "$out/dark" 2>&1 |
  keep > "$out/dark.txt"
wait
"$top/tests/ui/run_under_x.sh" "$vtk" --scenes 100 2>&1 | keep > "$out/vtk.txt"
for s in "${sets[@]}"; do
  printf "%-6s " "$s"
  grep -E "^summary|^open loop|^closed" "$out/$s.txt" |
    grep -oE "found [0-9]+ of [0-9]+ books|[0-9]+ of [0-9]+ detections false" | tr '\n' ' '
  echo
done
