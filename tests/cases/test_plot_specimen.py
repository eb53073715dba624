#!/usr/bin/env python3
"""plot_specimen.py draws the grains, the faces and the elastic frame's
deformed cells: every label, the title and the colour bar lie inside the
figure, the axes hold every cell point, and a frame file with a part other
than platen or membrane stops with a message naming the file and the
allowed parts, writing no picture. Exit status 1 with a message otherwise.

    /usr/bin/python3 test_plot_specimen.py
"""

import os
import subprocess
import sys
import tempfile

plots = os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../cases/plots")
sys.path.insert(0, plots)
import plot_specimen  # noqa: E402
from specimen_snapshot import SNAPSHOT, WALLS, write_file  # noqa: E402

failures = []
work = tempfile.mkdtemp()


def write(name, text):
    return write_file(work, name, text)


# A specimen 8 mm wide and 30 mm high between 10 mm platens, membranes 1 mm.
grains = write("grains.csv", SNAPSHOT)
walls = write("walls.csv", WALLS)
frame_rows = ["cell,part,x,y"]
cells = [
    ("platen", (-0.001, -0.01), (0.009, 0.0)),
    ("platen", (-0.001, 0.03), (0.009, 0.04)),
    ("membrane", (-0.001, 0.0), (0.0, 0.03)),
    ("membrane", (0.008, 0.0), (0.009, 0.03)),
]
for c, (part, (x0, y0), (x1, y1)) in enumerate(cells):
    for x, y in ((x0, y0), (x1, y0), (x1, y1), (x0, y1)):
        frame_rows.append(f"{c},{part},{x},{y}")
frame = write("frame.csv", "\n".join(frame_rows) + "\n")

# The layout, from the figure as it is saved.
seen = {}


def inspect(figure, path, dpi=150):
    figure.canvas.draw()
    renderer = figure.canvas.get_renderer()
    box = figure.bbox
    ax = figure.axes[0]
    for name, artist in (
        ("x label", ax.xaxis.label),
        ("y label", ax.yaxis.label),
        ("title", figure._suptitle),
        ("colour bar label", figure.axes[1].yaxis.label),
    ):
        extent = artist.get_window_extent(renderer)
        if not (
            extent.x0 >= box.x0 - 0.5
            and extent.x1 <= box.x1 + 0.5
            and extent.y0 >= box.y0 - 0.5
            and extent.y1 <= box.y1 + 0.5
        ):
            failures.append(f"the {name} lies outside the figure: {extent} in {box}")
    seen["limits"] = (ax.get_xlim(), ax.get_ylim())


plot_specimen.save = inspect
sys.argv = [
    "plot_specimen.py",
    grains,
    "--boundary",
    walls,
    "--frame",
    frame,
    "--output",
    os.path.join(work, "unused.png"),
    "--title",
    "elastic frame at peak load, s0 = 0.0008 m",
]
plot_specimen.main()
(x_lo, x_hi), (y_lo, y_hi) = seen["limits"]
if not (x_lo <= -0.001 and x_hi >= 0.009 and y_lo <= -0.01 and y_hi >= 0.04):
    failures.append(f"the axes {seen['limits']} do not hold every cell of the frame")

# The script itself, with the frame and with a bad part.
script = os.path.join(plots, "plot_specimen.py")


def draw(frame_file, output):
    arguments = [script, grains, "--boundary", walls, "--frame", frame_file]
    return subprocess.run(
        [sys.executable] + arguments + ["--output", output],
        capture_output=True,
        text=True,
    )


picture = os.path.join(work, "specimen.png")
done = draw(frame, picture)
if done.returncode != 0 or not os.path.isfile(picture):
    failures.append(f"the picture with the frame failed: {done.stderr}")
bad = write("bad_frame.csv", "\n".join(frame_rows).replace("membrane", "rubber") + "\n")
bad_picture = os.path.join(work, "bad.png")
done = draw(bad, bad_picture)
message = done.stderr.strip()
if done.returncode == 0 or "bad_frame.csv" not in message or "platen, membrane" not in message:
    failures.append(f"a bad part: status {done.returncode}, message '{message}'")
if os.path.exists(bad_picture):
    failures.append("a bad frame file still wrote a picture")

for f in failures:
    print("FAIL:", f)
if failures:
    sys.exit(1)
print("the specimen picture keeps its labels and the frame in view, and refuses a bad part")
