#!/usr/bin/env bash
# Checksums of every shipped case's results, to show that a change of the
# code's layout leaves them bitwise as they were: run it with the executable
# before and after the change and compare the two lists.
#   tests/output_checksums.sh DEMFEM WORKDIR > sums.txt
#   diff sums-before.txt sums-after.txt     # no output: bitwise identical
# Each case of cases/ runs with its own command (compare, sweep, scene) and
# one process; then each triaxial case runs once more with `demfem run`
# (its `amplitude`) to a stop time in the cyclic phase, whose checkpoint.h5
# is summed, and is restarted to the end (history.csv, loops.csv). Lists
# history.csv, history.h5, loops.csv, backbone.csv, comparison.csv,
# model.json, particles.csv, walls.csv and checkpoint.h5, one line each:
# `sha256  case/path`. About 15 minutes on 2 cores.
set -euo pipefail
demfem=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
work=$2
root=$(cd "$(dirname "$0")/.." && pwd)
export DEMFEM_NO_PLOTS=1
rm -rf "$work"; mkdir -p "$work"
run() { # name command prm
  local name=$1 command=$2 prm=$3
  (cd "$(dirname "$prm")" && "$demfem" "$command" "$prm" --output "$work/$name") > "$work/$name.log" 2>&1 ||
    { echo "output_checksums.sh: $command $prm failed:" >&2; cat "$work/$name.log" >&2; exit 1; }
}
run coupled-backbone compare "$root/cases/coupled-backbone.prm"
run rigid-backbone sweep "$root/cases/rigid-backbone.prm"
run lattice-backbone sweep "$root/cases/lattice-backbone.prm"
run settling scene "$root/cases/settling/settling.prm"
for name in coupled-backbone rigid-backbone lattice-backbone; do
  prm="$root/cases/$name.prm"
  run "$name-run" run "$prm"
  consolidated=$(sed -n 's/^run: consolidated at t = \([0-9.e+-]*\) s.*/\1/p' "$work/$name-run.log")
  end=$(awk -F, 'END {print $1}' "$work/$name-run/history.csv")
  stop=$(awk -v a="$consolidated" -v b="$end" 'BEGIN {printf "%.9g", 0.5 * (a + b)}')
  { cat "$prm"; printf 'subsection output\n  set stop time = %s\nend\n' "$stop"; } > "$work/$name-stop.prm"
  run "$name-stop" run "$work/$name-stop.prm"
  cp "$work/$name-stop/checkpoint.h5" "$work/$name-stop/checkpoint-at-stop.h5"
  "$demfem" restart "$work/$name-stop/checkpoint.h5" > "$work/$name-restart.log" 2>&1 ||
    { echo "output_checksums.sh: restart of $name failed" >&2; cat "$work/$name-restart.log" >&2; exit 1; }
done
cd "$work"
find . -type f \( -name history.csv -o -name history.h5 -o -name loops.csv -o -name backbone.csv \
  -o -name comparison.csv -o -name model.json -o -name particles.csv -o -name walls.csv \
  -o -name 'checkpoint-at-stop.h5' \) | sed 's|^\./||' | LC_ALL=C sort | xargs sha256sum
