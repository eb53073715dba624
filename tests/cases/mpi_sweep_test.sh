#!/usr/bin/env bash
# A sweep on 2 MPI ranks gives results identical to the serial sweep.
#   mpi_sweep_test.sh DEMFEM MPIEXEC PRM WORKDIR
set -euo pipefail
demfem=$1 mpiexec=$2 prm=$3 work=$4
rm -rf "$work"
export DEMFEM_NO_PLOTS=1
"$demfem" sweep "$prm" --output "$work/serial" > "$work.serial.log" 2>&1 || { cat "$work.serial.log"; exit 1; }
"$mpiexec" --allow-run-as-root --oversubscribe -np 2 "$demfem" sweep "$prm" --output "$work/ranks" > "$work.ranks.log" 2>&1 || { cat "$work.ranks.log"; exit 1; }
status=0
for f in backbone.csv consolidation/history.csv amplitude_01/history.csv amplitude_02/loops.csv amplitude_03/history.csv; do
  if ! cmp -s "$work/serial/$f" "$work/ranks/$f"; then
    echo "differs: $f"; status=1
  fi
done
[[ $(wc -l < "$work/serial/backbone.csv") -eq 4 ]] || { echo "backbone.csv should hold 3 amplitudes"; status=1; }
[[ $status -eq 0 ]] && echo "2 ranks = serial, bitwise"
rm -rf "$work" "$work".*.log
exit $status
