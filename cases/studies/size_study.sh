#!/usr/bin/env bash
# Specimen-size study (cases/README.md, "Studies"): the rigid case
# (cases/rigid-backbone.prm, 20 x 40 grain diameters, about 400 grains)
# scaled to other sizes, each swept at the same three strain amplitudes
# (s0 = 2e-5, 1e-4, 4e-4 m at 40 diameters, scaled with the height) with K
# specimens.
# Writes OUT/size_study.csv: per size and amplitude the number of grains,
# the mean, sd and coefficient of variation over the specimens of the
# stress amplitude and of the secant shear modulus (at the smallest
# amplitude the nearest to G_max), and OUT/size_fit.txt: the exponent of
# cv ~ N^b by least squares in log-log (b = -1/2 if the spread falls as
# for independent sub-volumes).
#   cases/studies/size_study.sh [DEMFEM] [SPECIMENS] [OUT] [SIZES]
# SIZES: comma-separated width x height in grain diameters, default
# 20x40,40x80,80x160 (406, 1711 and 6962 grains for seed 1).
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
source "$here/study_common.sh"
demfem=${1:-$root/build/cases/demfem}
specimens=${2:-4}
out=${3:-$root/results/size-study}
sizes=${4:-20x40,40x80,80x160}
require_specimens size_study.sh "$specimens"
mkdir -p "$out"
labels=()
for size in ${sizes//,/ }; do
  w=${size%x*} h=${size#*x}
  prm="$out/size-$size.prm"
  cp "$root/cases/rigid-backbone.prm" "$prm"
  set_entry "$prm" specimen width "$w"
  set_entry "$prm" specimen height "$h"
  set_entry "$prm" specimen specimens "$specimens"
  # The same strain amplitudes at every height: s0 scaled by h/40.
  set_entry "$prm" "cyclic loading" amplitudes \
    "$(awk -v h="$h" 'BEGIN {printf "%g, %g, %g", 2e-5*h/40, 1e-4*h/40, 4e-4*h/40}')"
  run_sweep "$demfem" "$prm" "$out/size-$size"
  labels+=("size-$size:$size")
done
/usr/bin/python3 "$here/summarize_study.py" size "$out" "${labels[@]}"
