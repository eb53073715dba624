#!/usr/bin/env bash
# The ParaView files of an elastic run read by ParaView's own readers
# (paraview_readers.py): the small coupled case of restart-elastic.prm, one
# cycle, then pvpython on its output.
#   paraview_readers_test.sh DEMFEM PRM WORKDIR PVPYTHON
set -euo pipefail
demfem=$1 prm=$2 work=$3 pvpython=$4
if [[ ! -x $pvpython ]]; then
  echo "paraview_readers_test.sh: pvpython not found ('$pvpython'): install the" \
       "Debian packages paraview and python3-paraview (cases/install-dependencies --tests)" >&2
  exit 1
fi
rm -rf "$work" "$work".*
mkdir -p "$(dirname "$work")"
export DEMFEM_NO_PLOTS=1
sed -e 's/^\( *set cycles *=\).*/\1 1/' "$prm" > "$work.prm"
"$demfem" run "$work.prm" --output "$work" > "$work.log" 2>&1 || { cat "$work.log"; exit 1; }
"$pvpython" --force-offscreen-rendering "$(dirname "$0")/paraview_readers.py" "$work"
