#!/usr/bin/env python3
"""The study scripts' summaries (cases/studies/summarize_study.py) on
synthetic ensemble sweeps: the rate table carries the ensemble's means and
intervals and the largest inertial number of the specimens; the size table
the coefficients of variation, and the fitted exponent of cv ~ N^b is -1/2
for a spread made to fall as N^-1/2; the mesh table the elastic ensembles
paired to the first element length and each compare's elastic over rigid
cost."""
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
script = os.path.join(root, "cases", "studies", "summarize_study.py")
quantities = ["stress_amplitude", "secant_modulus", "damping_ratio", "shear_modulus"]


def sweep(directory, amplitudes, particles, inertial, sd_scale, stress=None, seconds=0.0):
    """An ensemble sweep's files; `stress[s][k]`, if given, the stress
    amplitude of specimen s at amplitude k in specimen_NN/backbone.csv;
    every run's run.json wall_seconds `seconds`."""
    os.makedirs(directory)
    header = ["amplitude"]
    for q in quantities:
        header += [f"{q}_{s}" for s in ("mean", "sd", "se", "ci_low", "ci_high")]
    header.append("n_specimens")
    with open(os.path.join(directory, "backbone_ensemble.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        for k, s0 in enumerate(amplitudes):
            row = [s0]
            for j, q in enumerate(quantities):
                mean = 1000.0 * (k + 1) * (j + 1)
                sd = sd_scale * mean
                row += [mean, sd, sd / 2, mean - sd, mean + sd]
            w.writerow(row + [4])
    for s in (1, 2):
        for k in range(len(amplitudes)):
            d = os.path.join(directory, f"specimen_{s:02d}", f"amplitude_{k + 1:02d}")
            os.makedirs(d)
            json.dump({"particles": particles, "inertial_number": inertial * s * (k + 1),
                       "wall_seconds": seconds},
                      open(os.path.join(d, "run.json"), "w"))
        if stress:
            with open(os.path.join(directory, f"specimen_{s:02d}", "backbone.csv"), "w") as f:
                f.write("amplitude,stress_amplitude,damping_ratio\n")
                for k, s0 in enumerate(amplitudes):
                    f.write(f"{s0},{stress[s - 1][k]},0.1\n")


def rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


failures = []


def check(condition, message):
    if not condition:
        failures.append(message)


with tempfile.TemporaryDirectory() as out:
    sweep(os.path.join(out, "f10"), [5e-5, 2e-4], 400, 1e-5, 0.1,
          [[100, 200], [300, 400]])
    # Paired to 10 Hz: +10 % and +30 % at the first amplitude (mean 20 %,
    # sd 0.1414, t(0.975, 1) = 12.7062047), the same damping.
    sweep(os.path.join(out, "f30"), [5e-5, 2e-4], 400, 3e-5, 0.1,
          [[110, 200], [390, 400]])
    subprocess.run([sys.executable, script, "rate", out, "f10:10", "f30:30"], check=True,
                   capture_output=True)
    r = rows(os.path.join(out, "rate_study.csv"))
    check(len(r) == 4, f"rate: {len(r)} rows, expected 4")
    check(r[1]["frequency"] == "10" and float(r[1]["amplitude"]) == 2e-4, f"rate row 2: {r[1]}")
    check(float(r[1]["stress_amplitude_mean"]) == 2000.0, f"rate mean: {r[1]}")
    check(math.isclose(float(r[1]["damping_ratio_ci_high"]), 6600.0, rel_tol=1e-15),
      f"rate ci: {r[1]}")
    half = 12.706204736174707 * math.sqrt(0.02) / math.sqrt(2)
    check(math.isclose(float(r[2]["stress_amplitude_paired_difference_mean"]), 0.2,
                       rel_tol=1e-12), f"rate paired mean: {r[2]}")
    check(math.isclose(float(r[2]["stress_amplitude_paired_difference_ci_high"]),
                       0.2 + half, rel_tol=1e-12), f"rate paired interval: {r[2]}")
    check(float(r[3]["damping_ratio_paired_difference_mean"]) == 0.0, f"rate paired D: {r[3]}")
    check(r[0]["stress_amplitude_paired_difference_mean"] == "", f"rate reference: {r[0]}")
    # The largest of the specimens' inertial numbers: specimen 2, amplitude 2.
    check(math.isclose(float(r[3]["inertial_number_max"]), 3e-5 * 2 * 2, rel_tol=1e-15),
          f"rate inertial number: {r[3]}")

with tempfile.TemporaryDirectory() as out:
    labels = []
    for n in (400, 1600, 6400):
        sweep(os.path.join(out, f"n{n}"), [2e-5, 1e-4], n, 1e-5, 0.2 * math.sqrt(400 / n))
        labels.append(f"n{n}:{n}")
    subprocess.run([sys.executable, script, "size", out] + labels, check=True,
                   capture_output=True)
    r = rows(os.path.join(out, "size_study.csv"))
    check(len(r) == 6, f"size: {len(r)} rows, expected 6")
    check(math.isclose(float(r[2]["stress_amplitude_cv"]), 0.1, rel_tol=1e-12),
          f"size cv: {r[2]}")
    fit = open(os.path.join(out, "size_fit.txt")).read()
    check(fit.count("cv ~ N^-0.50") == 4, f"size fit: {fit}")

with tempfile.TemporaryDirectory() as out:
    # Two compares, the same rigid runs; the second mesh's elastic stress
    # amplitudes paired to the first: -10 % and +10 % at the first
    # amplitude (mean 0), the same at the second; cost 3 s and 1.5 s a run
    # against the rigid 1 s.
    for name, stress, seconds in (("mesh-r", [[100, 200], [300, 400]], 3.0),
                                  ("mesh-2r", [[90, 200], [330, 400]], 1.5)):
        sweep(os.path.join(out, name, "rigid"), [5e-5, 2e-4], 400, 1e-5, 0.1,
              [[50, 100], [150, 200]], 1.0)
        sweep(os.path.join(out, name, "elastic"), [5e-5, 2e-4], 400, 1e-5, 0.1,
              stress, seconds)
    subprocess.run([sys.executable, script, "mesh", out, "mesh-r:0.001", "mesh-2r:0.002"],
                   check=True, capture_output=True)
    r = rows(os.path.join(out, "mesh_study.csv"))
    check(len(r) == 4, f"mesh: {len(r)} rows, expected 4")
    check(r[2]["element_length"] == "0.002", f"mesh row 3: {r[2]}")
    check(r[0]["stress_amplitude_paired_difference_mean"] == "", f"mesh reference: {r[0]}")
    check(abs(float(r[2]["stress_amplitude_paired_difference_mean"])) < 1e-15,
          f"mesh paired mean: {r[2]}")
    half = 12.706204736174707 * math.sqrt(0.02) / math.sqrt(2)
    check(math.isclose(float(r[2]["stress_amplitude_paired_difference_ci_high"]), half,
                       rel_tol=1e-12), f"mesh paired interval: {r[2]}")
    check(float(r[3]["stress_amplitude_paired_difference_mean"]) == 0.0, f"mesh row 4: {r[3]}")
    check(float(r[0]["elastic_over_rigid_seconds"]) == 3.0 and
          float(r[3]["elastic_over_rigid_seconds"]) == 1.5, f"mesh cost: {r[0]}, {r[3]}")
    # The platen study reads the same compares under its own key and table.
    subprocess.run([sys.executable, script, "platen", out, "mesh-r:0.01", "mesh-2r:0.001"],
                   check=True, capture_output=True)
    p = rows(os.path.join(out, "platen_study.csv"))
    check(len(p) == 4 and p[2]["platen_thickness"] == "0.001", f"platen: {p}")
    check(float(p[2]["stress_amplitude_paired_difference_ci_high"]) ==
          float(r[2]["stress_amplitude_paired_difference_ci_high"]) and
          float(p[3]["elastic_over_rigid_seconds"]) == 1.5, f"platen pairs and cost: {p}")
    # The platen-model study pools the specimens of several compares: the
    # same pairs twice are four pairs with the same mean (0 at the first
    # amplitude) and a t(3) interval of the sd 0.1155.
    subprocess.run([sys.executable, script, "platen_model", out, "mesh-r+mesh-r:continuum",
                    "mesh-2r+mesh-2r:condensed"], check=True, capture_output=True)
    m = rows(os.path.join(out, "platen_model_pooled.csv"))
    check(len(m) == 4 and m[2]["platen_model"] == "condensed" and m[2]["n_specimens"] == "4",
          f"platen_model pooled: {m}")
    check(abs(float(m[2]["stress_amplitude_paired_difference_mean"])) < 1e-15,
          f"platen_model pooled mean: {m[2]}")
    half4 = 3.182446305284263 * math.sqrt(0.04 / 3) / 2
    check(math.isclose(float(m[2]["stress_amplitude_paired_difference_ci_high"]), half4,
                       rel_tol=1e-12), f"platen_model pooled interval: {m[2]}")
    check(float(m[0]["stress_amplitude_mean"]) == 200.0, f"platen_model pooled means: {m[0]}")
    # The window study: the same compares under its own key and tables,
    # one compare per setting and pooled.
    subprocess.run([sys.executable, script, "window", out, "mesh-r:m1/1e-5",
                    "mesh-2r:m16/1e-5"], check=True, capture_output=True)
    w = rows(os.path.join(out, "window_study.csv"))
    check(len(w) == 4 and w[2]["window"] == "m16/1e-5" and
          float(w[2]["stress_amplitude_paired_difference_ci_high"]) ==
          float(r[2]["stress_amplitude_paired_difference_ci_high"]) and
          float(w[3]["elastic_over_rigid_seconds"]) == 1.5, f"window: {w}")
    subprocess.run([sys.executable, script, "window", out, "mesh-r+mesh-r:m1/1e-5",
                    "mesh-2r+mesh-2r:m16/1e-5"], check=True, capture_output=True)
    wp = rows(os.path.join(out, "window_pooled.csv"))
    check(len(wp) == 4 and wp[2]["n_specimens"] == "4" and
          math.isclose(float(wp[2]["stress_amplitude_paired_difference_ci_high"]), half4,
                       rel_tol=1e-12), f"window pooled: {wp}")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print("study summaries: rate, size, mesh, platen, window and pooled platen-model and window tables, the N^-1/2 exponent and the cost ratios as constructed")
