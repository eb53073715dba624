#!/usr/bin/env bash
# Loading-rate study (cases/README.md, "Studies"): the rigid case
# (cases/rigid-backbone.prm) swept at two amplitudes with K specimens at
# 10, 30 and 100 Hz. Writes OUT/rate_study.csv: per frequency and
# amplitude the mean and 95 % CI over the specimens of the stress
# amplitude, the secant modulus and the damping ratio, and the largest
# inertial number I = eps_dot d sqrt(rho/p) of the runs (run.json); the
# loading is quasi-static while I < 1e-3 (doc/design.md §2.6.1).
#   cases/studies/rate_study.sh [DEMFEM] [SPECIMENS] [OUT] [AMPLITUDES]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
source "$here/study_common.sh"
demfem=${1:-$root/build/cases/demfem}
specimens=${2:-4}
out=${3:-$root/results/rate-study}
amplitudes=${4:-5e-5, 2e-4}
require_specimens rate_study.sh "$specimens"
mkdir -p "$out"
for f in 10 30 100; do
  prm="$out/rate-$f.prm"
  cp "$root/cases/rigid-backbone.prm" "$prm"
  set_entry "$prm" "cyclic loading" amplitudes "$amplitudes"
  set_entry "$prm" "cyclic loading" frequency "$f"
  set_entry "$prm" specimen specimens "$specimens"
  run_sweep "$demfem" "$prm" "$out/f$f"
done
/usr/bin/python3 "$here/summarize_study.py" rate "$out" f10:10 f30:30 f100:100
