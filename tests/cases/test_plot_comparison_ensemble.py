#!/usr/bin/env python3
"""plot_comparison.py with ensembles of K > 1 specimens: the rigid and the
elastic points carry the error bars of their own backbone_ensemble.csv
(ci_low .. ci_high); with comparison.csv of K > 1 a point is hollow where
its quantity's paired difference is not resolved and filled where it is
(stress_amplitude in the backbone, damping_ratio in D; G/G_max unmarked),
and nothing is hollow with comparison.csv of one specimen, of the old
columns or none; comparison_loops.png is drawn from specimen_01 of both
sweeps, its title naming the specimen and its seed; a 'resolved' other
than true/false stops the script with exit status 1 and a message naming
comparison.csv; with K = 1 (no ensemble files) the script writes both
figures without error bars. Exit status 1 with a message otherwise.

    /usr/bin/python3 test_plot_comparison_ensemble.py
"""

import json
import os
import shutil
import subprocess
import sys
import tempfile

plots = os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../cases/plots")
sys.path.insert(0, plots)
from plot_common import np, plt, read_comparison, read_sweep, read_sweep_ensemble  # noqa: E402
from plot_comparison import comparison_figure, loop_sweeps  # noqa: E402

failures = []
work = tempfile.mkdtemp()
AMPLITUDES = [2e-5, 1e-4, 4e-4]
STRAIN = np.array([9.3e-4, 4.65e-3, 1.86e-2])
BASE = {  # mean at each amplitude; the interval is mean * (1 -+ spread)
    "strain_amplitude": STRAIN,
    "stress_amplitude": np.array([19.6e3, 61.5e3, 95.7e3]),
    "shear_strain_amplitude": 1.5 * STRAIN,
    "shear_stress_amplitude": np.array([9.8e3, 30.7e3, 47.8e3]),
    "secant_modulus": np.array([21.1e6, 13.2e6, 5.1e6]),
    "damping_ratio": np.array([0.096, 0.265, 0.252]),
    "shear_strain_amplitude_assumed": 1.5 * STRAIN,
    "shear_modulus": np.array([6.86e6, 3.43e6, 1.19e6]),
}


def write_sweep(directory, scale, spread, ensemble=True):
    os.makedirs(directory, exist_ok=True)
    names = list(BASE)
    mean = {q: (v if q.startswith(("strain", "shear_strain")) else scale * v) for q, v in BASE.items()}
    with open(os.path.join(directory, "backbone.csv"), "w") as f:
        f.write("amplitude," + ",".join(names) + ",n_loops\n")
        for k, s0 in enumerate(AMPLITUDES):
            f.write(f"{s0!r}," + ",".join(repr(mean[q][k]) for q in names) + ",2\n")
    with open(os.path.join(directory, "model.json"), "w") as f:
        json.dump({"model": "hardin-drnevich", "E_max": scale * 2.6e7,
                   "sigma_ult": scale * 1.2e5, "G_max": scale * 7.8e6, "gamma_r": 0.0073,
                   "D_max": 0.36, "r_squared": 0.999, "valid": True, "reason": ""}, f)
    if not ensemble:
        return
    header = ["amplitude"]
    for q in names:
        header += [f"{q}_{s}" for s in ("mean", "sd", "se", "ci_low", "ci_high")]
    with open(os.path.join(directory, "backbone_ensemble.csv"), "w") as f:
        f.write(",".join(header + ["n_specimens"]) + "\n")
        for k, s0 in enumerate(AMPLITUDES):
            row = [repr(s0)]
            for q in names:
                m = mean[q][k]
                row += [repr(m), "1", "0.5", repr(m * (1 - spread)), repr(m * (1 + spread))]
            f.write(",".join(row + ["4"]) + "\n")


def write_loops(sweep, seed):
    for s in (1, 2):
        specimen = os.path.join(sweep, f"specimen_{s:02d}")
        os.makedirs(specimen, exist_ok=True)
        with open(os.path.join(specimen, "parameters.prm"), "w") as f:
            f.write(f"subsection specimen\n  set seed = {seed + s - 1}\nend\n")
        for k, s0 in enumerate(AMPLITUDES):
            run = os.path.join(specimen, f"amplitude_{k + 1:02d}")
            os.makedirs(run, exist_ok=True)
            with open(os.path.join(run, "run.json"), "w") as f:
                json.dump({"amplitude": s0}, f)
            with open(os.path.join(run, "history.csv"), "w") as f:
                f.write("time,phase,axial_strain,deviator_stress\n0,consolidate,0,0\n")
                for j in range(20):
                    e = STRAIN[k] * (1 - np.cos(2 * np.pi * j / 19)) / 2
                    f.write(f"{0.01 * (j + 1)},cyclic,{e},{5e6 * e * (1 + 0.2 * np.sin(2 * np.pi * j / 19))}\n")


def write_comparison(path, n, resolved_stress, resolved_damping, old=False):
    with open(path, "w") as f:
        if old:
            f.write("quantity,amplitude,rigid,elastic,difference,relative_difference\n")
        else:
            f.write("quantity,amplitude,rigid,elastic,difference,relative_difference,"
                    "n_specimens,relative_difference_ci_low,relative_difference_ci_high,resolved\n")
        for k, s0 in enumerate(AMPLITUDES):
            for q, resolved in (("strain_amplitude", [False] * 3), ("stress_amplitude", resolved_stress),
                                ("secant_modulus", [False] * 3), ("damping_ratio", resolved_damping)):
                row = f"{q},{s0!r},1,1.2,0.2,0.2"
                if not old:
                    flag = resolved[k] if isinstance(resolved[k], str) else ("true" if resolved[k] else "false")
                    interval = ",0.1,0.3" if n > 1 else ",,"
                    row += f",{n}{interval},{flag}"
                f.write(row + "\n")
        f.write("E_max,,1,1.2,0.2,0.2" + ("" if old else f",{n},,,false") + "\n")


compare = os.path.join(work, "compare")
rigid, elastic = os.path.join(compare, "rigid"), os.path.join(compare, "elastic")
write_sweep(rigid, 1.0, 0.2)
write_sweep(elastic, 1.3, 0.1)
write_loops(rigid, 5)
write_loops(elastic, 5)
comparison_csv = os.path.join(compare, "comparison.csv")
# Resolved: the stress at 1e-4 and 4e-4, the damping at 2e-5.
write_comparison(comparison_csv, 4, [False, True, True], [True, False, False])


def sweeps():
    result = []
    for label, colour, directory in (("rigid", "C0", rigid), ("elastic", "C3", elastic)):
        backbone, model = read_sweep(directory)
        result.append((label, colour, backbone, model, read_sweep_ensemble(directory, backbone)))
    return result


def hollow_points(ax):
    points = []
    for line in ax.get_lines():
        if line.get_linestyle() == "None" and line.get_markerfacecolor() in ("white", (1.0, 1.0, 1.0, 1.0)):
            points += [(round(x, 9), round(y, 9)) for x, y in zip(*line.get_data())]
    return sorted(points)


def vertical_bars(ax, colour):
    found = []
    for container in ax.containers:
        data_line, _, collections = container.lines
        if data_line.get_color() != colour:
            continue
        for collection in collections:
            for (x0, y0), (x1, y1) in collection.get_segments():
                if x0 == x1:
                    found.append((x0, min(y0, y1), max(y0, y1)))
    return sorted(found)


# 1. Error bars of each side and the resolved marks.
data = sweeps()
figure = comparison_figure(data, read_comparison(comparison_csv))
backbone_ax, modulus_ax, damping_ax = figure.axes[:3]
for label, colour, backbone, _, _ in data:
    spread = 0.2 if label == "rigid" else 0.1
    stress = backbone["stress_amplitude"] / 1e3
    expected = sorted(zip(100 * backbone["strain_amplitude"], stress * (1 - spread), stress * (1 + spread)))
    found = vertical_bars(backbone_ax, colour)
    if len(found) != 3 or not np.allclose(found, expected, rtol=1e-12):
        failures.append(f"{label} backbone: vertical bars {found}, expected {expected}")
    damping = 100 * backbone["damping_ratio"]
    expected = sorted(zip(150 * STRAIN, damping * (1 - spread), damping * (1 + spread)))
    found = vertical_bars(damping_ax, colour)
    if len(found) != 3 or not np.allclose(found, expected, rtol=1e-12):
        failures.append(f"{label} damping: vertical bars {found}, expected {expected}")


def expected_hollow(values, which):
    points = []
    for _, _, backbone, _, _ in data:
        x, y = values(backbone)
        points += [(round(x[k], 9), round(y[k], 9)) for k in which]
    return sorted(points)


for ax, name, values, which in (
    (backbone_ax, "backbone", lambda b: (100 * b["strain_amplitude"], b["stress_amplitude"] / 1e3), [0]),
    (damping_ax, "damping", lambda b: (100 * b["shear_strain_amplitude"], 100 * b["damping_ratio"]), [1, 2]),
    (modulus_ax, "G/G_max", None, []),
):
    expected = expected_hollow(values, which) if values else []
    if hollow_points(ax) != expected:
        failures.append(f"{name}: hollow points {hollow_points(ax)}, expected {expected}")
labels = " | ".join(backbone_ax.get_legend_handles_labels()[1])
for words in ("mean of 4 specimens, 95 % CI", "filled: difference resolved", "hollow: not resolved"):
    if words not in labels:
        failures.append(f"backbone legend lacks '{words}': {labels}")
plt.close(figure)

# 2. No marks from comparison.csv of one specimen, of the old columns, or none.
for case in ("one specimen", "old columns", "no file"):
    path = os.path.join(work, "other.csv")
    if case == "one specimen":
        write_comparison(path, 1, [False] * 3, [False] * 3)
    elif case == "old columns":
        write_comparison(path, 1, [False] * 3, [False] * 3, old=True)
    else:
        path = os.path.join(work, "missing.csv")
    if read_comparison(path) is not None:
        failures.append(f"comparison.csv, {case}: read as marks")
    figure = comparison_figure(data, read_comparison(path))
    if any(hollow_points(ax) for ax in figure.axes):
        failures.append(f"comparison.csv, {case}: hollow points drawn")
    plt.close(figure)

# 3. The loops of specimen_01.
first_rigid, first_elastic, title = loop_sweeps(rigid, elastic)
if os.path.basename(first_rigid) != "specimen_01" or os.path.basename(first_elastic) != "specimen_01":
    failures.append(f"the loops are drawn from {first_rigid}, {first_elastic}")
if "specimen_01 (seed 5)" not in title or "one of 2 specimens" not in title:
    failures.append(f"the loops' title does not say which specimen: {title!r}")


def script(*extra):
    output = os.path.join(work, "out")
    shutil.rmtree(output, ignore_errors=True)
    result = subprocess.run(
        [sys.executable, os.path.join(plots, "plot_comparison.py"), rigid, elastic,
         "--output-dir", output, *extra],
        capture_output=True, text=True,
    )
    return result, sorted(os.listdir(output)) if os.path.isdir(output) else []


both = ["comparison.png", "comparison_loops.png"]
result, written = script()
if result.returncode != 0 or written != both:
    failures.append(f"K = 4: exit status {result.returncode}, wrote {written}; {result.stderr.strip()}")

# 4. A bad 'resolved' refused.
bad = os.path.join(work, "bad.csv")
write_comparison(bad, 4, [False, "maybe", True], [True, False, False])
result, written = script("--comparison", bad)
if result.returncode != 1 or "bad.csv" not in result.stderr or "true, false" not in result.stderr:
    failures.append(f"resolved 'maybe': exit status {result.returncode}, {result.stderr.strip()!r}")

# 5. K = 1: no ensemble files, amplitude_NN in the sweeps themselves.
shutil.rmtree(compare)
for directory, scale in ((rigid, 1.0), (elastic, 1.3)):
    write_sweep(directory, scale, 0.1, ensemble=False)
    write_loops(directory, 5)
    for k in range(len(AMPLITUDES)):
        shutil.copytree(os.path.join(directory, "specimen_01", f"amplitude_{k + 1:02d}"),
                        os.path.join(directory, f"amplitude_{k + 1:02d}"))
    for s in (1, 2):
        shutil.rmtree(os.path.join(directory, f"specimen_{s:02d}"))
write_comparison(comparison_csv, 1, [False] * 3, [False] * 3)
if "specimen" in (loop_sweeps(rigid, elastic)[2] or "specimen"):
    failures.append("K = 1: the loops' title names a specimen")
result, written = script()
if result.returncode != 0 or written != both:
    failures.append(f"K = 1: exit status {result.returncode}, wrote {written}; {result.stderr.strip()}")
figure = comparison_figure(sweeps(), read_comparison(comparison_csv))
if any(ax.containers or ax.collections or hollow_points(ax) for ax in figure.axes):
    failures.append("K = 1: error bars or hollow points drawn")
plt.close(figure)

shutil.rmtree(work)
for failure in failures:
    print("FAIL:", failure)
if not failures:
    print("test_plot_comparison_ensemble: both sides' error bars, resolved marks, loops of specimen_01")
sys.exit(1 if failures else 0)
