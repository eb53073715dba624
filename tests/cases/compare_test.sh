#!/usr/bin/env bash
# demfem compare: comparison.csv holds, per amplitude, the two sweeps'
# backbone values and their difference, then both fits, all as the sweeps
# wrote them (one specimen: no interval, not resolved); n_loops counts the loops each backbone point averages; two MPI
# ranks give the serial files bitwise (the default case runs on all cores);
# the comparison plots and every run's pictures are written; bad input on 2 ranks stops with one
# message.
#   compare_test.sh DEMFEM MPIEXEC PRM WORKDIR PYTHON
set -euo pipefail
demfem=$1 mpiexec=$2 prm=$3 work=$4 python=$5
rm -rf "$work" "$work".*
DEMFEM_NO_PLOTS=1 "$demfem" compare "$prm" --output "$work/serial" > "$work.serial.log" 2>&1 || { cat "$work.serial.log"; exit 1; }
"$mpiexec" --allow-run-as-root --oversubscribe -np 2 "$demfem" compare "$prm" --output "$work/ranks" > "$work.ranks.log" 2>&1 || { cat "$work.ranks.log"; exit 1; }
status=0
for f in comparison.csv rigid/backbone.csv elastic/backbone.csv rigid/model.json elastic/model.json \
         rigid/amplitude_01/loops.csv elastic/amplitude_02/history.csv elastic/amplitude_03/loops.csv; do
  cmp -s "$work/serial/$f" "$work/ranks/$f" || { echo "2 ranks differ from serial: $f"; status=1; }
done
for f in comparison.png comparison_loops.png deformed_frame.png; do
  [[ -s "$work/ranks/$f" ]] || { echo "no plot $f"; status=1; }
done
# Each run's pictures, drawn with its specimen's others by plot_batch.py,
# and each sweep's.
for b in rigid elastic; do
  for f in $b/loops.png $b/backbone.png $b/consolidation/specimen_consolidated.png \
           $b/amplitude_0{1,2,3}/loops.png $b/amplitude_0{1,2,3}/specimen_peak.png; do
    [[ $(head -c 4 "$work/ranks/$f" 2>/dev/null | od -An -c | tr -d ' ') == '211PNG' ]] ||
      { echo "no picture $f"; status=1; }
  done
done
"$python" - "$work/serial" <<'PY' || status=1
import csv, json, math, sys
d = sys.argv[1]
def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))
with open(f"{d}/comparison.csv") as f:
    header = f.readline().strip()
assert header == ("quantity,amplitude,rigid,elastic,difference,relative_difference,"
                  "n_specimens,relative_difference_ci_low,relative_difference_ci_high,resolved"), header
table = rows(f"{d}/comparison.csv")
sweeps = {b: rows(f"{d}/{b}/backbone.csv") for b in ("rigid", "elastic")}
n = len(sweeps["rigid"])
assert n == 3 and len(sweeps["elastic"]) == n, "three amplitudes in each backbone"
quantities = ["strain_amplitude", "stress_amplitude", "secant_modulus", "damping_ratio"]
fits = ["E_max", "sigma_ult", "G_max", "gamma_r", "D_max", "r_squared"]
later = ["volumetric_strain_amplitude", "volumetric_strain_drift", "lateral_strain_amplitude",
         "lateral_strain_drift", "grain_stress_amplitude"]
assert len(table) == 4 * n + len(fits) + len(later) * n, f"{len(table)} rows"
def check(row, rigid, elastic):
    r, e = float(row["rigid"]), float(row["elastic"])
    assert (r, e) == (rigid, elastic), (row, rigid, elastic)
    assert float(row["difference"]) == e - r, row
    assert float(row["relative_difference"]) == (e - r) / abs(r), row
    # One specimen: no interval, nothing resolved.
    assert row["n_specimens"] == "1" and row["relative_difference_ci_low"] == "" and \
        row["relative_difference_ci_high"] == "" and row["resolved"] == "false", row
for k in range(n):
    rb, eb = sweeps["rigid"][k], sweeps["elastic"][k]
    assert rb["amplitude"] == eb["amplitude"]
    for q, name in enumerate(quantities):
        row = table[4 * k + q]
        assert row["quantity"] == name and float(row["amplitude"]) == float(rb["amplitude"]), row
        check(row, float(rb[name]), float(eb[name]))
    for b, point in (("rigid", rb), ("elastic", eb)):
        loops = rows(f"{d}/{b}/amplitude_{k + 1:02d}/loops.csv")
        expected = (len(loops) + 1) // 2  # representative loop: mean of the last half
        assert len(loops) > 0 and int(point["n_loops"]) == expected, (b, k, point["n_loops"], len(loops))
models = {b: json.load(open(f"{d}/{b}/model.json")) for b in ("rigid", "elastic")}
for j, name in enumerate(fits):
    row = table[4 * n + j]
    assert row["quantity"] == name and row["amplitude"] == "", row
    check(row, models["rigid"][name], models["elastic"][name])
for k in range(n):
    rb, eb = sweeps["rigid"][k], sweeps["elastic"][k]
    for q, name in enumerate(later):
        row = table[4 * n + len(fits) + len(later) * k + q]
        assert row["quantity"] == name and float(row["amplitude"]) == float(rb["amplitude"]), row
        r, e = float(rb[name]), float(eb[name])
        assert (float(row["rigid"]), float(row["elastic"])) == (r, e), row
print(f"comparison.csv: {len(table)} rows as the two sweeps wrote them")
PY
# Bad input on 2 ranks: one message naming the entry, a non-zero status,
# nothing written. (When every rank printed it, the second message got out
# before mpirun ended the job in 3 of 5 tries.)
sed 's/^\( *set amplitudes *=\).*/\1 2e-5, -1e-4/' "$prm" > "$work.bad.prm"
if "$mpiexec" --allow-run-as-root --oversubscribe -np 2 "$demfem" compare "$work.bad.prm" --output "$work/bad" > "$work.bad.log" 2>&1; then
  echo "a negative amplitude ran"; status=1
fi
messages=$(grep -c "demfem: error: entry 'cyclic loading/amplitudes'" "$work.bad.log" || true)
[[ $messages -eq 1 ]] || { echo "bad input on 2 ranks: $messages error messages, expected 1"; cat "$work.bad.log"; status=1; }
[[ ! -e "$work/bad" ]] || { echo "bad input wrote $work/bad"; status=1; }
[[ $status -eq 0 ]] && echo "compare: table checked; 2 ranks = serial, bitwise; plots written; bad input stopped once"
rm -rf "$work" "$work".*
exit $status
