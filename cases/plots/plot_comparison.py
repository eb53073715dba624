#!/usr/bin/env python3
"""Rigid against elastic boundaries: backbones with their fits, G/G_max and
D of two amplitude sweeps side by side (doc/design.md §2.7).

    /usr/bin/python3 plot_comparison.py RIGID_SWEEP_DIR ELASTIC_SWEEP_DIR \\
        --output-dir DIR

Reads backbone.csv and model.json of both sweeps and writes
DIR/comparison.png (three panels: backbone, G/G_max, D), and from the
amplitude_NN/history.csv of both sweeps DIR/comparison_loops.png (one panel
per amplitude, the rigid and the elastic loop on top of each other).

Ensembles (K > 1 specimens, doc/design.md §2.11): with the sweeps'
backbone_ensemble.csv the points are the means over the specimens with
error bars of the 95 % Student-t interval of the mean (as plot_backbone.py
draws them). With DIR/comparison.csv (the directory the compare wrote,
the sweeps' parent by default, else --comparison) of two or more
specimens, a point is filled where the paired difference of its quantity
is resolved (its 95 % interval excludes 0: stress_amplitude in the
backbone, damping_ratio in D) and hollow where it is not; G/G_max has no
row of its own in comparison.csv and is not marked. The loops are then
those of specimen_01 of both sweeps (the same packing), the title says so.
"""

import argparse
import glob
import math
import os
import re

from plot_common import (
    InputError,
    draw_backbone,
    draw_damping,
    draw_modulus_reduction,
    np,
    note_resolved,
    output_directory,
    plt,
    read_comparison,
    read_sweep,
    read_sweep_ensemble,
    run,
    save,
)
from plot_loops import load_run


def amplitude_runs(sweep):
    """The amplitude_NN directories of a sweep, in order."""
    return sorted(glob.glob(os.path.join(sweep, "amplitude_[0-9]*")))


def specimens(sweep):
    """The specimen_NN directories of an ensemble sweep, in order."""
    return sorted(
        d for d in glob.glob(os.path.join(sweep, "specimen_[0-9]*")) if os.path.isdir(d)
    )


def seed_of(directory):
    """The specimen seed of a sweep directory's parameters.prm, or None."""
    path = os.path.join(directory, "parameters.prm")
    if not os.path.isfile(path):
        return None
    with open(path) as stream:
        for line in stream:
            match = re.match(r"\s*set\s+seed\s*=\s*(\S+)", line)
            if match:
                return match.group(1)
    return None


def loop_sweeps(rigid, elastic):
    """(rigid directory, elastic directory, title) of the loops to draw: the
    sweeps themselves, or with K > 1 specimens (no amplitude_NN of their
    own) their specimen_01."""
    if amplitude_runs(rigid) or amplitude_runs(elastic):
        return rigid, elastic, "Stress–strain loops: rigid against elastic boundaries"
    rigid_specimens, elastic_specimens = specimens(rigid), specimens(elastic)
    if not rigid_specimens or not elastic_specimens:
        return rigid, elastic, None
    first_rigid, first_elastic = rigid_specimens[0], elastic_specimens[0]
    name = os.path.basename(first_rigid)
    if os.path.basename(first_elastic) != name:
        raise InputError(
            f"'{rigid}' and '{elastic}' have different first specimens "
            f"({name}, {os.path.basename(first_elastic)})"
        )
    seed = seed_of(first_rigid)
    which = f"{name}" + (f" (seed {seed})" if seed is not None else "")
    title = (
        f"Stress–strain loops of {which}, one of {len(rigid_specimens)} "
        "specimens: rigid against elastic boundaries"
    )
    return first_rigid, first_elastic, title


def plot_loops(rigid, elastic, path):
    rigid, elastic, title = loop_sweeps(rigid, elastic)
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
    figure.suptitle(title)
    save(figure, path)


def resolved_at(comparison, quantity, backbone):
    """The `resolved` of comparison.csv for each amplitude of `backbone`, or
    None without the rows (no marking)."""
    if comparison is None or quantity not in comparison:
        return None
    amplitudes, resolved = comparison[quantity]
    marks = []
    for amplitude in backbone["amplitude"]:
        match = np.flatnonzero(np.isclose(amplitudes, amplitude, rtol=1e-9, atol=0))
        if len(match) != 1:
            return None
        marks.append(resolved[match[0]])
    return np.asarray(marks, dtype=bool)


def comparison_figure(sweeps, comparison):
    """The three panels of comparison.png. `sweeps`: (label, colour,
    backbone, model, ensemble or None) of each sweep; `comparison`: what
    read_comparison gives (None: no marking)."""
    counts = {e.n_specimens for *_, e in sweeps if e is not None}
    figure, axes = plt.subplots(
        1, 3, figsize=(17, 7 if counts else 5.2), constrained_layout=True
    )
    marked = [False, False, False]
    for label, colour, backbone, model, ensemble in sweeps:
        for j, (draw, quantity) in enumerate(
            (
                (draw_backbone, "stress_amplitude"),
                (draw_modulus_reduction, None),
                (draw_damping, "damping_ratio"),
            )
        ):
            resolved = resolved_at(comparison, quantity, backbone) if quantity else None
            marked[j] = marked[j] or resolved is not None
            draw(axes[j], backbone, model, colour, label, ensemble, resolved)
    for ax, title, mark in zip(
        axes, ("Backbone curve", "Modulus reduction", "Damping"), marked
    ):
        if mark:
            note_resolved(ax)
        elif any(marked):
            ax.plot([], [], " ", label="not marked: comparison.csv has no $G$ row")
        ax.set_title(title)
        if counts:
            # Below the panel: with error bars the data fill the axes.
            ax.legend(
                fontsize="x-small", loc="upper center", bbox_to_anchor=(0.5, -0.13)
            )
        else:
            ax.legend(fontsize="x-small")
    title = "Rigid against elastic boundaries"
    if counts:
        title += (
            f": mean of {'/'.join(str(k) for k in sorted(counts))} specimens, "
            "error bars the 95 % CI of the mean"
        )
    figure.suptitle(title)
    return figure


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("rigid", metavar="RIGID_SWEEP_DIR")
    parser.add_argument("elastic", metavar="ELASTIC_SWEEP_DIR")
    parser.add_argument("--output-dir", required=True, metavar="DIR")
    parser.add_argument(
        "--comparison",
        metavar="CSV",
        help="comparison.csv (default: the one in the sweeps' parent directory)",
    )
    args = parser.parse_args()

    sweeps = []
    for label, colour, directory in (
        ("rigid", "C0", args.rigid),
        ("elastic", "C3", args.elastic),
    ):
        backbone, model = read_sweep(directory)
        sweeps.append(
            (label, colour, backbone, model, read_sweep_ensemble(directory, backbone))
        )
    comparison_path = args.comparison or os.path.join(
        os.path.dirname(os.path.abspath(args.rigid)), "comparison.csv"
    )
    comparison = read_comparison(comparison_path)
    directory = output_directory(args.output_dir)

    figure = comparison_figure(sweeps, comparison)
    save(figure, os.path.join(directory, "comparison.png"))
    plot_loops(args.rigid, args.elastic, os.path.join(directory, "comparison_loops.png"))


if __name__ == "__main__":
    run(main)
