#!/usr/bin/env bash
# What `demfem run` writes besides the loops (doc/design.md §2.6 items 6–8,
# §2.6.1), on the small rigid case of small-sweep.prm with one amplitude:
# run.json's inertial number recomputed from its own entries, the loops
# used and the drift of the stress amplitude, the axial stress column;
# loops.csv's volumetric and lateral columns; lateral_profile.csv against
# history.csv's lateral strain at the peak of the last cycle; the closing
# line names lateral_profile.csv.
#   run_outputs_test.sh DEMFEM PRM WORKDIR PYTHON
set -euo pipefail
demfem=$1 prm=$2 work=$3 python=$4
rm -rf "$work" "$work".*
mkdir -p "$(dirname "$work")"
export DEMFEM_NO_PLOTS=1
sed -e 's/^\( *\)set amplitudes *=.*/\1set amplitude = 1e-4/' "$prm" > "$work.prm"
"$demfem" run "$work.prm" --output "$work" > "$work.log" 2>&1 || { cat "$work.log"; exit 1; }
status=0
line=$(grep "results in" "$work.log" || true)
echo "$line"
[[ $line == *"lateral_profile.csv"* && -f "$work/lateral_profile.csv" ]] ||
  { echo "the closing line does not name lateral_profile.csv"; status=1; }
"$python" - "$work" <<'PY' || status=1
import csv, json, math, sys
d = sys.argv[1]
run = json.load(open(f"{d}/run.json"))
# §2.6.1: I = 2π f ε_a d sqrt(ρ/p), every factor from run.json; f as the
# file sets it, ρ the default 2650 kg/m³ of both grain materials, d within
# the radii of the packing (r = 1 mm). Python's double arithmetic against
# the program's: 1e-12.
f, eps, dia, rho, p = (run[k] for k in ("frequency", "strain_amplitude",
                                        "mean_grain_diameter", "grain_density",
                                        "confining_pressure"))
assert f == 10 and abs(rho - 2650) <= 1e-9 and 0 < dia <= 2e-3 and p > 0, run
rate = 2 * math.pi * f * eps
assert abs(run["peak_strain_rate"] - rate) <= 1e-12 * rate, run
inertial = rate * dia * math.sqrt(rho / p)
assert abs(run["inertial_number"] - inertial) <= 1e-12 * inertial, (run["inertial_number"], inertial)
assert inertial < 1e-3 and not any("inertial number" in w for w in run["warnings"]), run
print(f"inertial number {inertial:.4g} (d = {dia:.4g} m, rho = {rho:g}, p = {p:g} Pa)")
assert run["loops_used"] == [1] and run["stress_amplitude_drift_per_cycle"] == 0, run
assert run["axial_stress"] == "load_cell" and run["axial_stress_column"] == "axial_stress", run
loops = list(csv.DictReader(open(f"{d}/loops.csv")))
header = open(f"{d}/loops.csv").readline().strip().split(",")
assert header[-5:] == ["volumetric_strain_amplitude", "volumetric_strain_drift",
                       "lateral_strain_amplitude", "lateral_strain_drift",
                       "grain_stress_amplitude"], header
assert float(loops[0]["volumetric_strain_amplitude"]) > 0 and float(loops[0]["lateral_strain_amplitude"]) > 0
# Rigid walls: the grains' stress is the load cell's.
assert float(loops[0]["grain_stress_amplitude"]) == float(loops[0]["stress_amplitude"]), loops[0]
history = list(csv.DictReader(open(f"{d}/history.csv")))
assert list(history[0])[-1] == "weight_corrected_bottom_stress", list(history[0])
t0 = [float(r["time"]) for r in history if r["phase"] == "consolidate"][-1]
t_peak = t0 + 0.5 / f  # φ0 = −π/2, one cycle: the peak at T/2, a sample
peak = min((r for r in history if r["phase"] == "cyclic"), key=lambda r: abs(float(r["time"]) - t_peak))
# the sample is taken at the first step at or past its time, as the peak
assert abs(float(peak["time"]) - t_peak) <= run["time_step"], (peak["time"], t_peak)
lateral = float(peak["lateral_strain"])
profile = list(csv.DictReader(open(f"{d}/lateral_profile.csv")))
assert list(profile[0]) == ["z_over_height", "width_consolidated", "width_peak", "lateral_strain_peak"]
assert len(profile) == 10, len(profile)
# Rigid walls (§2.6 item 8): a bin whose grains reach both walls in both
# states (extent ≥ the walls' distance L0, L_peak; a bin without a grain at
# a wall falls short by the gap and is left out) has the walls' strain but
# for the grains' overlaps into the walls: δ ≈ 2e-3 r per wall at κ ≈ 500
# (cases/README.md, Particle stiffness), 2δ over the two walls in each
# state, so |Δε| ≤ 2 · 2δ/L0, about 17 % of ε3 here. At least half of the
# eight interior bins must qualify. Over this case with seeds 1–8: 5–7 bins
# qualify (6 here), and the worst is 0.11–0.40 of the tolerance (0.27 here).
L0, L_peak, r = run["consolidated_width"], float(peak["width"]), 1e-3
tolerance = 2 * 2 * 2e-3 * r / L0
worst, checked = 0, 0
for k, row in enumerate(profile):
    assert abs(float(row["z_over_height"]) - (k + 0.5) / 10) <= 1e-15, row
    w0, w1 = float(row["width_consolidated"]), float(row["width_peak"])
    assert abs(float(row["lateral_strain_peak"]) + (w1 - w0) / w0) <= 1e-15, row
    if 0 < k < 9 and w0 >= L0 and w1 >= L_peak:
        checked += 1
        worst = max(worst, abs(float(row["lateral_strain_peak"]) - lateral))
print(f"history lateral strain at the peak {lateral:.4g}; {checked} interior bins "
      f"at both walls, worst off by {worst:.3g} (tolerance {tolerance:.3g})")
assert checked >= 4 and worst <= tolerance, (checked, worst, tolerance)
PY
[[ $status -eq 0 ]] && echo "run outputs: run.json, loops.csv and lateral_profile.csv checked"
[[ $status -eq 0 ]] && rm -rf "$work" "$work".*
exit $status
