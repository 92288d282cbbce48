#!/bin/bash
# Instructions executed by the recognition chain (rovis::pipeline::recognizeStereo, inclusive) on
# the first K simulated scenes at 500 lx, counted by valgrind's callgrind: a figure that does not
# change with the load or speed of the machine, unlike the benchmark's times (this VM's vary by
# +-20 % from one run to the next). Compare two builds of rovis-cli with it.
#   scripts/chain_instructions.sh [K] [path/to/rovis-cli]   (default 2, build/app/rovis-cli)
set -euo pipefail
k=${1:-2}
cli=${2:-build/app/rovis-cli}
command -v valgrind >/dev/null || { echo "valgrind is not installed (apt-get install valgrind)" >&2; exit 1; }
[ -x "$cli" ] || { echo "no rovis-cli at $cli: build it first (scripts/run.sh builds it)" >&2; exit 1; }
out=$(mktemp)
log=$(mktemp)
trap 'rm -f "$out" "$log"' EXIT
if ! valgrind --tool=callgrind --callgrind-out-file="$out" \
  --toggle-collect='rovis::pipeline::recognizeStereo*' "$cli" demo --scenes "$k" >/dev/null 2>"$log"; then
  # Valgrind 3.19's simulated CPU reports RDTSCP even where the host hides it (some VMs); libhwy,
  # loaded through OpenCV's videoio (libavcodec, libjxl), then runs it in its initialiser.
  if grep -q "Unrecognised instruction" "$log"; then
    echo "valgrind cannot run rovis-cli on this host (an instruction it does not simulate):" >&2
    grep -m1 -A1 "Unrecognised instruction" "$log" >&2
  else
    tail -5 "$log" >&2
  fi
  exit 1
fi
total=$(callgrind_annotate "$out" 2>/dev/null | awk '/PROGRAM TOTALS/ && !seen++ {gsub(",", "", $1); print $1}')
echo "recognizeStereo over scenes 1-$k: $total instructions ($(( total / k / 1000000 )) M per stereo pair)"
