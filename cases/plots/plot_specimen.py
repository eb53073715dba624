#!/usr/bin/env python3
"""A particle snapshot of the specimen, to scale, coloured by contact force.

    /usr/bin/python3 plot_specimen.py SNAPSHOT.csv --boundary BOUNDARY.csv \\
        [--frame FRAME.csv] --output specimen.png [--title T]

SNAPSHOT.csv columns: id,shape,x,y,theta,r,a,b,material,contact_force
(shape disk|ellipse, theta in rad, r for disks, semi-axes a, b for ellipses;
the unused size fields may be empty; contact_force = sum of |normal contact
force| on the particle, N/m). BOUNDARY.csv columns: wall,x0,y0,x1,y1, one
row per segment, drawn as black lines. FRAME.csv (the elastic frame's
deformed cells) columns: cell,part,x,y, the outline points of each cell in
order (part platen|membrane), drawn filled under the grains.
"""

import argparse
import math

from plot_common import (
    Circle,
    Ellipse,
    InputError,
    LineCollection,
    Patch,
    PatchCollection,
    Polygon,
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


FRAME_COLOURS = {"platen": "#c3c8cf", "membrane": "#e9b872"}


def frame_cells(path):
    """[(part, points (k × 2)), ...] of a frame file, one per cell."""
    data = read_csv(path, numeric=("cell", "x", "y"), text=("part",))
    cell, part = data["cell"], data["part"]
    if len(cell) == 0:
        raise InputError(f"'{path}' has no cell")
    points = np.column_stack((data["x"], data["y"]))
    if not np.all(np.isfinite(points)):
        raise InputError(f"'{path}': non-finite coordinates")
    cells = []
    starts = np.flatnonzero(np.r_[True, cell[1:] != cell[:-1]])
    for begin, end in zip(starts, np.r_[starts[1:], len(cell)]):
        kind = part[begin]
        if kind not in FRAME_COLOURS:
            raise InputError(
                f"'{path}': cell {cell[begin]:.0f} has part '{kind}' "
                "(allowed: platen, membrane)"
            )
        if end - begin < 3:
            raise InputError(f"'{path}': cell {cell[begin]:.0f} has < 3 points")
        cells.append((kind, points[begin:end]))
    return cells


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("snapshot", metavar="SNAPSHOT.csv")
    parser.add_argument("--boundary", required=True, metavar="BOUNDARY.csv")
    parser.add_argument("--frame", default=None, metavar="FRAME.csv")
    parser.add_argument("--output", required=True, metavar="PNG")
    parser.add_argument("--title", default=None)
    parser.add_argument("--dpi", type=int, default=200)
    args = parser.parse_args()

    patches, force, x_range, y_range = particle_patches(args.snapshot)
    segments = boundary_segments(args.boundary)
    cells = frame_cells(args.frame) if args.frame else []
    every_point = np.concatenate(
        [segments.reshape(-1, 2)] + [points for _, points in cells]
    )
    x_range = (
        min(x_range[0], every_point[:, 0].min()),
        max(x_range[1], every_point[:, 0].max()),
    )
    y_range = (
        min(y_range[0], every_point[:, 1].min()),
        max(y_range[1], every_point[:, 1].max()),
    )
    width, height = x_range[1] - x_range[0], y_range[1] - y_range[0]
    margin = 0.02 * max(width, height)

    # The axes to scale, H high and H / aspect wide, with fixed margins in
    # inches around them for the labels, the title and the colour bar.
    aspect = (height + 2 * margin) / (width + 2 * margin)
    axes_height = min(max(5.0 * aspect, 3.0), 11.0)
    axes_width = axes_height / aspect
    left, bottom, top, gap, bar, right = 0.95, 0.6, 0.55, 0.2, 0.22, 1.05
    figure_width = left + axes_width + gap + bar + right
    figure_height = bottom + axes_height + top
    figure = plt.figure(figsize=(figure_width, figure_height))
    ax = figure.add_axes(
        (
            left / figure_width,
            bottom / figure_height,
            axes_width / figure_width,
            axes_height / figure_height,
        )
    )
    colour_bar_axes = figure.add_axes(
        (
            (left + axes_width + gap) / figure_width,
            (bottom + 0.1 * axes_height) / figure_height,
            bar / figure_width,
            0.8 * axes_height / figure_height,
        )
    )
    if cells:
        ax.add_collection(
            PatchCollection(
                [Polygon(points, closed=True) for _, points in cells],
                facecolors=[FRAME_COLOURS[kind] for kind, _ in cells],
                edgecolors="#6f6f6f",
                linewidths=0.2,
            )
        )
        ax.legend(
            handles=[
                Patch(facecolor=colour, edgecolor="#6f6f6f", label=f"{kind} (FE)")
                for kind, colour in FRAME_COLOURS.items()
            ],
            loc="upper right",
            fontsize="small",
            framealpha=0.9,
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
        # Over the whole figure: a long title may be wider than the axes.
        figure.suptitle(args.title, y=1 - 0.12 / figure_height, va="top")
    figure.colorbar(
        particles, cax=colour_bar_axes, label="contact force $\\sum|F_n|$ (N/m)"
    )
    save(figure, args.output, dpi=args.dpi)


if __name__ == "__main__":
    run(main)
