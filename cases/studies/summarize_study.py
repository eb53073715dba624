#!/usr/bin/env python3
"""The tables of the study scripts (cases/studies/*.sh) from their ensemble
sweeps' backbone_ensemble.csv and run.json files.

  summarize_study.py rate OUT DIR:FREQUENCY ...
  summarize_study.py size OUT DIR:WxH ...
  summarize_study.py mesh OUT DIR:ELEMENT_LENGTH ...   (DIR: a compare's output)
  summarize_study.py platen OUT DIR:THICKNESS ...      (DIR: a compare's output)
  summarize_study.py window OUT DIR:SETTING ...        (DIR: a compare's output;
                                                        DIR+DIR+...: pooled)
  summarize_study.py platen_model OUT DIR:MODEL ...    (DIR: a compare's output;
                                                        DIR+DIR+...: the specimens
                                                        of several compares pooled)
  summarize_study.py pool OUT DIR ...                  (DIR: a compare's output)

pool: the specimens of several compares of one file with other seeds (e.g.
a resolved comparison run in parts, `seed` = 1, 65, 129, … with
`specimens` = 64 each) as one ensemble: OUT/pooled_comparison.csv has
comparison.csv's paired statistics over all of them by the rules of
`demfem compare` (doc/design.md §2.11), and the specimens a 95 % interval
of ±3 % would need. The fitted parameters' rows pair the specimens whose
two sweeps were both fitted, where at least two are (r_squared is not
pooled). A seed found twice stops it.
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


def t975(df):
    """The two-sided 95 % Student-t quantile t(0.975, df)."""
    return student_t_quantile(0.975, df)


def mean_interval(values):
    """Mean and 95 % t-interval of the mean (nan with fewer than 2)."""
    return mean_interval_sd(values)[:3]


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


def compare_study(out, items, key, table, unit=" m"):
    """The elastic ensembles of the compares OUT/DIR, one per setting,
    paired to the first, and each compare's elastic over rigid cost."""
    paired_study(out, items, key, table, unit,
                 lambda d: os.path.join(out, d, "elastic"),
                 lambda d: ("elastic_over_rigid_seconds",
                            repr(cost_ratio(os.path.join(out, d)))))


def mesh(out, items):
    """The mesh study: one compare per element length of the faces."""
    compare_study(out, items, "element_length", "mesh_study.csv")


def platen(out, items):
    """The platen study: one compare per platen thickness."""
    compare_study(out, items, "platen_thickness", "platen_study.csv")


def platen_model(out, items):
    """The platen-model study: one compare per model of the platens, or
    (DIR+DIR+...:MODEL) the specimens of several compares of each model
    pooled, in the same order for every model."""
    if any("+" in item.split(":")[0] for item in items):
        pooled_pairs(out, items, "platen_model", "platen_model_pooled.csv")
    else:
        compare_study(out, items, "platen_model", "platen_model_study.csv", "")


def window(out, items):
    """The window study: one compare per FE window m and frame damping,
    or (DIR+DIR+...:SETTING) the specimens of several compares of each
    setting pooled, in the same order for every setting."""
    if any("+" in item.split(":")[0] for item in items):
        pooled_pairs(out, items, "window", "window_pooled.csv")
    else:
        compare_study(out, items, "window", "window_study.csv", "")


def pooled_pairs(out, items, key, table):
    """Per setting (items DIR+DIR+...:VALUE, compares' outputs) and amplitude
    the elastic specimens of all its compares: the mean and 95 % interval of
    the stress amplitude and damping ratio, and their paired relative
    differences to the first setting's specimens, specimen by specimen."""
    quantities = ("stress_amplitude", "damping_ratio")
    header = [key, "amplitude", "n_specimens"]
    for q in quantities:
        header += [f"{q}_mean", f"{q}_ci_low", f"{q}_ci_high"]
    for q in quantities:
        header += [f"{q}_paired_difference_mean", f"{q}_paired_difference_ci_low",
                   f"{q}_paired_difference_ci_high"]

    def specimens(item):
        tables = []
        for d in item.split(":")[0].split("+"):
            tables += specimen_backbones(os.path.join(out, d, "elastic"))
        return tables

    reference = specimens(items[0])
    rows = []
    for item in items:
        value = item.split(":")[1]
        tables = specimens(item)
        if len(tables) != len(reference):
            sys.exit(f"{key}: {item} has {len(tables)} specimens, "
                     f"{items[0]} {len(reference)}")
        for k, row in enumerate(tables[0]):
            values = [value, row["amplitude"], str(len(tables))]
            for q in quantities:
                values += [repr(v) for v in mean_interval([float(t[k][q]) for t in tables])]
            for q in quantities:
                if item == items[0]:
                    values += ["", "", ""]
                    continue
                d = [float(t[k][q]) / float(r[k][q]) - 1 for t, r in zip(tables, reference)]
                values += [repr(v) for v in mean_interval(d)]
            rows.append(values)
    write(os.path.join(out, table), header, rows)
    print(f"{key:>14} {'s0 (m)':>8} {'K':>3}   paired to {items[0].split(':')[1]}:"
          f" d sigma_a (%), d D (%), 95 % CI")
    for r in rows:
        if r[9]:
            print(f"{r[0]:>14} {float(r[1]):8.2g} {r[2]:>3}   "
                  f"{100*float(r[9]):+6.2f} [{100*float(r[10]):+6.2f}, {100*float(r[11]):+6.2f}] "
                  f"{100*float(r[12]):+6.2f} [{100*float(r[13]):+6.2f}, {100*float(r[14]):+6.2f}]")
    return rows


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


def compare_specimens(directory):
    """The specimen folders of one boundary of a compare: specimen_NN, or
    the boundary's folder itself for a compare of one specimen."""
    folders = sorted(glob.glob(os.path.join(directory, "specimen_*")))
    return folders if folders else [directory]


def specimen_seed(folder):
    """The seed of a specimen folder (its amplitude_01/parameters.prm)."""
    path = os.path.join(folder, "amplitude_01", "parameters.prm")
    try:
        with open(path) as f:
            found = [line.split("=")[1].strip() for line in f
                     if line.strip().startswith("set seed ")]
    except OSError:
        found = []
    if not found:
        sys.exit(f"summarize_study.py pool: no seed in {path}")
    return int(found[0])


def regularized_beta(a, b, x):
    """I_x(a, b) by its continued fraction (modified Lentz), to round-off."""
    if x <= 0:
        return 0.0
    if x >= 1:
        return 1.0
    if x > (a + 1) / (a + b + 2):
        return 1.0 - regularized_beta(b, a, 1.0 - x)
    front = math.exp(math.lgamma(a + b) - math.lgamma(a) - math.lgamma(b)
                     + a * math.log(x) + b * math.log1p(-x)) / a
    tiny = 1e-300
    c, d = 1.0, 1.0 - (a + b) * x / (a + 1)
    d = 1.0 / (d if abs(d) > tiny else tiny)
    h = d
    for m in range(1, 1000):
        for numerator in (m * (b - m) * x / ((a + 2 * m - 1) * (a + 2 * m)),
                          -(a + m) * (a + b + m) * x / ((a + 2 * m) * (a + 2 * m + 1))):
            d = 1.0 + numerator * d
            d = 1.0 / (d if abs(d) > tiny else tiny)
            c = 1.0 + numerator / c
            c = c if abs(c) > tiny else tiny
            h *= c * d
        if abs(c * d - 1.0) < 1e-16:
            break
    return front * h


def student_t_quantile(p, df):
    """The Student-t quantile t(p, df), p in (1/2, 1), by bisection of the
    CDF 1 − I_{df/(df+t²)}(df/2, 1/2)/2 until no double lies between the
    ends (as ensemble_statistics.cc does)."""
    def cdf(t):
        return 1.0 - 0.5 * regularized_beta(0.5 * df, 0.5, df / (df + t * t))
    low, high = 0.0, 1.0
    while cdf(high) < p:
        low, high = high, 2.0 * high
    while True:
        middle = low + 0.5 * (high - low)
        if middle <= low or middle >= high:
            return middle
        if cdf(middle) < p:
            low = middle
        else:
            high = middle


def mean_interval_sd(values):
    """Mean, 95 % t-interval of the mean and sd (nan with fewer than 2)."""
    n = len(values)
    mean = sum(values) / n
    if n < 2:
        return mean, math.nan, math.nan, math.nan
    sd = math.sqrt(sum((v - mean) ** 2 for v in values) / (n - 1))
    half = student_t_quantile(0.975, n - 1) * sd / math.sqrt(n)
    return mean, mean - half, mean + half, sd


def specimens_needed(sd, half_width):
    """The smallest n whose 95 % t-interval of the mean is within
    ±half_width for this sd (0 without a finite sd)."""
    if not math.isfinite(sd) or not half_width > 0:
        return 0
    n = max(2, int((1.959963984540054 * sd / half_width) ** 2))
    while n < 1000000 and student_t_quantile(0.975, n - 1) * sd / math.sqrt(n) > half_width:
        n += 1
    return n


def pool(out, directories):
    """comparison.csv's paired statistics over the specimens of several
    compares (their rigid/ and elastic/ folders)."""
    rigid, elastic, fits, seen = [], [], [], {}
    for d in directories:
        folders = {b: compare_specimens(os.path.join(d, b)) for b in ("rigid", "elastic")}
        if len(folders["rigid"]) != len(folders["elastic"]) or not all(
                os.path.isfile(os.path.join(f, "backbone.csv"))
                for b in folders for f in folders[b]):
            sys.exit(f"summarize_study.py pool: {d} is not the output of a finished "
                     "compare (rigid/ and elastic/ with a backbone.csv per specimen)")
        for r_folder, e_folder in zip(folders["rigid"], folders["elastic"]):
            seed = specimen_seed(r_folder)
            if seed in seen:
                sys.exit(f"summarize_study.py pool: seed {seed} is in {seen[seed]} "
                         f"and in {d}; each specimen may enter once")
            seen[seed] = d
            tables = []
            for folder in (r_folder, e_folder):
                with open(os.path.join(folder, "backbone.csv")) as f:
                    tables.append(list(csv.DictReader(f)))
            rigid.append(tables[0])
            elastic.append(tables[1])
            models = [os.path.join(f, "model.json") for f in (r_folder, e_folder)]
            if all(os.path.isfile(m) for m in models):
                fits.append(tuple(json.load(open(m)) for m in models))
    amplitudes = [row["amplitude"] for row in rigid[0]]
    if any([row["amplitude"] for row in t] != amplitudes for t in rigid + elastic):
        sys.exit("summarize_study.py pool: the compares have other amplitudes")
    header = ["quantity", "amplitude", "n_specimens", "relative_difference",
              "relative_difference_ci_low", "relative_difference_ci_high",
              "resolved", "specimens_for_3_percent"]
    rows = []

    def row(quantity, amplitude, pairs):
        # (elastic − rigid)/|rigid| per specimen, pairs with rigid 0 left
        # out, as paired_relative_differences() does.
        differences = [(e - r) / abs(r) for r, e in pairs if r != 0]
        if not differences:
            return
        mean, low, high, sd = mean_interval_sd(differences)
        resolved = "true" if low > 0 or high < 0 else "false"
        rows.append([quantity, amplitude, len(differences), repr(mean), repr(low),
                     repr(high), resolved, specimens_needed(sd, 0.03)])

    def amplitude_rows(quantities):
        for k, amplitude in enumerate(amplitudes):
            for q in quantities:
                row(q, amplitude, [(float(r[k][q]), float(e[k][q]))
                                   for r, e in zip(rigid, elastic)])

    amplitude_rows(("strain_amplitude", "stress_amplitude", "secant_modulus",
                    "damping_ratio"))
    # The fits of every specimen whose two sweeps could be fitted.
    keys = ("E_max", "sigma_ult", "G_max", "gamma_r", "D_max")
    pairs = [(r, e) for r, e in fits
             if all(isinstance(m.get(k), float) and math.isfinite(m[k])
                    for m in (r, e) for k in keys)]
    if len(pairs) > 1:
        for k in keys:
            row(k, "", [(r[k], e[k]) for r, e in pairs])
    amplitude_rows(("volumetric_strain_amplitude", "volumetric_strain_drift",
                    "lateral_strain_amplitude", "lateral_strain_drift",
                    "grain_stress_amplitude"))
    write(os.path.join(out, "pooled_comparison.csv"), header, rows)
    print(f"pooled {len(rigid)} specimens of {len(directories)} compares:")
    for r in rows:
        a = f"{float(r[1]):.2g}" if r[1] else "fit"
        print(f"  {r[0]:28s} {a:>8} {100*float(r[3]):+7.2f} % "
              f"[{100*float(r[4]):+7.2f}, {100*float(r[5]):+7.2f}] "
              f"{'resolved' if r[6] == 'true' else 'not resolved':13s} "
              f"n = {r[2]}, for +-3 %: {r[7]}")
    return rows


if __name__ == "__main__":
    if len(sys.argv) < 4 or sys.argv[1] not in ("rate", "size", "mesh", "platen", "platen_model", "window", "pool"):
        sys.exit(__doc__)
    if sys.argv[1] == "pool":
        os.makedirs(sys.argv[2], exist_ok=True)
    {"rate": rate, "size": size, "mesh": mesh, "platen": platen,
     "platen_model": platen_model, "window": window, "pool": pool}[sys.argv[1]](
        sys.argv[2], sys.argv[3:])
