#!/usr/bin/env bash
# An unknown DEMFEM_KERNELS (dem/kernel_set.h) stops every demfem command
# with a message naming the variable and the allowed values, a non-zero
# status, and nothing written.
#   kernel_set_bad_input_test.sh DEMFEM PRM WORKDIR
set -uo pipefail
demfem=$1 prm=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
status=0
for command in run sweep compare; do
  if DEMFEM_NO_PLOTS=1 DEMFEM_KERNELS=sse9 "$demfem" $command "$prm" --output "$work/$command" > "$work/$command.log" 2>&1; then
    echo "DEMFEM_KERNELS = sse9 ran ($command)"; status=1
  fi
  grep -q "DEMFEM_KERNELS = sse9 is unknown; allowed: baseline, avx2, or unset" "$work/$command.log" ||
    { echo "DEMFEM_KERNELS = sse9 ($command): not the expected message:"; cat "$work/$command.log"; status=1; }
  [[ ! -e "$work/$command" ]] || { echo "DEMFEM_KERNELS = sse9 ($command) wrote $work/$command"; status=1; }
done
[[ $status -eq 0 ]] && { echo "an unknown DEMFEM_KERNELS stopped run, sweep and compare with the message, nothing written"; rm -rf "$work"; }
exit $status
