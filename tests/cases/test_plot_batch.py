#!/usr/bin/env python3
"""plot_batch.py, which draws a specimen's pictures in one Python process,
draws each job as its script alone draws it (the same PNG bytes), goes on
past a failing job, names the failed script and its missing file, and exits
with the number of failed jobs; a job file that is not a list of jobs, or a
script from elsewhere, is refused with a message naming it. Exit status 1
with a message otherwise.

    /usr/bin/python3 test_plot_batch.py
"""

import json
import os
import subprocess
import sys
import tempfile

from specimen_snapshot import SNAPSHOT, WALLS, write_file

plots = os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../cases/plots")
batch = os.path.join(plots, "plot_batch.py")
failures = []
work = tempfile.mkdtemp()


def write(name, text):
    return write_file(work, name, text)


def check(condition, message):
    if not condition:
        failures.append(message)


grains = write("grains.csv", SNAPSHOT)
walls = write("walls.csv", WALLS)


def specimen_job(output, title, snapshot=grains):
    return {
        "script": "plot_specimen.py",
        "arguments": [snapshot, "--boundary", walls, "--output", output, "--title", title],
    }


def run_batch(jobs):
    path = write("jobs.json", json.dumps(jobs) if not isinstance(jobs, str) else jobs)
    return subprocess.run([sys.executable, batch, path], capture_output=True, text=True)


# Two pictures around a job whose snapshot does not exist.
first, second = os.path.join(work, "first.png"), os.path.join(work, "second.png")
missing = os.path.join(work, "no_such_snapshot.csv")
result = run_batch(
    [
        specimen_job(first, "first"),
        specimen_job(os.path.join(work, "never.png"), "missing", missing),
        specimen_job(second, "second"),
    ]
)
check(result.returncode == 1, f"one failed job: exit status {result.returncode}, expected 1")
check("plot_specimen.py" in result.stderr and missing in result.stderr,
      f"the failure names the script and the missing file: {result.stderr!r}")
check(not os.path.exists(os.path.join(work, "never.png")), "the failed job wrote a picture")
for path in (first, second):
    check(os.path.isfile(path) and open(path, "rb").read(8) == b"\x89PNG\r\n\x1a\n",
          f"{path}: no PNG after a failed job before it")

# The same picture from the script alone: the same bytes.
alone = os.path.join(work, "alone.png")
result = subprocess.run(
    [sys.executable, os.path.join(plots, "plot_specimen.py"), grains, "--boundary", walls,
     "--output", alone, "--title", "first"],
    capture_output=True, text=True)
check(result.returncode == 0, f"plot_specimen.py alone failed: {result.stderr}")
if os.path.isfile(alone) and os.path.isfile(first):
    check(open(alone, "rb").read() == open(first, "rb").read(),
          "the batch's picture differs from the script's own")

# All jobs drawn: exit status 0.
result = run_batch([specimen_job(os.path.join(work, "third.png"), "third")])
check(result.returncode == 0, f"a good batch: exit status {result.returncode}: {result.stderr}")

# Bad job files and scripts.
for text, what in (("{\"script\": \"plot_loops.py\"}", "not a list"),
                   ("[{\"script\": \"plot_loops.py\"", "not JSON")):
    result = run_batch(text)
    check(result.returncode != 0 and "jobs.json" in result.stderr,
          f"a job file that is {what}: status {result.returncode}, {result.stderr!r}")
result = run_batch([{"script": "../plot_elsewhere.py", "arguments": []}])
check(result.returncode == 1 and "../plot_elsewhere.py" in result.stderr,
      f"a script from elsewhere: status {result.returncode}, {result.stderr!r}")

if failures:
    print("\n".join(failures))
    sys.exit(1)
print("plot_batch.py: pictures as the scripts draw them, failures named and counted")
