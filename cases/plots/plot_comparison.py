#!/usr/bin/env python3
"""Rigid against elastic boundaries: backbones with their fits, G/G_max and
D of two amplitude sweeps side by side (DESIGN.md §2.7).

    /usr/bin/python3 plot_comparison.py RIGID_SWEEP_DIR ELASTIC_SWEEP_DIR \\
        --output-dir DIR

Reads backbone.csv and model.json of both sweeps and writes
DIR/comparison.png (three panels: backbone, G/G_max, D).
"""

import argparse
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


if __name__ == "__main__":
    run(main)
