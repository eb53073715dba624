#!/usr/bin/env python3
"""Stress–strain loops of one or more runs (doc/design.md §2.6 items 4–6).

    /usr/bin/python3 plot_loops.py RUN_DIR [RUN_DIR ...] --output loops.png

Reads RUN_DIR/history.csv (columns time, phase, axial_strain,
deviator_stress, ...) and plots deviator stress against axial strain over the
cyclic phase, one colour per run, labelled with the amplitude s0 of
RUN_DIR/run.json (key "amplitude", m) if present, else the directory name.
With "axial_stress": "grains" in run.json the deviator is
bottom_grain_stress - confining_stress, with "weight_corrected"
weight_corrected_bottom_stress - confining_stress (the stress of the run's
loops).
"""

import argparse
import math
import os

from plot_common import InputError, np, plt, read_csv, read_json, run, save


# The history column of the axial stress for each choice of cyclic
# loading/axial stress (load_cell: the deviator_stress column itself).
COLUMNS = {
    "load_cell": None,
    "grains": "bottom_grain_stress",
    "weight_corrected": "weight_corrected_bottom_stress",
}


def load_run(directory):
    """(label, amplitude or None, axial strain, deviator stress) of the cyclic
    phase of a run."""
    if not os.path.isdir(directory):
        raise InputError(f"'{directory}' is not a directory")
    name = os.path.basename(os.path.normpath(directory))
    amplitude = None
    axial_stress = "load_cell"
    run_json = os.path.join(directory, "run.json")
    if os.path.exists(run_json):
        summary = read_json(run_json)
        value = summary.get("amplitude")
        if value is not None:
            if (
                isinstance(value, bool)
                or not isinstance(value, (int, float))
                or not math.isfinite(value)
            ):
                raise InputError(f"'{run_json}': \"amplitude\" is not a number")
            amplitude = float(value)
        axial_stress = summary.get("axial_stress", "load_cell")
        if axial_stress not in COLUMNS:
            raise InputError(
                f"'{run_json}': \"axial_stress\" is '{axial_stress}' "
                "(allowed: load_cell, grains, weight_corrected)"
            )

    path = os.path.join(directory, "history.csv")
    column = COLUMNS[axial_stress]
    columns = (column, "confining_stress") if column else ("deviator_stress",)
    history = read_csv(
        path, numeric=("time", "axial_strain") + columns, text=("phase",)
    )
    cyclic = np.array([phase == "cyclic" for phase in history["phase"]], dtype=bool)
    if not np.any(cyclic):
        raise InputError(f"'{path}' has no row in phase 'cyclic'")
    if column:
        deviator = history[column] - history["confining_stress"]
    else:
        deviator = history["deviator_stress"]

    label = f"$s_0$ = {amplitude:.3g} m" if amplitude is not None else name
    return (label, amplitude, history["axial_strain"][cyclic], deviator[cyclic])


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("runs", nargs="+", metavar="RUN_DIR", help="run directories")
    parser.add_argument("--output", required=True, metavar="PNG", help="output file")
    parser.add_argument("--title", default="Stress–strain loops (cyclic phase)")
    args = parser.parse_args()

    runs = [load_run(directory) for directory in args.runs]
    # Smallest amplitude first when all are known, else as given.
    if all(r[1] is not None for r in runs):
        runs.sort(key=lambda r: r[1])
    colours = plt.cm.viridis(np.linspace(0.0, 0.9, len(runs)))

    figure, ax = plt.subplots(figsize=(7, 5), constrained_layout=True)
    for (label, _, strain, stress), colour in zip(runs, colours):
        ax.plot(100 * strain, stress / 1e3, "-", lw=0.9, color=colour, label=label)
    ax.set_xlabel("axial strain $\\varepsilon_1$ (%)")
    ax.set_ylabel("deviator stress $\\sigma_d$ (kPa)")
    ax.set_title(args.title)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize="small")
    save(figure, args.output)


if __name__ == "__main__":
    run(main)
