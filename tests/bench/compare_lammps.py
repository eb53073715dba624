#!/usr/bin/env python3
"""Runs the same dense 2D disk packing in demfem's DEM (bench_dem) and in
LAMMPS (gran/hooke/history and gran/hertz/history with fix enforce2d), in one
invocation, and prints particle-steps per second of both and their ratio.

  tests/bench/compare_lammps.py [--build build] [--n 1000,10000,100000]
                                [--threads 1,2] [--steps 2000] [--repeat 5]
                                [--packings DIR]

The first line names the instruction set (x86-64 level) and flags demfem was
built with and the CPU's vector extensions. An AVX2 build on any x86-64 CPU
that has AVX2: cmake -B build-v3 -DDEMFEM_MARCH=x86-64-v3; a generic one:
-DDEMFEM_NATIVE=OFF.

bench_dem settles the packing once per N (40000 steps on all threads) and
writes it as a LAMMPS data file; every timed run of either code then starts
from exactly that state (positions, radii, velocities, no contact history)
with the same N, radii, density, friction, time step, gravity, walls,
neighbour skin and step count. With --packings DIR the packings are kept in
DIR (packing_N.data and its .vars) and a packing already there is used
instead of settling it again: every build gives the same bits, so one
packing serves the invocations of every build.
Both codes time only the stepping loop (LAMMPS: "Loop time"). The stiffness of
the LAMMPS laws is matched to the tangent stiffness of the `paper` law at the
typical overlap of the packing (see stiffness() below). Threads: demfem uses
OpenMP (OMP_NUM_THREADS); the Debian LAMMPS has no OPENMP package, so its
2-thread figure is 2 MPI ranks (mpirun -np 2). Medians over --repeat runs.
Needs the Debian package lammps (cases/install-dependencies --bench).
"""
import argparse
import math
import os
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

# Material of bench_dem (tests/bench/bench_dem.cc): E = 1e7 Pa, nu = 0.25,
# rho = 2500, mu = 0.5, e = 0.5, r in [0.4, 0.5] mm.
E, NU, MU, RESTITUTION = 1e7, 0.25, 0.5, 0.5
R_MEAN = 4.5e-4


def stiffness():
    """LAMMPS coefficients with the paper law's stiffness at a typical overlap.

    paper law: K ~ pi E*/2 with E* = E/(2(1-nu^2)) for a pair (per unit
    thickness). hooke: F = kn delta, so kn = K. hertz: F = kn delta sqrt(R* delta)
    (LAMMPS's 2D disks keep the 3D Hertz form), tangent stiffness
    1.5 kn sqrt(R* delta); equal to K at delta = 1e-6 m (the packing's mean
    overlap is of that order)."""
    e_star = E / (2 * (1 - NU * NU))
    k = 0.5 * math.pi * e_star
    r_star = 0.5 * R_MEAN
    kn_hertz = k / (1.5 * math.sqrt(r_star * 1e-6))
    return k, kn_hertz


def lammps_input(data, law, kn, steps):
    kt = 2.0 / 7.0 * kn  # the LAMMPS default ratio
    # gamma_n: damping for e = 0.5 with a linear spring of stiffness K and the
    # reduced mass of two mean disks (mass per unit thickness).
    mass = 2500 * math.pi * R_MEAN ** 2
    zeta = -math.log(RESTITUTION) / math.sqrt(math.pi ** 2 + math.log(RESTITUTION) ** 2)
    k, _ = stiffness()
    gamma_n = 2 * zeta * math.sqrt(k / (0.5 * mass))
    style = "gran/hooke/history" if law == "hooke" else "gran/hertz/history"
    wall = "hooke/history" if law == "hooke" else "hertz/history"
    coefficients = f"{kn} {kt} {gamma_n} {0.5 * gamma_n} {MU} 1"
    return f"""dimension 2
units si
atom_style sphere
boundary f f p
comm_modify vel yes
include {data}.vars
read_data {data}
pair_style {style} {coefficients}
pair_coeff * *
neighbor {0.3 * 4e-4} bin
neigh_modify delay 0 every 1 check yes
fix integrate all nve/sphere disc
fix gravity all gravity 9.81 vector 0 -1 0
fix plane all enforce2d
fix bottom all wall/gran {wall} {coefficients} yplane 0 NULL
fix sides all wall/gran {wall} {coefficients} xplane 0 ${{width}}
timestep ${{dt}}
thermo_style custom step atoms ke
thermo 1000000
run {steps}
"""


def settle_packing(build, n, data):
    subprocess.run([os.path.join(build, "tests/bench/bench_dem"), "--n", str(n),
                    "--steps", "0", "--lammps-data", data],
                   check=True, capture_output=True, text=True)


def run_demfem(build, n, threads, steps, data):
    env = dict(os.environ, OMP_NUM_THREADS=str(threads))
    out = subprocess.run([os.path.join(build, "tests/bench/bench_dem"), "--read-data", data,
                          "--settle", "0", "--steps", str(steps)],
                         env=env, check=True, capture_output=True, text=True).stdout
    head, _, flags = out.partition(" flags ")
    fields = head.split()
    values = dict(zip(fields[0::2], fields[1::2]))
    values["flags"] = flags.strip()
    return float(values["particle_steps_per_second"]), float(values["contacts_per_particle"]), values


def run_lammps(n, threads, steps, data, law, kn):
    with open(data + f".{law}.in", "w") as f:
        f.write(lammps_input(data, law, kn, steps))
    command = ["lmp", "-in", data + f".{law}.in", "-log", "none", "-screen", "none"]
    if threads > 1:
        command = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(threads)] + command
    # -screen none hides the loop time: read it from a log file instead.
    log = data + f".{law}.log"
    command[command.index("-log") + 1] = log
    env = dict(os.environ, OMP_NUM_THREADS="1")
    subprocess.run(command, check=True, capture_output=True, text=True, env=env)
    text = open(log).read()
    match = re.search(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
    if not match:
        raise RuntimeError("no loop time in the LAMMPS log " + log)
    seconds, _, steps_done, atoms = match.groups()
    return int(atoms) * int(steps_done) / float(seconds)


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--build", default=os.path.join(ROOT, "build"))
    parser.add_argument("--n", default="1000,10000,100000")
    parser.add_argument("--threads", default="1,2")
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--demfem-only", default="1000000",
                        help="sizes run in demfem only (comma-separated, '' for none)")
    parser.add_argument("--packings", default="",
                        help="folder that keeps the settled packings between invocations "
                             "(one already there is used as it is)")
    args = parser.parse_args()
    if shutil.which("lmp") is None:
        sys.exit("compare_lammps.py: error: LAMMPS (lmp) not found; run cases/install-dependencies --bench")
    kn_hooke, kn_hertz = stiffness()
    sizes = [int(s) for s in args.n.split(",") if s]
    extra = [int(s) for s in args.demfem_only.split(",") if s]
    announced = False
    with tempfile.TemporaryDirectory() as tmp:
        for n in sizes + extra:
            data = os.path.join(tmp, f"packing_{n}.data")
            if args.packings:
                kept = os.path.join(args.packings, f"packing_{n}.data")
                if not (os.path.exists(kept) and os.path.exists(kept + ".vars")):
                    os.makedirs(args.packings, exist_ok=True)
                    settle_packing(args.build, n, kept)
                # The runs write their inputs and logs beside the data file.
                shutil.copy(kept, data)
                shutil.copy(kept + ".vars", data + ".vars")
            else:
                settle_packing(args.build, n, data)
            for threads in [int(t) for t in args.threads.split(",")]:
                ours, hooke, hertz, ratio_hooke, ratio_hertz, z = [], [], [], [], [], 0
                for k in range(args.repeat):
                    pps, z, build = run_demfem(args.build, n, threads, args.steps, data)
                    if not announced:
                        # Which instruction set and flags the rows below used.
                        print(f"# demfem build: {build['target_level']}, pair kernels: "
                              f"{build.get('kernels', 'baseline')}, flags: {build['flags']}; "
                              f"CPU vector extensions: {build['cpu_extensions']}")
                        print(f"{'N':>8} {'threads':>7} {'demfem':>12} {'hooke':>12} {'hertz':>12} "
                              f"{'demfem/hooke':>12} {'demfem/hertz':>12} {'contacts/particle':>17}", flush=True)
                        announced = True
                    ours.append(pps)
                    if n in sizes:
                        h = run_lammps(n, threads, args.steps, data, "hooke", kn_hooke)
                        z2 = run_lammps(n, threads, args.steps, data, "hertz", kn_hertz)
                        hooke.append(h)
                        hertz.append(z2)
                        ratio_hooke.append(pps / h)
                        ratio_hertz.append(pps / z2)
                med = statistics.median
                if hooke:
                    print(f"{n:>8} {threads:>7} {med(ours):>12.3e} {med(hooke):>12.3e} {med(hertz):>12.3e} "
                          f"{med(ratio_hooke):>12.2f} {med(ratio_hertz):>12.2f} {z:>17.2f}", flush=True)
                else:
                    print(f"{n:>8} {threads:>7} {med(ours):>12.3e} {'-':>12} {'-':>12} {'-':>12} {'-':>12} {z:>17.2f}",
                          flush=True)


if __name__ == "__main__":
    main()
