#!/usr/bin/env python3
"""The comparison plots keep every point in view: two sweeps drawn on the
same axes (rigid, then elastic with larger stresses), the axes start at 0
and reach the largest value of either, and small-strain loops above the
fitted G_max stay visible; a model marked not valid draws no fitted
curve. Exit status 1 with a message otherwise.

    /usr/bin/python3 test_plot_limits.py
"""

import os
import sys

sys.path.insert(
    0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../cases/plots")
)
from plot_common import (  # noqa: E402
    draw_backbone,
    draw_damping,
    draw_modulus_reduction,
    np,
    plt,
)


def sweep(stress_scale, damping_scale, sigma_ult):
    strain = np.array([6e-4, 1.6e-3, 3.1e-3, 6.3e-3, 1.26e-2, 2.5e-2])
    stress = stress_scale * np.array([11e3, 20e3, 27e3, 50e3, 88e3, 140e3])
    gamma = 1.5 * strain
    backbone = {
        "strain_amplitude": strain,
        "stress_amplitude": stress,
        "shear_strain_amplitude": gamma,
        "shear_stress_amplitude": 0.5 * stress,
        "damping_ratio": damping_scale * np.array([0.07, 0.06, 0.07, 0.09, 0.11, 0.1]),
    }
    model = {
        "E_max": 1.2e7,
        "sigma_ult": sigma_ult,
        "G_max": 3.7e6,
        "gamma_r": 0.028,
        "D_max": 0.23,
        "r_squared": 0.98,
    }
    return backbone, model


failures = []
figure, axes = plt.subplots(1, 3)
# The first sweep's points and fitted curve stay below 90 kPa.
for stress_scale, damping_scale, sigma_ult, colour in (
    (0.6, 0.5, 1e5, "C0"),
    (1.0, 1.0, 2.3e5, "C3"),
):
    backbone, model = sweep(stress_scale, damping_scale, sigma_ult)
    draw_backbone(axes[0], backbone, model, colour)
    draw_modulus_reduction(axes[1], backbone, model, colour)
    draw_damping(axes[2], backbone, model, colour)
figure.canvas.draw()

second = sweep(1.0, 1.0, 2.3e5)[0]
largest = {
    "backbone": 140.0,  # kPa, the second sweep's largest loop tip
    "modulus reduction": np.max(
        second["shear_stress_amplitude"] / second["shear_strain_amplitude"] / 3.7e6
    ),
    "damping": 11.0,  # %
}
for ax, name in zip(axes, largest):
    bottom, top = ax.get_ylim()
    if bottom != 0:
        failures.append(f"{name}: the y axis starts at {bottom}, not 0")
    if top < largest[name]:
        failures.append(
            f"{name}: the y axis ends at {top:.4g}, below the largest point {largest[name]:.4g}"
        )
if axes[0].get_xlim()[0] != 0:
    failures.append("backbone: the x axis does not start at 0")

# A model that model.json marks as not valid draws the points only.
figure, axes = plt.subplots(1, 3)
for valid, expected in ((False, 1), (True, 2)):
    backbone, model = sweep(1.0, 1.0, 2.3e5)
    model["valid"] = valid
    for ax, draw in zip(axes, (draw_backbone, draw_modulus_reduction, draw_damping)):
        ax.clear()
        draw(ax, backbone, model)
        drawn = [line for line in ax.get_lines() if len(line.get_xdata()) > 0]
        if len(drawn) != expected:
            failures.append(
                f"{draw.__name__} with valid = {valid}: {len(drawn)} curves "
                f"drawn, expected {expected}"
            )
plt.close(figure)

if failures:
    sys.exit("test_plot_limits: " + "; ".join(failures))
print("test_plot_limits: every point in view")
