#!/usr/bin/env bash
# Window study (cases/README.md, "Sub-stepping"): the default coupled case
# (cases/coupled-backbone.prm) compared with K specimens for each FE window
# m and stiffness-proportional damping α_K of the frame in the cycles
# (`sub steps`, `cyclic rayleigh stiffness`), paired specimen by specimen
# with the first setting (the consolidation is the file's in all, so the
# same seeds give the same consolidated specimens). Writes OUT/window_study.csv: per setting and amplitude the elastic
# ensemble's means and 95 % CIs of the stress amplitude, secant modulus and
# damping ratio, their paired relative differences to the first setting
# with 95 % CIs, and the compare's elastic over rigid cost (run.json
# wall_seconds of the cyclic phases).
#   cases/studies/window_study.sh [DEMFEM] [SPECIMENS] [OUT] [SEED] [AMPLITUDES] [SETTINGS]
# SEED: the first specimen's seed (default 1). AMPLITUDES: the s0 list
# (default "2e-5, 1e-4, 4e-4": the smallest, a middle and a large one).
# SETTINGS: M/ALPHA_K pairs, the first the reference (default
# "1/1e-5 16/1e-5 8/auto": m = 1 and the shipped m = 16 at the shipped
# α_K of the cycles, and m = 8 with the consolidation's α_K = 1e-6 s
# throughout, the shipped setting before). DEMFEM_RANKS sets the MPI ranks of
# each compare (default 2).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
source "$here/study_common.sh"
demfem=${1:-$root/build/cases/demfem}
specimens=${2:-8}
out=${3:-$root/results/window-study}
seed=${4:-1}
amplitudes=${5:-2e-5, 1e-4, 4e-4}
settings=${6:-1/1e-5 16/1e-5 8/auto}
require_specimens window_study.sh "$specimens"
[[ $seed =~ ^[0-9]+$ && $seed -ge 1 ]] ||
  { echo "window_study.sh: SEED = $seed; need an integer >= 1" >&2; exit 2; }
for setting in $settings; do
  [[ $setting =~ ^[0-9]+/([0-9.eE+-]+|auto)$ ]] ||
    { echo "window_study.sh: setting '$setting'; need M/ALPHA_K (ALPHA_K a number or auto), e.g. 16/1e-5" >&2; exit 2; }
done
mkdir -p "$out"
labels=()
for setting in $settings; do
  m=${setting%/*}
  damping=${setting#*/}
  name="window-m$m-ak$damping"
  prm="$out/$name.prm"
  coupled_file "$prm" "$specimens"
  set_entry "$prm" specimen seed "$seed"
  set_entry "$prm" "cyclic loading" amplitudes "$amplitudes"
  set_entry "$prm" "elastic frame" "sub steps" "$m"
  set_entry "$prm" "elastic frame" "cyclic rayleigh stiffness" "$damping"
  run_compare "$demfem" "$prm" "$out/$name"
  labels+=("$name:m$m/$damping")
done
/usr/bin/python3 "$here/summarize_study.py" window "$out" "${labels[@]}"
