#!/usr/bin/env bash
# demfem sweep of three specimens (doc/design.md §2.11): 2 MPI ranks give
# the serial files bitwise, model.json of the mean backbone carries the
# bootstrap intervals over specimens (every existing key kept), backbone.csv
# holds the means of the specimens' backbone.csv; `snapshot specimens = 1`
# leaves the snapshots to the first specimen and the results unchanged.
#   ensemble_sweep_test.sh DEMFEM MPIEXEC PRM WORKDIR PYTHON
set -euo pipefail
demfem=$1 mpiexec=$2 prm=$3 work=$4 python=$5
rm -rf "$work" "$work".*
mkdir -p "$(dirname "$work")"
export DEMFEM_NO_PLOTS=1
sed 's/^subsection specimen$/subsection specimen\n  set specimens = 3/' "$prm" > "$work.prm"
"$demfem" sweep "$work.prm" --output "$work/serial" > "$work.serial.log" 2>&1 || { cat "$work.serial.log"; exit 1; }
# On the ranks only the first specimen writes its snapshots per cycle: the
# same results.
sed 's/^subsection output$/subsection output\n  set snapshot specimens = 1/' "$work.prm" > "$work.ranks.prm"
"$mpiexec" --allow-run-as-root --oversubscribe -x DEMFEM_NO_PLOTS -np 2 "$demfem" sweep "$work.ranks.prm" --output "$work/ranks" > "$work.ranks.log" 2>&1 || { cat "$work.ranks.log"; exit 1; }
status=0
per_cycle=$(grep -h '^ *set snapshots per cycle' "$work/serial/specimen_01/amplitude_01/parameters.prm" | sed 's/.*= *//')
[[ "$per_cycle" -gt 0 ]] || { echo "the test needs snapshots per cycle > 0 (got '$per_cycle')"; status=1; }
for s in 01 02 03; do
  [[ -e "$work/serial/specimen_$s/amplitude_01/particles.xdmf" ]] ||
    { echo "snapshot specimens = all: specimen_$s wrote no snapshots"; status=1; }
done
[[ -e "$work/ranks/specimen_01/amplitude_01/particles.xdmf" ]] ||
  { echo "snapshot specimens = 1: specimen_01 wrote no snapshots"; status=1; }
for s in 02 03; do
  ! ls "$work/ranks/specimen_$s/amplitude_01/" | grep -q '^particles' ||
    { echo "snapshot specimens = 1: specimen_$s wrote snapshots"; status=1; }
  grep -q '^ *set snapshots per cycle *= 0$' "$work/ranks/specimen_$s/amplitude_01/parameters.prm" ||
    { echo "specimen_$s's parameters.prm does not say snapshots per cycle = 0"; status=1; }
done
files=$(cd "$work/serial" && find . \( -name '*.csv' -o -name 'model.json' \) | sort)
for f in $files; do
  cmp -s "$work/serial/$f" "$work/ranks/$f" || { echo "2 ranks differ from serial: $f"; status=1; }
done
"$python" - "$work/serial" <<'PY' || status=1
import csv, json, sys
d = sys.argv[1]
def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))
model = json.load(open(f"{d}/model.json"))
for key in ("model", "E_max", "sigma_ult", "G_max", "gamma_r", "D_max", "r_squared", "a", "b",
            "a_shear", "b_shear", "tau_max", "r_squared_shear", "r_squared_damping", "n_points", "units"):
    assert key in model, key
ci = model["confidence_intervals"]
assert sorted(ci) == sorted(["initial_modulus", "ultimate_stress", "initial_shear_modulus",
                             "reference_shear_strain", "max_damping_ratio"]), ci
for name, (lo, hi) in ci.items():
    assert lo <= hi, (name, lo, hi)
assert ci["initial_modulus"][0] <= model["E_max"] <= ci["initial_modulus"][1], (model["E_max"], ci)
b = model["bootstrap"]
assert b["n_specimens"] == 3 and b["n_resamples"] == 1000 and 0 < b["n_fitted"] <= 1000, b
specimens = [rows(f"{d}/specimen_0{s}/backbone.csv") for s in (1, 2, 3)]
for s in (1, 2, 3):
    assert "E_max" in json.load(open(f"{d}/specimen_0{s}/model.json"))
top = rows(f"{d}/backbone.csv")
for k, point in enumerate(top):
    for name in ("strain_amplitude", "stress_amplitude", "damping_ratio", "shear_modulus"):
        x = [float(sp[k][name]) for sp in specimens]
        assert float(point[name]) == (0.0 + x[0] + x[1] + x[2]) / 3, (k, name)
print("ensemble sweep: model.json with bootstrap intervals, backbone.csv of the means")
PY
[[ $status -eq 0 ]] && { echo "ensemble sweep: 2 ranks = serial, bitwise (snapshots of the first specimen only); intervals and means checked"; rm -rf "$work" "$work".*; }
exit $status
