#!/usr/bin/env python3
"""Draws several plots of the other scripts in one Python process.

    /usr/bin/python3 plot_batch.py JOBS.json

JOBS.json is a list of {"script": "plot_loops.py", "arguments": [...]}: each
job runs that script's main() with those arguments as its command line, as
if it had been started alone, and a job that fails reports its error as the
script would and does not stop the others. demfem draws the pictures of a
specimen's runs this way, so that Python and matplotlib start once for all
of them (about 0.4 s a start) instead of once per picture.

Exit status: the number of failed jobs (at most 100); 0 when all were drawn.
"""

import importlib
import json
import os
import sys
import traceback

from plot_common import plt, run


def run_job(job):
    """Runs one job; True if it drew its plot."""
    script = job["script"]
    name, extension = os.path.splitext(script)
    if extension != ".py" or os.path.dirname(script):
        print(f"plot_batch.py: error: '{script}' is not a script of this folder",
              file=sys.stderr)
        return False
    arguments = [str(a) for a in job.get("arguments", [])]
    sys.argv = [os.path.join(os.path.dirname(os.path.abspath(__file__)), script)]
    sys.argv += arguments
    try:
        run(importlib.import_module(name).main)
        return True
    except SystemExit as exit:
        return exit.code in (0, None)
    except Exception:  # a bug in one plot must not lose the others
        traceback.print_exc()
        return False
    finally:
        plt.close("all")


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: plot_batch.py JOBS.json")
    path = sys.argv[1]
    try:
        with open(path) as stream:
            jobs = json.load(stream)
    except (OSError, ValueError) as error:
        sys.exit(f"plot_batch.py: error: '{path}': {error}")
    if not isinstance(jobs, list) or not all(
        isinstance(j, dict) and isinstance(j.get("script"), str) for j in jobs
    ):
        sys.exit(f"plot_batch.py: error: '{path}': expected a list of "
                 "{\"script\": ..., \"arguments\": [...]}")
    failed = sum(not run_job(job) for job in jobs)
    sys.exit(min(failed, 100))


if __name__ == "__main__":
    main()
