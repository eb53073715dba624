#!/usr/bin/env bash
# A run killed with SIGKILL at a random moment and restarted from its last
# checkpoint finishes with results bitwise identical to the uninterrupted
# run; SIGINT and SIGTERM stop a run with a final checkpoint and status 130.
#   restart_test.sh DEMFEM PRM WORKDIR [KILLS] [DELAY]
# DELAY (s, default 0) is added before the random moment, to kill later
# phases of the run.
set -uo pipefail
demfem=$1 prm=$2 work=$3 kills=${4:-3} delay=${5:-0}
rm -rf "$work"; mkdir -p "$work"
export DEMFEM_NO_PLOTS=1
"$demfem" run "$prm" --output "$work/full" > "$work/full.log" 2>&1 || { cat "$work/full.log"; exit 1; }
status=0
for k in $(seq 1 "$kills"); do
  out="$work/killed_$k"
  "$demfem" run "$prm" --output "$out" > "$out.log" 2>&1 &
  pid=$!
  # Wait for the first checkpoint, then kill at a random moment after it.
  for _ in $(seq 1 600); do [[ -f "$out/checkpoint.h5" ]] && break; sleep 0.05; done
  sleep "$delay"; sleep "0.$(( RANDOM % 10 ))$(( RANDOM % 10 ))"
  if ! kill -9 "$pid" 2>/dev/null; then
    echo "kill $k: the run finished before the kill; nothing to restart"; wait "$pid"; continue
  fi
  wait "$pid" 2>/dev/null
  "$demfem" restart "$out/checkpoint.h5" > "$out.restart.log" 2>&1 || { echo "restart $k failed:"; cat "$out.restart.log"; status=1; continue; }
  grep "restart:" "$out.restart.log"
  for f in history.csv loops.csv; do
    cmp -s "$work/full/$f" "$out/$f" || { echo "kill $k: $f differs from the uninterrupted run"; status=1; }
  done
  [[ -f "$out/checkpoint.h5" ]] && { echo "kill $k: the finished run left its checkpoint"; status=1; }
done
# SIGINT and SIGTERM (a batch system's time limit): a final checkpoint and
# exit status 130.
for signal in INT TERM; do
  out="$work/interrupted_$signal"
  "$demfem" run "$prm" --output "$out" > "$out.log" 2>&1 &
  pid=$!
  for _ in $(seq 1 600); do [[ -f "$out/checkpoint.h5" ]] && break; sleep 0.05; done
  kill -"$signal" "$pid"; wait "$pid"; code=$?
  [[ $code -eq 130 ]] || { echo "SIG$signal: exit status $code, expected 130"; status=1; }
  grep -q "SIG$signal at t = .*demfem restart" "$out.log" || { echo "SIG$signal: no restart hint"; status=1; }
  "$demfem" restart "$out/checkpoint.h5" > "$out.restart.log" 2>&1 || { echo "restart after SIG$signal failed"; cat "$out.restart.log"; status=1; }
  cmp -s "$work/full/history.csv" "$out/history.csv" || { echo "SIG$signal: history differs"; status=1; }
done
[[ $status -eq 0 ]] && { echo "restarts are bitwise identical to the uninterrupted run"; rm -rf "$work"; }
exit $status
