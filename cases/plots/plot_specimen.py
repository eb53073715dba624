#!/usr/bin/env python3
"""A particle snapshot of the specimen, to scale, coloured by contact force.

    /usr/bin/python3 plot_specimen.py SNAPSHOT.csv --boundary BOUNDARY.csv \\
        --output specimen.png [--title T]

SNAPSHOT.csv columns: id,shape,x,y,theta,r,a,b,material,contact_force
(shape disk|ellipse, theta in rad, r for disks, semi-axes a, b for ellipses;
the unused size fields may be empty; contact_force = sum of |normal contact
force| on the particle, N/m). BOUNDARY.csv columns: wall,x0,y0,x1,y1, one
row per segment, drawn as black lines.
"""

import argparse
import math

from plot_common import (
    Circle,
    Ellipse,
    InputError,
    LineCollection,
    PatchCollection,
    np,
    plt,
    read_csv,
    run,
    save,
)


def particle_patches(path):
    """(patches, contact forces, x-range, y-range) of a snapshot."""
    data = read_csv(
        path,
        numeric=("id", "x", "y", "theta", "r", "a", "b", "contact_force"),
        text=("shape", "material"),
        allow_empty=("theta", "r", "a", "b"),
    )
    shape = data["shape"]
    x, y, theta = data["x"], data["y"], np.nan_to_num(data["theta"])
    r, a, b = data["r"], data["a"], data["b"]
    force = data["contact_force"]
    if len(shape) == 0:
        raise InputError(f"'{path}' has no particle")
    for column in ("x", "y", "contact_force"):
        if not np.all(np.isfinite(data[column])):
            raise InputError(f"'{path}': column '{column}' has non-finite values")

    patches = []
    extent = np.empty(len(shape))
    for i, kind in enumerate(shape):
        if kind == "disk":
            if not r[i] > 0:
                raise InputError(
                    f"'{path}': disk {data['id'][i]:.0f} has r = {r[i]} "
                    "(must be positive)"
                )
            patches.append(Circle((x[i], y[i]), r[i]))
            extent[i] = r[i]
        elif kind == "ellipse":
            if not (a[i] > 0 and b[i] > 0):
                raise InputError(
                    f"'{path}': ellipse {data['id'][i]:.0f} has a = {a[i]}, "
                    f"b = {b[i]} (both must be positive)"
                )
            patches.append(
                Ellipse(
                    (x[i], y[i]), 2 * a[i], 2 * b[i], angle=math.degrees(theta[i])
                )
            )
            extent[i] = max(a[i], b[i])
        else:
            raise InputError(
                f"'{path}': particle {data['id'][i]:.0f} has shape '{kind}' "
                "(allowed: disk, ellipse)"
            )
    return (
        patches,
        force,
        (np.min(x - extent), np.max(x + extent)),
        (np.min(y - extent), np.max(y + extent)),
    )


def boundary_segments(path):
    """Segments [[(x0, y0), (x1, y1)], ...] of a boundary file."""
    data = read_csv(path, numeric=("x0", "y0", "x1", "y1"), text=("wall",))
    if len(data["wall"]) == 0:
        raise InputError(f"'{path}' has no segment")
    start = np.column_stack((data["x0"], data["y0"]))
    end = np.column_stack((data["x1"], data["y1"]))
    segments = np.stack([start, end], axis=1)
    if not np.all(np.isfinite(segments)):
        raise InputError(f"'{path}': non-finite segment coordinates")
    return segments


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("snapshot", metavar="SNAPSHOT.csv")
    parser.add_argument("--boundary", required=True, metavar="BOUNDARY.csv")
    parser.add_argument("--output", required=True, metavar="PNG")
    parser.add_argument("--title", default=None)
    parser.add_argument("--dpi", type=int, default=200)
    args = parser.parse_args()

    patches, force, x_range, y_range = particle_patches(args.snapshot)
    segments = boundary_segments(args.boundary)
    x_range = (
        min(x_range[0], segments[..., 0].min()),
        max(x_range[1], segments[..., 0].max()),
    )
    y_range = (
        min(y_range[0], segments[..., 1].min()),
        max(y_range[1], segments[..., 1].max()),
    )
    width, height = x_range[1] - x_range[0], y_range[1] - y_range[0]
    margin = 0.02 * max(width, height)

    aspect = height / width if width > 0 else 1.0
    figure_height = min(max(5.0 * aspect, 3.0), 11.0)
    figure, ax = plt.subplots(
        figsize=(figure_height / aspect + 1.6, figure_height + 0.6),
        constrained_layout=True,
    )
    particles = PatchCollection(patches, cmap="viridis", edgecolor="none")
    particles.set_array(force)
    ax.add_collection(particles)
    ax.add_collection(LineCollection(segments, colors="black", linewidths=1.2))
    ax.set_xlim(x_range[0] - margin, x_range[1] + margin)
    ax.set_ylim(y_range[0] - margin, y_range[1] + margin)
    ax.set_aspect("equal", adjustable="box")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    if args.title:
        ax.set_title(args.title)
    figure.colorbar(particles, ax=ax, label="contact force $\\sum|F_n|$ (N/m)")
    save(figure, args.output, dpi=args.dpi)


if __name__ == "__main__":
    run(main)
