#!/usr/bin/env bash
# The closing line of a sweep names only the files it wrote: with
# DEMFEM_NO_PLOTS=1 no .png, and every file it names exists.
#   closing_lines_test.sh DEMFEM PRM WORKDIR
set -euo pipefail
demfem=$1 prm=$2 work=$3
rm -rf "$work" "$work.log"
export DEMFEM_NO_PLOTS=1
"$demfem" sweep "$prm" --output "$work" > "$work.log" 2>&1 || { cat "$work.log"; exit 1; }
status=0
line=$(grep "results in" "$work.log" || true)
[[ -n $line ]] || { echo "no closing line:"; cat "$work.log"; exit 1; }
echo "$line"
list=$(sed -n 's/.*results in [^ ]* (\(.*\))$/\1/p' <<< "$line")
[[ -n $list ]] || { echo "the closing line lists no files"; status=1; }
IFS=',' read -ra names <<< "$list"
for name in "${names[@]}"; do
  name=${name# }
  [[ -e "$work/$name" ]] || { echo "named but not written: $name"; status=1; }
  [[ $name != *.png ]] || { echo "a plot named with DEMFEM_NO_PLOTS=1: $name"; status=1; }
done
for name in backbone.csv model.json; do
  [[ ! -e "$work/$name" || $list == *"$name"* ]] || { echo "written but not named: $name"; status=1; }
done
[[ $status -eq 0 ]] && echo "the closing line names only written files"
rm -rf "$work" "$work.log"
exit $status
