#!/usr/bin/env python3
"""plot_loops.py draws the loops of the stress the run's analysis used: the
deviator_stress column, or bottom_grain_stress - confining_stress when
run.json says "axial_stress": "grains", weight_corrected_bottom_stress -
confining_stress with "weight_corrected"; another value stops with a message
naming run.json and the allowed values. Exit status 1 with a message
otherwise.

    /usr/bin/python3 test_plot_loops.py
"""

import json
import os
import sys
import tempfile

sys.path.insert(
    0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../cases/plots")
)
from plot_common import InputError, np  # noqa: E402
from plot_loops import load_run  # noqa: E402

failures = []
work = tempfile.mkdtemp()
with open(os.path.join(work, "history.csv"), "w") as f:
    f.write(
        "time,phase,axial_strain,deviator_stress,bottom_grain_stress,confining_stress,"
        "weight_corrected_bottom_stress\n"
        "0.0,consolidate,0,5,105,100,104\n"
        "0.1,cyclic,0.001,40,130,100,129\n"
        "0.2,cyclic,0.002,70,150,101,149\n"
    )


def summary(**entries):
    with open(os.path.join(work, "run.json"), "w") as f:
        json.dump({"amplitude": 1e-4, **entries}, f)


for entries, expected in (({}, [40, 70]), ({"axial_stress": "load_cell"}, [40, 70]),
                          ({"axial_stress": "grains"}, [30, 49]),
                          ({"axial_stress": "weight_corrected"}, [29, 48])):
    summary(**entries)
    _, amplitude, strain, stress = load_run(work)
    if amplitude != 1e-4 or list(strain) != [0.001, 0.002] or not np.array_equal(stress, expected):
        failures.append(f"{entries}: stress {list(stress)}, expected {expected}")

summary(axial_stress="membrane")
try:
    load_run(work)
    failures.append("axial_stress 'membrane' was accepted")
except InputError as error:
    message = str(error)
    if "run.json" not in message or "load_cell, grains" not in message:
        failures.append(f"the message does not name the file and the values: {message}")

for failure in failures:
    print("FAIL:", failure)
sys.exit(1 if failures else 0)
