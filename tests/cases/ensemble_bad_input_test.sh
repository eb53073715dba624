#!/usr/bin/env bash
# Bad `specimens` (subsection specimen) stop demfem sweep and compare with a
# message naming the file, the subsection, the entry and the allowed range,
# a non-zero status, and nothing written.
#   ensemble_bad_input_test.sh DEMFEM PRM WORKDIR
set -uo pipefail
demfem=$1 prm=$2 work=$3
rm -rf "$work"; mkdir -p "$work"
status=0
i=0
for value in 0 -1 1.5 1000000000 two; do
  for command in sweep compare; do
    i=$((i + 1))
    sed "s/^\( *set specimens *=\).*/\1 $value/" "$prm" > "$work/bad$i.prm"
    if DEMFEM_NO_PLOTS=1 "$demfem" $command "$work/bad$i.prm" --output "$work/out$i" > "$work/log$i" 2>&1; then
      echo "specimens = $value ran ($command)"; status=1
    fi
    grep -q "parameter file '$work/bad$i.prm', subsection 'specimen', entry 'specimens' = '$value'.*allowed: a whole number in \[1, [0-9]*\]" "$work/log$i" ||
      { echo "specimens = $value ($command): not the expected message:"; cat "$work/log$i"; status=1; }
    [[ ! -e "$work/out$i" ]] || { echo "specimens = $value ($command) wrote $work/out$i"; status=1; }
  done
done
[[ $status -eq 0 ]] && { echo "bad specimens stopped with the message, nothing written"; rm -rf "$work"; }
exit $status
