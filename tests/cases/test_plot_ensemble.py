#!/usr/bin/env python3
"""plot_backbone.py with a sweep of K > 1 specimens: from a synthetic
backbone_ensemble.csv, the backbone, G/G_max and D points are the means
with error bars from ci_low to ci_high of both coordinates (in the plots'
units: %, kPa, G/G_max = shear_modulus/G_max), the axes hold the bars'
ends, and the legend says "mean of K specimens, 95 % CI";
volumetric_strain.png is written when the file has the optional
volumetric_strain_amplitude columns and not otherwise; without the file
(K = 1) the figures have no error bars and the points are backbone.csv's;
a file whose interval does not contain its mean, or whose amplitudes are
not backbone.csv's, stops the script with exit status 1 and a message
naming it. Exit status 1 with a message otherwise.

    /usr/bin/python3 test_plot_ensemble.py
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile

plots = os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../cases/plots")
sys.path.insert(0, plots)
from plot_common import (  # noqa: E402
    draw_backbone,
    draw_damping,
    draw_modulus_reduction,
    draw_volumetric_strain,
    np,
    plt,
    read_sweep,
    read_sweep_ensemble,
)

failures = []
work = tempfile.mkdtemp()

AMPLITUDES = np.array([2e-5, 1e-4, 4e-4])
# Per quantity: mean, ci_low, ci_high (SI units, strains as fractions).
QUANTITIES = {
    "strain_amplitude": ([9.3e-4, 4.65e-3, 1.86e-2], [9.0e-4, 4.5e-3, 1.80e-2], [9.6e-4, 4.8e-3, 1.92e-2]),
    "stress_amplitude": ([19.6e3, 61.5e3, 95.7e3], [6.7e3, 43.8e3, -25.5e3], [32.5e3, 79.2e3, 216.9e3]),
    "shear_strain_amplitude": ([1.47e-3, 9.05e-3, 3.88e-2], [1.06e-3, 7.27e-3, 1.68e-2], [1.88e-3, 1.08e-2, 6.08e-2]),
    "shear_stress_amplitude": ([9.8e3, 30.7e3, 47.8e3], [3.4e3, 21.9e3, -12.7e3], [16.3e3, 39.6e3, 108.4e3]),
    "secant_modulus": ([21.1e6, 13.2e6, 5.1e6], [6.9e6, 9.6e6, 1.0e6], [35.3e6, 16.8e6, 9.2e6]),
    "damping_ratio": ([0.096, 0.265, 0.252], [-0.122, 0.169, 0.01], [0.315, 0.360, 0.52]),
    "shear_strain_amplitude_assumed": ([1.40e-3, 6.98e-3, 2.79e-2], [1.35e-3, 6.77e-3, 2.70e-2], [1.44e-3, 7.19e-3, 2.88e-2]),
    "shear_modulus": ([6.86e6, 3.43e6, 1.19e6], [0.96e6, 1.78e6, 0.01e6], [12.76e6, 5.07e6, 2.3e6]),
}
VOLUMETRIC = ([2.0e-4, 1.1e-3, 5.0e-3], [1.0e-4, 0.8e-3, 3.0e-3], [3.0e-4, 1.4e-3, 7.0e-3])
MODEL = {
    "model": "hardin-drnevich",
    "E_max": 2.6e7,
    "sigma_ult": 1.19e5,
    "G_max": 7.77e6,
    "gamma_r": 0.0073,
    "D_max": 0.36,
    "r_squared": 0.999,
    "valid": True,
    "reason": "",
}


def write_sweep(directory, ensemble=True, volumetric=False, break_interval=False,
                amplitudes=AMPLITUDES):
    os.makedirs(directory, exist_ok=True)
    names = list(QUANTITIES)
    with open(os.path.join(directory, "backbone.csv"), "w") as f:
        f.write("amplitude," + ",".join(names) + ",n_loops\n")
        for k, s0 in enumerate(AMPLITUDES):
            f.write(f"{s0!r}," + ",".join(repr(QUANTITIES[q][0][k]) for q in names) + ",2\n")
    with open(os.path.join(directory, "model.json"), "w") as f:
        json.dump(MODEL, f)
    path = os.path.join(directory, "backbone_ensemble.csv")
    if not ensemble:
        if os.path.exists(path):
            os.remove(path)
        return
    columns = dict(QUANTITIES)
    if volumetric:
        columns["volumetric_strain_amplitude"] = VOLUMETRIC
    header = ["amplitude"]
    for q in columns:
        header += [f"{q}_{s}" for s in ("mean", "sd", "se", "ci_low", "ci_high")]
    header.append("n_specimens")
    with open(path, "w") as f:
        f.write(",".join(header) + "\n")
        for k, s0 in enumerate(amplitudes):
            row = [repr(s0)]
            for q, (mean, low, high) in columns.items():
                m, lo, hi = mean[k], low[k], high[k]
                if break_interval and q == "damping_ratio" and k == 1:
                    lo = m + 0.01
                row += [repr(m), "1", "0.5", repr(lo), repr(hi)]
            row.append("3")
            f.write(",".join(row) + "\n")


def bars(ax):
    """(points, vertical bars, horizontal bars) of the axes' errorbar
    containers: points as (x, y), bars as (x or y, low end, high end)."""
    points, vertical, horizontal = [], [], []
    for container in ax.containers:
        data_line, _, collections = container.lines
        points += list(zip(*data_line.get_data()))
        for collection in collections:
            for (x0, y0), (x1, y1) in collection.get_segments():
                if x0 == x1:
                    vertical.append((x0, min(y0, y1), max(y0, y1)))
                else:
                    horizontal.append((y0, min(x0, x1), max(x0, x1)))
    return points, sorted(vertical), sorted(horizontal)


def check_bars(name, ax, y_scale, x_quantity, y_quantity, x_scale=100.0):
    points, vertical, horizontal = bars(ax)
    x_mean, x_low, x_high = (x_scale * np.asarray(v) for v in QUANTITIES[x_quantity])
    y_source = VOLUMETRIC if y_quantity == "volumetric_strain_amplitude" else QUANTITIES[y_quantity]
    y_mean, y_low, y_high = (y_scale * np.asarray(v) for v in y_source)
    expected_points = sorted(zip(x_mean, y_mean))
    if len(points) != 3 or not np.allclose(sorted(points), expected_points, rtol=1e-12):
        failures.append(f"{name}: points {sorted(points)}, expected {expected_points}")
    expected_v = sorted(zip(x_mean, y_low, y_high))
    if len(vertical) != 3 or not np.allclose(vertical, expected_v, rtol=1e-12):
        failures.append(f"{name}: vertical bars {vertical}, expected {expected_v}")
    expected_h = sorted(zip(y_mean, x_low, x_high))
    if len(horizontal) != 3 or not np.allclose(horizontal, expected_h, rtol=1e-12):
        failures.append(f"{name}: horizontal bars {horizontal}, expected {expected_h}")
    # Every bar's top in view (bottoms below 0 are cut at the axis).
    top = ax.get_ylim()[1]
    if top < np.max(y_high):
        failures.append(f"{name}: the y axis ends at {top:.4g}, below a bar's end {np.max(y_high):.4g}")
    labels = ax.get_legend_handles_labels()[1]
    if not any("mean of 3 specimens, 95 % CI" in label for label in labels):
        failures.append(f"{name}: no legend entry says 'mean of 3 specimens, 95 % CI': {labels}")


# 1. The drawing functions, from the files as the script reads them.
sweep = os.path.join(work, "sweep")
write_sweep(sweep, volumetric=True)
backbone, model = read_sweep(sweep)
ensemble = read_sweep_ensemble(sweep, backbone)
if ensemble is None or ensemble.n_specimens != 3:
    failures.append("backbone_ensemble.csv not read, or n_specimens is not 3")
else:
    figure, axes = plt.subplots(1, 4)
    draw_backbone(axes[0], backbone, model, ensemble=ensemble)
    draw_modulus_reduction(axes[1], backbone, model, ensemble=ensemble)
    draw_damping(axes[2], backbone, model, ensemble=ensemble)
    draw_volumetric_strain(axes[3], ensemble)
    check_bars("backbone", axes[0], 1e-3, "strain_amplitude", "stress_amplitude")
    check_bars("G/G_max", axes[1], 1 / MODEL["G_max"], "shear_strain_amplitude", "shear_modulus")
    check_bars("damping", axes[2], 100.0, "shear_strain_amplitude", "damping_ratio")
    check_bars("volumetric", axes[3], 100.0, "strain_amplitude", "volumetric_strain_amplitude")
    for ax, name in zip(axes[1:], ("G/G_max", "damping", "volumetric")):
        if ax.get_xscale() != "log":
            failures.append(f"{name}: the strain axis is not logarithmic")
    if axes[0].get_ylim()[0] != 0 or axes[0].get_xlim()[0] != 0:
        failures.append("backbone: the axes do not start at 0")
    plt.close(figure)

# 2. K = 1: no ensemble file, no error bars, the points of backbone.csv.
single = os.path.join(work, "single")
write_sweep(single, ensemble=False)
backbone1, model1 = read_sweep(single)
if read_sweep_ensemble(single, backbone1) is not None:
    failures.append("K = 1: an ensemble was read without backbone_ensemble.csv")
figure, axes = plt.subplots(1, 3)
draw_backbone(axes[0], backbone1, model1)
draw_modulus_reduction(axes[1], backbone1, model1)
draw_damping(axes[2], backbone1, model1)
for ax, name, y in zip(
    axes,
    ("backbone", "G/G_max", "damping"),
    (
        backbone1["stress_amplitude"] / 1e3,
        backbone1["shear_stress_amplitude"] / backbone1["shear_strain_amplitude"] / MODEL["G_max"],
        100 * backbone1["damping_ratio"],
    ),
):
    if ax.containers or ax.collections:
        failures.append(f"K = 1 {name}: error bars drawn")
    markers = [line for line in ax.get_lines() if line.get_linestyle() == "None"]
    if len(markers) != 1 or not np.allclose(markers[0].get_ydata(), y, rtol=1e-12):
        failures.append(f"K = 1 {name}: the points are not those of backbone.csv")
plt.close(figure)


# 3. The script: its files with and without the volumetric columns and
# with K = 1; bad ensemble files refused.
def script(directory):
    output = os.path.join(work, "out")
    shutil.rmtree(output, ignore_errors=True)
    result = subprocess.run(
        [sys.executable, os.path.join(plots, "plot_backbone.py"), directory, "--output-dir", output],
        capture_output=True,
        text=True,
    )
    written = sorted(os.listdir(output)) if os.path.isdir(output) else []
    return result, written


three = ["backbone.png", "damping.png", "modulus_reduction.png"]
for case, arguments, expected in (
    ("K = 3 with volumetric strain", {"volumetric": True}, sorted(three + ["volumetric_strain.png"])),
    ("K = 3", {}, three),
    ("K = 1", {"ensemble": False}, three),
):
    write_sweep(sweep, **arguments)
    result, written = script(sweep)
    if result.returncode != 0 or written != expected:
        failures.append(
            f"plot_backbone.py, {case}: exit status {result.returncode}, wrote {written}, "
            f"expected {expected}; {result.stderr.strip()}"
        )

for case, arguments, words in (
    ("an interval without its mean", {"break_interval": True}, "does not contain the mean"),
    ("other amplitudes", {"amplitudes": AMPLITUDES * 2}, "amplitudes are not those of"),
):
    write_sweep(sweep, **arguments)
    result, written = script(sweep)
    if result.returncode != 1 or "backbone_ensemble.csv" not in result.stderr or words not in result.stderr:
        failures.append(
            f"plot_backbone.py, {case}: exit status {result.returncode}, message "
            f"{result.stderr.strip()!r} (expected 1, naming backbone_ensemble.csv and '{words}')"
        )
    if any(name.endswith(".png") for name in written):
        failures.append(f"plot_backbone.py, {case}: wrote {written}")

shutil.rmtree(work)
for failure in failures:
    print("FAIL:", failure)
if not failures:
    print("test_plot_ensemble: error bars from ci_low to ci_high, K = 1 unchanged")
sys.exit(1 if failures else 0)
