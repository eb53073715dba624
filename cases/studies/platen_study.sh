#!/usr/bin/env bash
# Platen-thickness study (cases/README.md, "Platen thickness"): the default
# coupled case (cases/coupled-backbone.prm) compared with K specimens at
# each thickness of the steel platens. The platens' outer faces are held
# (the load cell) or prescribed (the loading piston), so a platen only
# carries the specimen's stress through its thickness; a thinner one has
# fewer DOFs and a cheaper FE step. The rigid runs are the same in every
# compare, so the elastic ensembles are paired specimen by specimen.
# Writes OUT/platen_study.csv: per thickness and amplitude the elastic
# ensemble's means and 95 % CIs of the stress amplitude, secant modulus and
# damping ratio, their paired relative differences to the first thickness
# with 95 % CIs, and the compare's elastic over rigid cost (run.json
# wall_seconds of the cyclic phases).
#   cases/studies/platen_study.sh [DEMFEM] [SPECIMENS] [OUT] [THICKNESSES] [MASS]
# THICKNESSES: comma-separated platen thicknesses in m, the reference
# first; default 0.01,0.001 (10 r and r of the case's grains). MASS: keep
# (every platen gets the reference's mass: the density of the platen
# material, 3 in the case, scaled by the reference thickness over its own;
# the density enters only the FE mass) or steel (the default: the
# material's own density). DEMFEM_RANKS sets the MPI ranks of each compare
# (default 2).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
source "$here/study_common.sh"
demfem=${1:-$root/build/cases/demfem}
specimens=${2:-8}
out=${3:-$root/results/platen-study}
thicknesses=${4:-0.01,0.001}
mass=${5:-steel}
require_specimens platen_study.sh "$specimens"
[[ $mass == keep || $mass == steel ]] ||
  { echo "platen_study.sh: MASS = $mass; allowed: keep or steel" >&2; exit 2; }
reference=${thicknesses%%,*}
density=$(sed -n '/^ *subsection material 3/,/^ *end/s/^ *set density *= *//p' "$root/cases/coupled-backbone.prm")
mkdir -p "$out"
labels=()
for thickness in ${thicknesses//,/ }; do
  prm="$out/platen-$thickness.prm"
  coupled_file "$prm" "$specimens"
  set_entry "$prm" "elastic frame" "platen thickness" "$thickness"
  [[ $mass == steel ]] ||
    set_entry "$prm" "material 3" density "$(awk -v d="$density" -v r="$reference" -v t="$thickness" 'BEGIN {printf "%.10g", d * r / t}')"
  run_compare "$demfem" "$prm" "$out/platen-$thickness"
  labels+=("platen-$thickness:$thickness")
done
/usr/bin/python3 "$here/summarize_study.py" platen "$out" "${labels[@]}"
