#!/usr/bin/env bash
# Platen-model study (cases/README.md, "Platen model"): the default coupled
# case (cases/coupled-backbone.prm) compared with K specimens with the
# platens as the full continuum and statically condensed onto their faces
# (`platen model`, doc/design.md §2.7, "Condensed platens"). The rigid runs
# are the same in both compares, so the elastic ensembles are paired
# specimen by specimen. Writes OUT/platen_model_study.csv: per model and
# amplitude the elastic ensemble's means and 95 % CIs of the stress
# amplitude, secant modulus and damping ratio, their paired relative
# differences to the continuum with 95 % CIs, and the compare's elastic
# over rigid cost (run.json wall_seconds of the cyclic phases).
#   cases/studies/platen_model_study.sh [DEMFEM] [SPECIMENS] [OUT] [SEED]
# SEED: the first specimen's seed (default 1). DEMFEM_RANKS sets the MPI
# ranks of each compare (default 2).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
source "$here/study_common.sh"
demfem=${1:-$root/build/cases/demfem}
specimens=${2:-8}
out=${3:-$root/results/platen-model-study}
seed=${4:-1}
require_specimens platen_model_study.sh "$specimens"
[[ $seed =~ ^[0-9]+$ && $seed -ge 1 ]] ||
  { echo "platen_model_study.sh: SEED = $seed; need an integer >= 1" >&2; exit 2; }
mkdir -p "$out"
labels=()
for model in continuum condensed; do
  prm="$out/platen-$model.prm"
  coupled_file "$prm" "$specimens"
  set_entry "$prm" specimen seed "$seed"
  set_entry "$prm" "elastic frame" "platen model" "$model"
  run_compare "$demfem" "$prm" "$out/platen-$model"
  labels+=("platen-$model:$model")
done
/usr/bin/python3 "$here/summarize_study.py" platen_model "$out" "${labels[@]}"
