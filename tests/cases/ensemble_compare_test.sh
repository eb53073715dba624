#!/usr/bin/env bash
# demfem compare of an ensemble (doc/design.md §2.11): two specimens × two
# amplitudes on 1 and on 2 MPI ranks give the same files bitwise; the
# folder specimen_02 holds what a single-specimen run with seed + 1 writes;
# comparison.csv, backbone.csv and backbone_ensemble.csv hold the ensemble
# statistics of the specimens' own files; the verdict table is printed.
# `summarize_study.py pool` of the ensemble, and of the two single-specimen
# compares with seeds 1 and 2, gives comparison.csv's paired statistics;
# a seed given twice stops it.
#   ensemble_compare_test.sh DEMFEM MPIEXEC PRM WORKDIR PYTHON
set -euo pipefail
demfem=$1 mpiexec=$2 prm=$3 work=$4 python=$5
rm -rf "$work" "$work".*
mkdir -p "$(dirname "$work")"
export DEMFEM_NO_PLOTS=1
"$demfem" compare "$prm" --output "$work/serial" > "$work.serial.log" 2>&1 || { cat "$work.serial.log"; exit 1; }
"$mpiexec" --allow-run-as-root --oversubscribe -x DEMFEM_NO_PLOTS -np 2 "$demfem" compare "$prm" --output "$work/ranks" > "$work.ranks.log" 2>&1 || { cat "$work.ranks.log"; exit 1; }
# The second specimen alone: seed 2, one specimen.
sed -e 's/^\( *set specimens *=\).*/\1 1\n  set seed = 2/' "$prm" > "$work.single.prm"
"$demfem" compare "$work.single.prm" --output "$work/single" > "$work.single.log" 2>&1 || { cat "$work.single.log"; exit 1; }
sed -e 's/^\( *set specimens *=\).*/\1 1/' "$prm" > "$work.single1.prm"
"$demfem" compare "$work.single1.prm" --output "$work/single1" > "$work.single1.log" 2>&1 || { cat "$work.single1.log"; exit 1; }
status=0
# Every table and model of the ensemble, 2 ranks against serial (run.json
# records the ranks and the wall time: not compared).
files=$(cd "$work/serial" && find . \( -name '*.csv' -o -name 'model.json' -o -name 'parameters.prm' \) | sort)
[[ $(echo "$files" | wc -l) -ge 20 ]] || { echo "too few files in the ensemble: $files"; status=1; }
for f in $files; do
  # parameters.prm records the output directory, which differs.
  cmp -s <(grep -v 'output directory' "$work/serial/$f") <(grep -v 'output directory' "$work/ranks/$f") ||
    { echo "2 ranks differ from serial: $f"; status=1; }
done
for b in rigid elastic; do
  for f in backbone.csv consolidation/history.csv amplitude_01/loops.csv amplitude_01/history.csv \
           amplitude_02/loops.csv amplitude_02/history.csv; do
    cmp -s "$work/serial/$b/specimen_02/$f" "$work/single/$b/$f" ||
      { echo "specimen_02 differs from the single run with seed 2: $b/$f"; status=1; }
  done
  # Its parameters are the single run's (but for the output directory).
  cmp -s <(grep -v 'output directory' "$work/serial/$b/specimen_02/amplitude_01/parameters.prm") \
         <(grep -v 'output directory' "$work/single/$b/amplitude_01/parameters.prm") ||
    { echo "specimen_02's parameters.prm is not the single run's with seed 2 ($b)"; status=1; }
  [[ ! -e "$work/single/$b/specimen_01" ]] || { echo "one specimen wrote specimen folders"; status=1; }
  [[ ! -e "$work/serial/$b/amplitude_01" ]] || { echo "an ensemble wrote amplitude folders at the top"; status=1; }
done
grep -q "specimens for +-5 %" "$work.serial.log" || { echo "no verdict table for the file's target half width (0.05) on stdout"; status=1; }
"$python" - "$work/serial" <<'PY' || status=1
import csv, sys
d = sys.argv[1]
def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))
with open(f"{d}/comparison.csv") as f:
    header = f.readline().strip()
assert header == ("quantity,amplitude,rigid,elastic,difference,relative_difference,"
                  "n_specimens,relative_difference_ci_low,relative_difference_ci_high,resolved"), header
table = rows(f"{d}/comparison.csv")
assert len(table) == 18, f"{len(table)} rows (two amplitudes, no fit with two points)"
quantities = ["strain_amplitude", "stress_amplitude", "secant_modulus", "damping_ratio"]
later = ["volumetric_strain_amplitude", "volumetric_strain_drift", "lateral_strain_amplitude",
         "lateral_strain_drift", "grain_stress_amplitude"]
spec = {b: [rows(f"{d}/{b}/specimen_0{s}/backbone.csv") for s in (1, 2)] for b in ("rigid", "elastic")}
top = {b: rows(f"{d}/{b}/backbone.csv") for b in ("rigid", "elastic")}
ens = {b: rows(f"{d}/{b}/backbone_ensemble.csv") for b in ("rigid", "elastic")}
for b in ("rigid", "elastic"):
    assert len(top[b]) == 2 and len(ens[b]) == 2
    for k in range(2):
        for name in quantities + later:
            x = [float(spec[b][s][k][name]) for s in range(2)]
            mean = (0.0 + x[0] + x[1]) / 2
            assert float(top[b][k][name]) == mean, (b, k, name)
            e = ens[b][k]
            assert float(e[f"{name}_mean"]) == mean, (b, k, name)
            lo, hi = float(e[f"{name}_ci_low"]), float(e[f"{name}_ci_high"])
            assert lo <= mean <= hi, (b, k, name, lo, hi)
            sd = abs(x[0] - x[1]) / 2 ** 0.5
            assert abs(float(e[f"{name}_sd"]) - sd) <= 1e-12 * max(sd, 1e-300) + 1e-300, (b, name)
        assert e["n_specimens"] == "2"
for k in range(2):
    for q, name in enumerate(quantities):
        row = table[4 * k + q]
        assert row["quantity"] == name and row["n_specimens"] == "2", row
        r = [float(spec["rigid"][s][k][name]) for s in range(2)]
        e = [float(spec["elastic"][s][k][name]) for s in range(2)]
        assert float(row["rigid"]) == (0.0 + r[0] + r[1]) / 2, row
        assert float(row["elastic"]) == (0.0 + e[0] + e[1]) / 2, row
        dk = [(e[s] - r[s]) / abs(r[s]) for s in range(2)]
        assert abs(float(row["relative_difference"]) - (dk[0] + dk[1]) / 2) <= 1e-15, row
        lo, hi = float(row["relative_difference_ci_low"]), float(row["relative_difference_ci_high"])
        assert lo <= float(row["relative_difference"]) <= hi, row
        assert row["resolved"] == ("true" if lo > 0 or hi < 0 else "false"), row
for k in range(2):
    for q, name in enumerate(later):
        row = table[8 + 5 * k + q]
        assert row["quantity"] == name and row["n_specimens"] in ("1", "2"), row
        r = [float(spec["rigid"][s][k][name]) for s in range(2)]
        e = [float(spec["elastic"][s][k][name]) for s in range(2)]
        assert float(row["rigid"]) == (0.0 + r[0] + r[1]) / 2, row
        assert float(row["elastic"]) == (0.0 + e[0] + e[1]) / 2, row
print("ensemble: comparison.csv, backbone.csv and backbone_ensemble.csv from the specimens' files")
PY
# Pooling compares: the ensemble's own comparison.csv, from its specimens
# and from the two single compares (relative 1e-12: the same sums, the t
# quantile by another code).
pool=$(dirname "$0")/../../cases/studies/summarize_study.py
"$python" "$pool" pool "$work/pool-ensemble" "$work/serial" > "$work.pool.log" 2>&1 ||
  { cat "$work.pool.log"; status=1; }
"$python" "$pool" pool "$work/pool-singles" "$work/single1" "$work/single" >> "$work.pool.log" 2>&1 ||
  { cat "$work.pool.log"; status=1; }
if "$python" "$pool" pool "$work/pool-twice" "$work/serial" "$work/single" > "$work.twice.log" 2>&1; then
  echo "pool took seed 2 twice"; status=1
fi
grep -q "seed 2 is in" "$work.twice.log" || { echo "pool's message does not name the seed: $(cat "$work.twice.log")"; status=1; }
"$python" - "$work" <<'PY' || status=1
import csv, sys
w = sys.argv[1]
def table(path):
    with open(path) as f:
        return {(r["quantity"], r["amplitude"]): r for r in csv.DictReader(f)}
reference = table(f"{w}/serial/comparison.csv")
for name in ("pool-ensemble", "pool-singles"):
    pooled = table(f"{w}/{name}/pooled_comparison.csv")
    assert set(pooled) == set(reference), (name, set(pooled) ^ set(reference))
    for key, r in pooled.items():
        c = reference[key]
        assert r["n_specimens"] == c["n_specimens"] and r["resolved"] == c["resolved"], (name, key)
        for col in ("relative_difference", "relative_difference_ci_low", "relative_difference_ci_high"):
            x, y = float(r[col]), float(c[col])
            assert abs(x - y) <= 1e-12 * abs(y) + 1e-300, (name, key, col, x, y)
        assert int(r["specimens_for_3_percent"]) >= 2, (name, key)
print("pool: the ensemble's comparison.csv from its specimens and from two single compares")
PY
[[ $status -eq 0 ]] && echo "ensemble compare: 2 ranks = serial, bitwise; specimen_02 = the single run with seed 2; statistics checked"
[[ $status -eq 0 ]] && rm -rf "$work" "$work".*
exit $status
