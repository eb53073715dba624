"""A demfem run's ParaView files opened with ParaView's own readers, as a
user opens them (doc/outputs.md): frame/frame.pvd (PVD reader),
frame/frame.xdmf (XDMF reader) and particles.xdmf (XDMF 3 reader). Checks
every step is there, the frame's fields agree between its two files, and
every particle is in the first and last snapshot with finite fields.
  pvpython --force-offscreen-rendering paraview_readers.py RUN_DIR
Prints one line per check; exits non-zero if one fails."""
import glob
import json
import math
import os
import sys

from paraview import servermanager as sm
from paraview.simple import PVDReader, XDMFReader, Xdmf3ReaderS

run = sys.argv[1]
failures = []


def check(ok, what):
    print(("ok    " if ok else "FAIL  ") + what)
    if not ok:
        failures.append(what)


def ranges(reader, time, names, association="POINTS"):
    reader.UpdatePipeline(time=time)
    data = sm.Fetch(reader)
    while data.IsA("vtkCompositeDataSet"):  # multiblock, multipiece: the one dataset in it
        data = data.GetBlock(0) if data.IsA("vtkMultiBlockDataSet") else data.GetPiece(0)
    fields = data.GetPointData() if association == "POINTS" else data.GetCellData()
    out = {}
    for name in names:
        array = fields.GetArray(name)
        out[name] = None if array is None else [array.GetRange(c) for c in range(array.GetNumberOfComponents())]
    return data.GetNumberOfPoints(), data.GetNumberOfCells(), out


def finite(r):
    return r is not None and all(math.isfinite(v) for c in r for v in c)


particles = json.load(open(os.path.join(run, "run.json")))["particles"]

# The frame: the same steps and fields through both of its files.
pvd_path = os.path.join(run, "frame", "frame.pvd")
xdmf_path = os.path.join(run, "frame", "frame.xdmf")
n_pvtu = len(glob.glob(os.path.join(run, "frame", "frame_*.pvtu")))
pvd = PVDReader(FileName=pvd_path)
xdmf = XDMFReader(FileNames=[xdmf_path])
check(len(pvd.TimestepValues) == n_pvtu and n_pvtu > 1,
      f"{pvd_path}: {len(pvd.TimestepValues)} steps, {n_pvtu} .pvtu files")
# (deal.II writes the .xdmf times with 6 significant digits.)
check(len(xdmf.TimestepValues) == len(pvd.TimestepValues) and all(
          abs(a - b) <= 1e-5 * abs(b) for a, b in zip(xdmf.TimestepValues, pvd.TimestepValues)),
      f"{xdmf_path}: the times of the .pvd, {len(xdmf.TimestepValues)} steps")
last = pvd.TimestepValues[-1]
points, cells, pvd_fields = ranges(pvd, last, ["displacement", "velocity", "material_id"])
check(cells > 0 and all(finite(r) for r in pvd_fields.values()),
      f"{pvd_path}: {points} points, {cells} cells, displacement, velocity and material_id finite at t = {last}")
check(pvd_fields["displacement"] is not None and max(abs(v) for c in pvd_fields["displacement"] for v in c) > 0,
      f"{pvd_path}: the frame has deformed at the last step")
_, x_cells, xdmf_fields = ranges(xdmf, xdmf.TimestepValues[-1], ["displacement", "velocity"])
check(x_cells == cells, f"{xdmf_path}: {x_cells} cells, as the .pvd")
for name in ("displacement", "velocity"):
    a, b = pvd_fields[name], xdmf_fields[name]
    same = a is not None and b is not None and all(
        abs(p - q) <= 1e-12 * (1 + abs(p)) for ca, cb in zip(a, b) for p, q in zip(ca, cb))
    check(same, f"{name} ranges agree between {pvd_path} and {xdmf_path}: {a} / {b}")

# The particles: every snapshot, every particle, its fields.
path = os.path.join(run, "particles.xdmf")
n_h5 = len(glob.glob(os.path.join(run, "particles_*.h5")))
grains = Xdmf3ReaderS(FileName=[path])
check(len(grains.TimestepValues) == n_h5 and n_h5 > 1,
      f"{path}: {len(grains.TimestepValues)} snapshots, {n_h5} .h5 files")
for time in (grains.TimestepValues[0], grains.TimestepValues[-1]):
    _, n, fields = ranges(grains, time, ["id", "velocity", "force"], "CELLS")
    check(n == particles and all(finite(r) for r in fields.values()),
          f"{path}: {n} particles (run.json: {particles}), id, velocity and force finite at t = {time}")
    check(fields["id"] is not None and fields["id"][0] == (0.0, particles - 1.0),
          f"{path}: ids 0 … {particles - 1} at t = {time}: {fields['id']}")

sys.exit(1 if failures else 0)
