#!/usr/bin/env bash
# Coupled against rigid: the cyclic phase of `demfem run` on one parameter
# file with `boundary = elastic` and with `boundary = rigid` (same specimen,
# same number of DEM steps), REPETITIONS times each, alternating. Prints the
# cyclic-phase wall seconds of every run (run.json: wall_seconds), the
# spread and the medians of each kind of run and their ratio, and where the
# elastic runs' extra time went (run.json: boundary_seconds: FE solve, load
# assembly, segment update, load accumulation; medians). A third run in each
# repetition has the elastic frame with `overlap solves = false` (every FE
# step solved whole before its DEM sub-steps), for the gain of the overlap
# in the same invocation.
#   tests/bench/bench_coupled.sh [DEMFEM] [FILE.prm] [REPETITIONS]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
demfem=${1:-$root/build/cases/demfem}
prm=${2:-$root/cases/coupled-backbone.prm}
repetitions=${3:-5}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export DEMFEM_NO_PLOTS=1
sed 's/^\( *set boundary *=\).*/\1 elastic/' "$prm" > "$work/elastic.prm"
sed 's/^\( *set boundary *=\).*/\1 rigid/' "$prm" > "$work/rigid.prm"
# The entry goes first in its subsection (added if the file has none).
if grep -q '^ *subsection elastic frame' "$work/elastic.prm"; then
  sed 's/^\( *subsection elastic frame\)/\1\n  set overlap solves = false/' \
    "$work/elastic.prm" > "$work/whole.prm"
else
  { cat "$work/elastic.prm"; printf 'subsection elastic frame\n  set overlap solves = false\nend\n'; } > "$work/whole.prm"
fi
declare -A times
for k in $(seq 1 "$repetitions"); do
  for b in rigid elastic whole; do
    "$demfem" run "$work/$b.prm" --output "$work/$b-$k" > "$work/$b-$k.log" 2>&1 ||
      { cat "$work/$b-$k.log"; exit 1; }
    t=$(sed -n 's/.*"wall_seconds": *\([0-9.e+-]*\).*/\1/p' "$work/$b-$k/run.json")
    times[$b]="${times[$b]:-} $t"
    echo "$b run $k: cyclic phase $t s"
  done
done
median() { tr ' ' '\n' | sed '/^$/d' | sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : 0.5*(a[NR/2]+a[NR/2+1]))}'; }
spread() { tr ' ' '\n' | sed '/^$/d' | sort -g | awk 'NR == 1 {lo = $1} {hi = $1} END {printf "%.3g-%.3g s", lo, hi}'; }
r=$(echo "${times[rigid]}" | median)
e=$(echo "${times[elastic]}" | median)
w=$(echo "${times[whole]}" | median)
echo "spread of the runs: rigid $(echo "${times[rigid]}" | spread), elastic $(echo "${times[elastic]}" | spread), without the overlap $(echo "${times[whole]}" | spread)"
echo "median cyclic phase: rigid $r s, elastic $e s, elastic/rigid $(awk -v e="$e" -v r="$r" 'BEGIN {printf "%.2f", e/r}')"
echo "without the overlap (overlap solves = false): $w s, elastic/rigid $(awk -v w="$w" -v r="$r" 'BEGIN {printf "%.2f", w/r}'), elastic/without $(awk -v e="$e" -v w="$w" 'BEGIN {printf "%.3f", e/w}')"
/usr/bin/python3 - "$work" "$repetitions" <<'PY'
import json, statistics, sys
work, n = sys.argv[1], int(sys.argv[2])
runs = [json.load(open(f"{work}/elastic-{k}/run.json")) for k in range(1, n + 1)]
total = statistics.median(r["wall_seconds"] for r in runs)
parts = runs[0]["boundary_seconds"].keys()
line = ", ".join(
    f"{p} {statistics.median(r['boundary_seconds'][p] for r in runs):.3g} s"
    f" ({100 * statistics.median(r['boundary_seconds'][p] / r['wall_seconds'] for r in runs):.0f} %)"
    for p in parts)
print(f"elastic runs, median of the parts: {line}")
PY
