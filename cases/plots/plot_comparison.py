#!/usr/bin/env python3
"""Rigid against elastic boundaries: backbones with their fits, G/G_max and
D of two amplitude sweeps side by side (doc/design.md §2.7).

    /usr/bin/python3 plot_comparison.py RIGID_SWEEP_DIR ELASTIC_SWEEP_DIR \\
        --output-dir DIR

Reads backbone.csv and model.json of both sweeps and writes
DIR/comparison.png (three panels: backbone, G/G_max, D), and from the
amplitude_NN/history.csv of both sweeps DIR/comparison_loops.png (one panel
per amplitude, the rigid and the elastic loop on top of each other).
"""

import argparse
import glob
import math
import os

from plot_common import (
    draw_backbone,
    draw_damping,
    draw_modulus_reduction,
    output_directory,
    plt,
    read_sweep,
    run,
    save,
)
from plot_loops import load_run


def amplitude_runs(sweep):
    """The amplitude_NN directories of a sweep, in order."""
    return sorted(glob.glob(os.path.join(sweep, "amplitude_[0-9]*")))


def plot_loops(rigid, elastic, path):
    pairs = list(zip(amplitude_runs(rigid), amplitude_runs(elastic)))
    if not pairs:
        return
    columns = min(3, len(pairs))
    rows = math.ceil(len(pairs) / columns)
    figure, axes = plt.subplots(
        rows,
        columns,
        figsize=(5 * columns, 3.8 * rows),
        constrained_layout=True,
        squeeze=False,
    )
    for ax, (rigid_run, elastic_run) in zip(axes.flat, pairs):
        for directory, colour, name in (
            (rigid_run, "C0", "rigid"),
            (elastic_run, "C3", "elastic"),
        ):
            label, _, strain, stress = load_run(directory)
            ax.plot(100 * strain, stress / 1e3, "-", lw=0.8, color=colour, label=name)
        ax.set_title(label, fontsize="small")
        ax.set_xlabel("axial strain $\\varepsilon_1$ (%)")
        ax.set_ylabel("deviator stress $\\sigma_d$ (kPa)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="x-small")
    for ax in list(axes.flat)[len(pairs) :]:
        ax.set_visible(False)
    figure.suptitle("Stress–strain loops: rigid against elastic boundaries")
    save(figure, path)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("rigid", metavar="RIGID_SWEEP_DIR")
    parser.add_argument("elastic", metavar="ELASTIC_SWEEP_DIR")
    parser.add_argument("--output-dir", required=True, metavar="DIR")
    args = parser.parse_args()

    sweeps = (
        ("rigid", "C0", *read_sweep(args.rigid)),
        ("elastic", "C3", *read_sweep(args.elastic)),
    )
    directory = output_directory(args.output_dir)

    figure, axes = plt.subplots(1, 3, figsize=(17, 5.2), constrained_layout=True)
    for label, colour, backbone, model in sweeps:
        draw_backbone(axes[0], backbone, model, colour, label)
        draw_modulus_reduction(axes[1], backbone, model, colour, label)
        draw_damping(axes[2], backbone, model, colour, label)
    for ax, title in zip(axes, ("Backbone curve", "Modulus reduction", "Damping")):
        ax.set_title(title)
        ax.legend(fontsize="x-small")
    figure.suptitle("Rigid against elastic boundaries")
    save(figure, os.path.join(directory, "comparison.png"))
    plot_loops(args.rigid, args.elastic, os.path.join(directory, "comparison_loops.png"))


if __name__ == "__main__":
    run(main)
