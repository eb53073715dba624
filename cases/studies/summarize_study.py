#!/usr/bin/env python3
"""The tables of the study scripts (cases/studies/*.sh) from their ensemble
sweeps' backbone_ensemble.csv and run.json files.

  summarize_study.py rate OUT DIR:FREQUENCY ...
  summarize_study.py size OUT DIR:WxH ...
  summarize_study.py mesh OUT DIR:ELEMENT_LENGTH ...   (DIR: a compare's output)
"""
import csv
import glob
import json
import math
import os
import sys


def ensemble(directory):
    with open(os.path.join(directory, "backbone_ensemble.csv")) as f:
        return list(csv.DictReader(f))


def runs(directory, k):
    """run.json of amplitude k (1-based) of every specimen."""
    pattern = os.path.join(directory, "specimen_*", f"amplitude_{k:02d}", "run.json")
    return [json.load(open(p)) for p in sorted(glob.glob(pattern))]


# Two-sided 95 % Student-t quantiles t(0.975, df), df = 1 … 30; beyond, the
# Cornish–Fisher expansion about the normal quantile (error below 1e-4).
T975 = [12.7062, 4.3027, 3.1824, 2.7764, 2.5706, 2.4469, 2.3646, 2.3060,
        2.2622, 2.2281, 2.2010, 2.1788, 2.1604, 2.1448, 2.1314, 2.1199,
        2.1098, 2.1009, 2.0930, 2.0860, 2.0796, 2.0739, 2.0687, 2.0639,
        2.0595, 2.0555, 2.0518, 2.0484, 2.0452, 2.0423]


def t975(df):
    if df <= len(T975):
        return T975[df - 1]
    z = 1.959963985
    return z + (z**3 + z) / (4 * df) + (5 * z**5 + 16 * z**3 + 3 * z) / (96 * df**2)


def mean_interval(values):
    """Mean and 95 % t-interval of the mean (nan with fewer than 2)."""
    n = len(values)
    mean = sum(values) / n
    if n < 2:
        return mean, math.nan, math.nan
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
    half = t975(n - 1) * sd / math.sqrt(n)
    return mean, mean - half, mean + half


def specimen_backbones(directory):
    """backbone.csv of every specimen, in specimen order."""
    tables = []
    for p in sorted(glob.glob(os.path.join(directory, "specimen_*", "backbone.csv"))):
        with open(p) as f:
            tables.append(list(csv.DictReader(f)))
    return tables


def write(path, header, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    print(f"wrote {path}")


def paired_study(out, items, key, table, unit, directory_of, extra=None):
    """Per setting (items DIR:VALUE) and amplitude the ensemble's means and
    intervals, the largest inertial number, and the paired relative
    difference to the first setting (the same seeds give the same
    consolidated specimens). directory_of(DIR) is the ensemble's folder;
    extra(DIR), if given, one more column (name, value) per setting."""
    paired = ("stress_amplitude", "damping_ratio")
    header = [key, "amplitude", "n_specimens"]
    for q in ("stress_amplitude", "secant_modulus", "damping_ratio"):
        header += [f"{q}_mean", f"{q}_ci_low", f"{q}_ci_high"]
    header += ["inertial_number_max"]
    for q in paired:
        header += [f"{q}_paired_difference_mean", f"{q}_paired_difference_ci_low",
                   f"{q}_paired_difference_ci_high"]
    if extra:
        header.append(extra(items[0].split(":")[0])[0])
    rows = []
    reference = specimen_backbones(directory_of(items[0].split(":")[0]))
    for item in items:
        directory, value = item.split(":")
        path = directory_of(directory)
        specimens = specimen_backbones(path)
        for k, row in enumerate(ensemble(path), 1):
            values = [value, row["amplitude"], row["n_specimens"]]
            for q in ("stress_amplitude", "secant_modulus", "damping_ratio"):
                values += [row[f"{q}_mean"], row[f"{q}_ci_low"], row[f"{q}_ci_high"]]
            inertial = [r.get("inertial_number", math.nan) for r in runs(path, k)]
            values.append(repr(max(inertial)) if inertial else "nan")
            for q in paired:
                if item == items[0] or not specimens or len(specimens) != len(reference):
                    values += ["", "", ""]
                    continue
                d = [float(s[k - 1][q]) / float(r[k - 1][q]) - 1
                     for s, r in zip(specimens, reference)]
                values += [repr(v) for v in mean_interval(d)]
            if extra:
                values.append(extra(directory)[1])
            rows.append(values)
    write(os.path.join(out, table), header, rows)
    print(f"{key:>14} {'s0 (m)':>8} {'K':>3} {'sigma_a (kPa), 95 % CI':>28}"
          f" {'D (%), 95 % CI':>22} {'I max':>9}   paired to {items[0].split(':')[1]}{unit}:"
          f" d sigma_a (%), d D (%)")
    for r in rows:
        line = (f"{r[0]:>14} {float(r[1]):8.2g} {r[2]:>3} "
                f"{float(r[3])/1e3:8.2f} [{float(r[4])/1e3:7.2f}, {float(r[5])/1e3:7.2f}] "
                f"{100*float(r[9]):6.2f} [{100*float(r[10]):6.2f}, {100*float(r[11]):6.2f}] "
                f"{float(r[12]):9.2e}")
        if r[13]:
            line += (f"   {100*float(r[13]):+6.2f} [{100*float(r[14]):+6.2f}, {100*float(r[15]):+6.2f}]"
                     f" {100*float(r[16]):+6.2f} [{100*float(r[17]):+6.2f}, {100*float(r[18]):+6.2f}]")
        if extra:
            line += f"   {header[-1]} {float(r[-1]):.3f}"
        print(line)
    return rows


def rate(out, items):
    """The rate study: the rigid ensemble sweeps OUT/DIR at each frequency."""
    paired_study(out, items, "frequency", "rate_study.csv", " Hz",
                 lambda d: os.path.join(out, d))


def cost_ratio(compare):
    """The elastic runs' cyclic phases over the rigid ones' (run.json
    wall_seconds, summed over specimens and amplitudes) of one compare."""
    seconds = {}
    for boundary in ("rigid", "elastic"):
        pattern = os.path.join(compare, boundary, "specimen_*", "amplitude_*", "run.json")
        seconds[boundary] = sum(json.load(open(p))["wall_seconds"]
                                for p in glob.glob(pattern))
    return seconds["elastic"] / seconds["rigid"] if seconds["rigid"] > 0 else math.nan


def mesh(out, items):
    """The mesh study: the elastic ensembles of the compares OUT/DIR, one
    per element length, paired to the first, and each compare's elastic
    over rigid cost."""
    paired_study(out, items, "element_length", "mesh_study.csv", " m",
                 lambda d: os.path.join(out, d, "elastic"),
                 lambda d: ("elastic_over_rigid_seconds",
                            repr(cost_ratio(os.path.join(out, d)))))


def size(out, items):
    header = ["size", "particles", "amplitude", "n_specimens",
              "stress_amplitude_mean", "stress_amplitude_sd", "stress_amplitude_cv",
              "shear_modulus_mean", "shear_modulus_sd", "shear_modulus_cv"]
    rows = []
    for item in items:
        directory, label = item.split(":")
        path = os.path.join(out, directory)
        particles = runs(path, 1)[0]["particles"]
        for row in ensemble(path):
            values = [label, particles, row["amplitude"], row["n_specimens"]]
            for q in ("stress_amplitude", "shear_modulus"):
                mean, sd = float(row[f"{q}_mean"]), float(row[f"{q}_sd"])
                values += [repr(mean), repr(sd), repr(sd / mean)]
            rows.append(values)
    write(os.path.join(out, "size_study.csv"), header, rows)
    # cv ~ N^b per amplitude index, least squares in log-log.
    lines = []
    n_amplitudes = len(ensemble(os.path.join(out, items[0].split(":")[0])))
    for k in range(n_amplitudes):
        for q, column in (("stress_amplitude", 6), ("shear_modulus", 9)):
            points = [(math.log(float(r[1])), math.log(float(r[column])))
                      for r in rows[k::n_amplitudes] if float(r[column]) > 0]
            if len(points) < 2:
                continue
            mx = sum(p[0] for p in points) / len(points)
            my = sum(p[1] for p in points) / len(points)
            sxx = sum((p[0] - mx) ** 2 for p in points)
            b = sum((p[0] - mx) * (p[1] - my) for p in points) / sxx
            lines.append(f"amplitude {k + 1}, {q}: cv ~ N^{b:.2f} over {len(points)} sizes")
    with open(os.path.join(out, "size_fit.txt"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    for r in rows:
        print(f"{r[0]:>8} N = {r[1]:>5} s0 = {float(r[2]):8.2g} K = {r[3]}: "
              f"sigma_a cv {100*float(r[6]):5.1f} %, G cv {100*float(r[9]):5.1f} %")


if __name__ == "__main__":
    if len(sys.argv) < 4 or sys.argv[1] not in ("rate", "size", "mesh"):
        sys.exit(__doc__)
    {"rate": rate, "size": size, "mesh": mesh}[sys.argv[1]](sys.argv[2], sys.argv[3:])
