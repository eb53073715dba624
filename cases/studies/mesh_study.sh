#!/usr/bin/env bash
# Face-mesh study (cases/README.md, "Studies"): the default coupled case
# (cases/coupled-backbone.prm) compared with K specimens at each element
# length of the frame along the faces the grains touch (Q2). The rigid runs
# are the same in every compare, so the elastic ensembles are paired
# specimen by specimen. Writes OUT/mesh_study.csv: per element length and
# amplitude the elastic ensemble's means and 95 % CIs of the stress
# amplitude, secant modulus and damping ratio, their paired relative
# differences to the first element length with 95 % CIs, and the compare's
# elastic over rigid cost (run.json wall_seconds of the cyclic phases).
#   cases/studies/mesh_study.sh [DEMFEM] [SPECIMENS] [OUT] [LENGTHS] [SUB_STEPS]
# LENGTHS: comma-separated element lengths in m, the reference first;
# default 0.001,0.002,0.004 (r, 2r, 4r of the case's grains). SUB_STEPS:
# the `sub steps` of the cycles in every compare (default: the case's, 16;
# the 4r study in cases/README.md ran with auto, m = 4). DEMFEM_RANKS sets the
# MPI ranks of each compare (default 2).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
source "$here/study_common.sh"
demfem=${1:-$root/build/cases/demfem}
specimens=${2:-8}
out=${3:-$root/results/mesh-study}
lengths=${4:-0.001,0.002,0.004}
sub_steps=${5:-}
require_specimens mesh_study.sh "$specimens"
mkdir -p "$out"
labels=()
for length in ${lengths//,/ }; do
  prm="$out/mesh-$length.prm"
  coupled_file "$prm" "$specimens"
  set_entry "$prm" "elastic frame" "element length" "$length"
  [[ -z "$sub_steps" ]] || set_entry "$prm" "elastic frame" "sub steps" "$sub_steps"
  run_compare "$demfem" "$prm" "$out/mesh-$length"
  labels+=("mesh-$length:$length")
done
/usr/bin/python3 "$here/summarize_study.py" mesh "$out" "${labels[@]}"
