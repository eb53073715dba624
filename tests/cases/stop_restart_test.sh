#!/usr/bin/env bash
# A run stopped by `output/stop time` in the middle of every stage of the
# protocol (settling, consolidation against the rigid walls, against the
# elastic frame after its take-over, the cyclic phase) and continued with
# `demfem restart` finishes with results bitwise identical to the
# uninterrupted run. The stop times come from the uninterrupted run itself,
# so every stage is hit whatever the machine's speed (the kills of
# restart_test.sh land where the timing puts them).
#   stop_restart_test.sh DEMFEM PRM WORKDIR
set -uo pipefail
demfem=$1 prm=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
export DEMFEM_NO_PLOTS=1
"$demfem" run "$prm" --output "$work/full" > "$work/full.log" 2>&1 || { cat "$work/full.log"; exit 1; }
# Stage boundaries: the last settling row of history.csv, the take-over and
# the end of consolidation from the log, the last row.
settled=$(awk -F, '$2 == "settle" {t = $1} END {print t}' "$work/full/history.csv")
consolidated=$(sed -n 's/^run: consolidated at t = \([0-9.e+-]*\) s.*/\1/p' "$work/full.log")
taken_over=$(sed -n 's/^run: the elastic frame takes over at t = \([0-9.e+-]*\) s/\1/p' "$work/full.log")
end=$(awk -F, 'END {print $1}' "$work/full/history.csv")
[[ -n $settled && -n $consolidated && -n $end ]] || { echo "cannot read the stages of the run"; cat "$work/full.log"; exit 1; }
mid() { awk -v a="$1" -v b="$2" 'BEGIN {printf "%.9g", 0.5 * (a + b)}'; }
stops=("$(mid 0 "$settled") settle")
if [[ -n $taken_over ]]; then
  stops+=("$(mid "$settled" "$taken_over") consolidate,")
  stops+=("$(mid "$taken_over" "$consolidated") consolidate (against the elastic frame),")
else
  stops+=("$(mid "$settled" "$consolidated") consolidate,")
fi
stops+=("$(mid "$consolidated" "$end") cyclic")
status=0
for k in "${!stops[@]}"; do
  t=${stops[$k]%% *} phase=${stops[$k]#* }
  out="$work/stopped_$k"
  { cat "$prm"; printf 'subsection output\n  set stop time = %s\nend\n' "$t"; } > "$work/stop_$k.prm"
  "$demfem" run "$work/stop_$k.prm" --output "$out" > "$out.log" 2>&1 || { echo "stop at $t: exit status $?"; cat "$out.log"; status=1; continue; }
  grep -q "^run: stopped at t = " "$out.log" || { echo "stop at $t: the run did not stop"; cat "$out.log"; status=1; continue; }
  [[ -f "$out/checkpoint.h5" && ! -f "$out/loops.csv" ]] || { echo "stop at $t: no checkpoint, or results of a finished run"; status=1; continue; }
  "$demfem" restart "$out/checkpoint.h5" > "$out.restart.log" 2>&1 || { echo "restart from $t failed:"; cat "$out.restart.log"; status=1; continue; }
  grep "^restart:" "$out.restart.log"
  grep -q "^restart: t = .* s, phase $phase" "$out.restart.log" || { echo "stop at $t: expected the restart in phase '$phase'"; status=1; }
  for f in history.csv loops.csv; do
    cmp -s "$work/full/$f" "$out/$f" || { echo "stop at $t: $f differs from the uninterrupted run"; status=1; }
  done
  [[ -f "$out/checkpoint.h5" ]] && { echo "stop at $t: the finished run left its checkpoint"; status=1; }
done
[[ $status -eq 0 ]] && { echo "runs stopped in every stage and restarted are bitwise identical to the uninterrupted run"; rm -rf "$work"; }
exit $status
