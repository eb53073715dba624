#!/usr/bin/env python3
"""Backbone curve, modulus reduction and damping of an amplitude sweep
(doc/design.md §2.6 item 7).

    /usr/bin/python3 plot_backbone.py SWEEP_DIR --output-dir DIR

Reads SWEEP_DIR/backbone.csv and SWEEP_DIR/model.json and writes
DIR/backbone.png (loop tips and the fitted hyperbola), DIR/modulus_reduction.png
(G/G_max against γ, log axis) and DIR/damping.png (D against γ). A model
that model.json marks as not valid ("valid": false) is not drawn: the
plots show the measured points and the model's "reason".

With SWEEP_DIR/backbone_ensemble.csv (a sweep of K > 1 specimens) the
points are the means over the specimens with error bars from ci_low to
ci_high, the 95 % Student-t interval of the mean (K − 1 degrees of
freedom), of both coordinates; G/G_max is then the mean of the specimens'
τ_a/γ_a (the file's shear_modulus) over G_max. When the file has the
volumetric_strain_amplitude columns, DIR/volumetric_strain.png shows the
volumetric against the axial strain amplitude with their intervals.
Without the file (one specimen) the figures are those of a single sweep.
"""

import argparse
import os
import textwrap

from plot_common import (
    draw_backbone,
    draw_damping,
    draw_modulus_reduction,
    draw_volumetric_strain,
    ensemble_note,
    output_directory,
    plt,
    read_sweep,
    read_sweep_ensemble,
    valid_fit,
    run,
    save,
)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweep", metavar="SWEEP_DIR", help="sweep directory")
    parser.add_argument("--output-dir", required=True, metavar="DIR")
    args = parser.parse_args()

    backbone, model = read_sweep(args.sweep)
    ensemble = read_sweep_ensemble(args.sweep, backbone)
    directory = output_directory(args.output_dir)
    for name, draw, title in (
        ("backbone.png", draw_backbone, "Backbone curve (Hardin–Drnevich fit)"),
        ("modulus_reduction.png", draw_modulus_reduction, "Modulus reduction"),
        ("damping.png", draw_damping, "Damping ratio"),
    ):
        figure, ax = plt.subplots(figsize=(6.5, 4.8), constrained_layout=True)
        draw(ax, backbone, model, ensemble=ensemble)
        if not valid_fit(model):
            title = title.replace("Hardin–Drnevich fit", "no valid fit")
            ax.text(
                0.5,
                -0.2,
                textwrap.fill("Not fitted: " + model.get("reason", ""), 95),
                transform=ax.transAxes,
                ha="center",
                va="top",
                fontsize="x-small",
            )
        if ensemble is not None:
            title = title.replace("Hardin–Drnevich fit", "Hardin–Drnevich fit of the means")
            title += f"\n{ensemble_note(ensemble)} of the mean"
        ax.set_title(title)
        ax.legend(fontsize="small")
        save(figure, os.path.join(directory, name))
    if ensemble is not None and ensemble.has("volumetric_strain_amplitude"):
        figure, ax = plt.subplots(figsize=(6.5, 4.8), constrained_layout=True)
        draw_volumetric_strain(ax, ensemble)
        ax.set_title(f"Volumetric strain amplitude\n{ensemble_note(ensemble)} of the mean")
        ax.legend(fontsize="small")
        save(figure, os.path.join(directory, "volumetric_strain.png"))

if __name__ == "__main__":
    run(main)
