"""Shared input checking and drawing for the demfem plot scripts.

The scripts import numpy and matplotlib from here, so that a missing one is
a clear message, not a traceback; they run with an interpreter that has both
(Debian: /usr/bin/python3 with python3-numpy and python3-matplotlib). Every
reader fails with a message naming the file (and line), and the script exits
with status 1, on missing or malformed input.

Conventions (doc/design.md §2.6): compression positive, single amplitudes, the
Hardin–Drnevich model of model.json:
  sigma_d = eps/(1/E_max + eps/sigma_ult),
  G/G_max = 1/(1 + gamma/gamma_r),  D = D_max (1 - G/G_max).
"""

import csv
import json
import math
import os
import sys

try:
    import numpy as np
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection, PatchCollection
    from matplotlib.patches import Circle, Ellipse, Patch, Polygon
except ImportError as error:
    sys.exit(
        f"{os.path.basename(sys.argv[0])}: error: {error} for {sys.executable}; "
        "run the plot scripts with an interpreter that has numpy and "
        "matplotlib (Debian: /usr/bin/python3, packages python3-numpy and "
        "python3-matplotlib)"
    )


__all__ = [
    # numpy and matplotlib, re-exported for the scripts
    "Circle",
    "Ellipse",
    "LineCollection",
    "Patch",
    "PatchCollection",
    "Polygon",
    "np",
    "plt",
    # input
    "BACKBONE_COLUMNS",
    "MODEL_KEYS",
    "InputError",
    "fail",
    "ENSEMBLE_QUANTITIES",
    "ensemble_note",
    "read_backbone",
    "read_comparison",
    "read_csv",
    "read_ensemble",
    "read_json",
    "read_model",
    "read_sweep",
    "read_sweep_ensemble",
    "run",
    # output
    "draw_backbone",
    "draw_damping",
    "draw_modulus_reduction",
    "draw_volumetric_strain",
    "output_directory",
    "save",
    "shear_strain_range",
]


class InputError(Exception):
    """Missing or malformed input; main() turns it into an exit status."""


def fail(message):
    """Prints `message` as an error of the running script and exits with 1."""
    print(f"{os.path.basename(sys.argv[0])}: error: {message}", file=sys.stderr)
    sys.exit(1)


def run(main):
    """Calls main(), turning InputError and OSError into a clear exit."""
    try:
        main()
    except InputError as error:
        fail(str(error))
    except OSError as error:
        fail(f"{error.filename or ''}: {error.strerror or error}")


def read_csv(path, numeric, text=(), optional=(), allow_empty=()):
    """Reads the columns `numeric` (as float arrays) and `text` (as lists of
    str) of a CSV file with a header line. Columns in `optional` may be
    absent (then they are missing from the result); fields of the columns in
    `allow_empty` may be empty (NaN). Blank lines are skipped."""
    if not os.path.isfile(path):
        raise InputError(f"'{path}' does not exist")
    with open(path, newline="") as stream:
        reader = csv.reader(stream)
        try:
            header = [name.strip() for name in next(reader)]
        except StopIteration:
            raise InputError(f"'{path}' is empty (no header line)") from None
        except csv.Error as error:
            raise InputError(f"'{path}':1: {error}") from None
        index = {name: j for j, name in enumerate(header)}
        wanted = list(numeric) + list(text)
        missing = [c for c in wanted if c not in index and c not in optional]
        if missing:
            raise InputError(
                f"'{path}': missing column(s) {', '.join(missing)} "
                f"(header: {','.join(header)})"
            )
        values = {c: [] for c in wanted if c in index}
        try:
            for row in reader:
                line = reader.line_num
                if not any(field.strip() for field in row):
                    continue
                if len(row) != len(header):
                    raise InputError(
                        f"'{path}':{line}: {len(row)} fields, but the header "
                        f"has {len(header)}"
                    )
                for column in values:
                    field = row[index[column]].strip()
                    if column in text:
                        values[column].append(field)
                    elif field == "" and column in allow_empty:
                        values[column].append(math.nan)
                    else:
                        try:
                            values[column].append(float(field))
                        except ValueError:
                            raise InputError(
                                f"'{path}':{line}: column '{column}': "
                                f"'{field}' is not a number"
                            ) from None
        except csv.Error as error:
            raise InputError(f"'{path}':{reader.line_num}: {error}") from None
    return {
        c: (v if c in text else np.asarray(v, dtype=float)) for c, v in values.items()
    }


def read_json(path):
    """Reads a JSON object."""
    if not os.path.isfile(path):
        raise InputError(f"'{path}' does not exist")
    with open(path) as stream:
        try:
            data = json.load(stream)
        except json.JSONDecodeError as error:
            raise InputError(f"'{path}': not valid JSON ({error})") from None
    if not isinstance(data, dict):
        raise InputError(f"'{path}': expected a JSON object")
    return data


MODEL_KEYS = ("E_max", "sigma_ult", "G_max", "gamma_r", "D_max", "r_squared")
BACKBONE_COLUMNS = (
    "amplitude",
    "strain_amplitude",
    "stress_amplitude",
    "shear_strain_amplitude",
    "shear_stress_amplitude",
    "secant_modulus",
    "damping_ratio",
)


def read_model(path):
    """model.json of a sweep: the Hardin–Drnevich parameters, checked."""
    model = read_json(path)
    if model.get("model") != "hardin-drnevich":
        raise InputError(
            f"'{path}': \"model\" is {model.get('model')!r}, expected "
            "\"hardin-drnevich\""
        )
    for key in MODEL_KEYS:
        value = model.get(key)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise InputError(f"'{path}': \"{key}\" missing or not a number")
        if not math.isfinite(value):
            raise InputError(f"'{path}': \"{key}\" is not finite")
    for key in ("E_max", "sigma_ult", "G_max", "gamma_r"):
        if model[key] <= 0:
            raise InputError(f"'{path}': \"{key}\" = {model[key]} is not positive")
    if not isinstance(model.get("valid", True), bool):
        raise InputError(f"'{path}': \"valid\" is not true or false")
    return model


def valid_fit(model):
    """Whether model.json holds a fit to draw (its "valid"; files written
    before the key existed count as valid)."""
    return model.get("valid", True)


def note_invalid_fit(ax, model, prefix):
    """An empty legend entry saying why no fitted curve is drawn."""
    ax.plot([], [], " ", label=f"{prefix}no valid fit (model.json): see its \"reason\"")


def read_backbone(path):
    """backbone.csv of a sweep; the amplitudes must be positive."""
    data = read_csv(path, BACKBONE_COLUMNS)
    if len(data["amplitude"]) == 0:
        raise InputError(f"'{path}' has no backbone point")
    for column in BACKBONE_COLUMNS[:5]:
        if not np.all(np.isfinite(data[column]) & (data[column] > 0)):
            raise InputError(f"'{path}': column '{column}' has non-positive values")
    return data


def read_sweep(directory):
    """(backbone, model) of a sweep directory."""
    if not os.path.isdir(directory):
        raise InputError(f"'{directory}' is not a directory")
    return (
        read_backbone(os.path.join(directory, "backbone.csv")),
        read_model(os.path.join(directory, "model.json")),
    )


# The quantities of backbone_ensemble.csv the plots draw with their
# intervals; volumetric_strain_amplitude only where the file has it.
ENSEMBLE_QUANTITIES = (
    "strain_amplitude",
    "stress_amplitude",
    "shear_strain_amplitude",
    "shear_modulus",
    "damping_ratio",
)
OPTIONAL_ENSEMBLE_QUANTITIES = ("volumetric_strain_amplitude",)


class Ensemble:
    """backbone_ensemble.csv of a sweep of K > 1 specimens: per quantity the
    mean and the 95 % interval of the mean (Student's t, K − 1 degrees of
    freedom), one entry per amplitude. `has(q)` tells whether the file has
    quantity q; `mean(q)`, `low(q)`, `high(q)` are arrays; `n_specimens` is
    K (an int)."""

    def __init__(self, path, data, quantities, n_specimens):
        self.path = path
        self.amplitude = data["amplitude"]
        self.quantities = quantities
        self.n_specimens = n_specimens
        self._data = data

    def has(self, quantity):
        return quantity in self.quantities

    def mean(self, quantity):
        return self._data[f"{quantity}_mean"]

    def low(self, quantity):
        return self._data[f"{quantity}_ci_low"]

    def high(self, quantity):
        return self._data[f"{quantity}_ci_high"]

    def errors(self, quantity, scale=1.0):
        """(2, n) array of the distances from the mean down to ci_low and
        up to ci_high, times `scale`, for matplotlib's errorbar (NaN where
        the file has no interval: no bar is drawn there)."""
        mean = self.mean(quantity)
        return scale * np.vstack((mean - self.low(quantity), self.high(quantity) - mean))


def read_ensemble(path):
    """backbone_ensemble.csv (doc/outputs.md): the mean and ci_low/ci_high of
    ENSEMBLE_QUANTITIES, and of OPTIONAL_ENSEMBLE_QUANTITIES where present;
    every row's interval must contain its mean."""
    columns = ["amplitude", "n_specimens"]
    optional = []
    for quantity in ENSEMBLE_QUANTITIES + OPTIONAL_ENSEMBLE_QUANTITIES:
        names = [f"{quantity}_{s}" for s in ("mean", "ci_low", "ci_high")]
        columns += names
        if quantity in OPTIONAL_ENSEMBLE_QUANTITIES:
            optional += names
    interval = [c for c in columns if c.endswith(("_ci_low", "_ci_high"))]
    data = read_csv(path, columns, optional=optional, allow_empty=interval)
    if len(data["amplitude"]) == 0:
        raise InputError(f"'{path}' has no row")
    quantities = [
        q
        for q in ENSEMBLE_QUANTITIES + OPTIONAL_ENSEMBLE_QUANTITIES
        if all(f"{q}_{s}" in data for s in ("mean", "ci_low", "ci_high"))
    ]
    for quantity in quantities:
        mean = data[f"{quantity}_mean"]
        low, high = data[f"{quantity}_ci_low"], data[f"{quantity}_ci_high"]
        known = np.isfinite(low) & np.isfinite(high)
        if not np.all(np.isfinite(mean)):
            raise InputError(f"'{path}': column '{quantity}_mean' is not finite")
        if np.any(known & ((low > mean) | (high < mean))):
            raise InputError(
                f"'{path}': the interval {quantity}_ci_low .. {quantity}_ci_high "
                "does not contain the mean"
            )
    counts = data["n_specimens"]
    if (
        not np.all(counts == counts[0])
        or not math.isfinite(counts[0])
        or counts[0] < 2
        or counts[0] != int(counts[0])
    ):
        raise InputError(
            f"'{path}': column 'n_specimens' is not one whole number of at least 2"
        )
    return Ensemble(path, data, quantities, int(counts[0]))


def read_sweep_ensemble(directory, backbone):
    """backbone_ensemble.csv of a sweep directory (K > 1 specimens), or None
    when the sweep has none (one specimen). Its amplitudes must be those of
    `backbone` (the sweep's backbone.csv)."""
    path = os.path.join(directory, "backbone_ensemble.csv")
    if not os.path.exists(path):
        return None
    ensemble = read_ensemble(path)
    if len(ensemble.amplitude) != len(backbone["amplitude"]) or not np.allclose(
        ensemble.amplitude, backbone["amplitude"], rtol=1e-9, atol=0
    ):
        raise InputError(
            f"'{path}': its amplitudes are not those of "
            f"'{os.path.join(directory, 'backbone.csv')}'"
        )
    return ensemble


def ensemble_note(ensemble):
    """The legend's words for an ensemble's points."""
    return f"mean of {ensemble.n_specimens} specimens, 95 % CI"


def read_comparison(path):
    """comparison.csv of a compare: {quantity: (amplitudes, resolved)} for
    the per-amplitude rows, resolved a bool array, when the file has the
    columns of an ensemble and at least two specimens; None otherwise (no
    file, a file without `resolved`, or one specimen, which cannot
    resolve a difference)."""
    if not os.path.exists(path):
        return None
    data = read_csv(
        path,
        ("amplitude", "n_specimens"),
        text=("quantity", "resolved"),
        optional=("n_specimens", "resolved"),
        allow_empty=("amplitude", "n_specimens"),
    )
    if "resolved" not in data or "n_specimens" not in data:
        return None
    rows = {}
    for j, quantity in enumerate(data["quantity"]):
        amplitude = data["amplitude"][j]
        if not math.isfinite(amplitude):
            continue  # a fitted parameter
        if data["resolved"][j] not in ("true", "false"):
            raise InputError(
                f"'{path}': 'resolved' is '{data['resolved'][j]}' (allowed: true, false)"
            )
        if not data["n_specimens"][j] >= 2:
            return None
        amplitudes, resolved = rows.setdefault(quantity, ([], []))
        amplitudes.append(amplitude)
        resolved.append(data["resolved"][j] == "true")
    return {q: (np.asarray(a), np.asarray(r, dtype=bool)) for q, (a, r) in rows.items()}


def output_directory(directory):
    """Creates the output directory (and parents)."""
    try:
        os.makedirs(directory, exist_ok=True)
    except OSError as error:
        raise InputError(
            f"cannot create output directory '{directory}': {error.strerror}"
        ) from None
    return directory


def save(figure, path, dpi=150):
    """Writes the figure to `path` (through `<path>.part`, renamed when
    complete) and closes it."""
    temporary = path + ".part"
    try:
        parent = os.path.dirname(path)
        if parent:
            os.makedirs(parent, exist_ok=True)
        figure.savefig(temporary, dpi=dpi, format="png")
        os.replace(temporary, path)
    except OSError as error:
        if os.path.exists(temporary):
            os.remove(temporary)
        raise InputError(f"cannot write '{path}': {error.strerror or error}") from None
    finally:
        plt.close(figure)
    print(f"wrote {path}")


def shear_strain_range(gamma):
    """A log-spaced γ range a decade beyond the measured one."""
    low, high = np.min(gamma), np.max(gamma)
    return np.logspace(math.log10(low) - 1, math.log10(high) + 1, 200)


def include_error_bars(ax):
    """Adds the error bars' ends to the data limits: ax.relim() recomputes
    them from the lines alone and would cut the bars (LineCollections) off.
    On a log axis the bars' non-positive ends are left out."""
    for collection in ax.collections:
        if not isinstance(collection, LineCollection):
            continue
        segments = [s for s in collection.get_segments() if len(s)]
        if not segments:
            continue
        points = np.concatenate(segments)
        points = points[np.all(np.isfinite(points), axis=1)]
        if ax.get_xscale() == "log":
            points = points[points[:, 0] > 0]
        if ax.get_yscale() == "log":
            points = points[points[:, 1] > 0]
        if len(points):
            ax.update_datalim(points)


def floor_at_zero(ax, x=True):
    """Axes from 0 up to everything drawn on them so far (error bars
    included). ax.set_ylim alone would also freeze the top at the first
    data set's, and a second set drawn on the same axes (a comparison)
    would be cut off. A bar reaching below 0 is cut at the axis."""
    ax.autoscale(enable=True)
    ax.relim()
    include_error_bars(ax)
    ax.autoscale_view()
    if x:
        ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)


def draw_points(ax, x, y, colour, label, xerr=None, yerr=None, resolved=None):
    """The measured points: plain markers, or with xerr/yerr ((2, n) arrays
    of the distances to the interval's ends) markers with error bars. With
    `resolved` (a bool per point) the points whose difference between the
    boundaries is not resolved are drawn hollow."""
    if xerr is None and yerr is None:
        ax.plot(x, y, "o", color=colour, label=label)
    else:
        ax.errorbar(
            x,
            y,
            xerr=xerr,
            yerr=yerr,
            fmt="o",
            color=colour,
            ecolor=colour,
            elinewidth=1.0,
            capsize=3,
            label=label,
        )
    if resolved is not None:
        hollow = ~np.asarray(resolved, dtype=bool)
        if np.any(hollow):
            ax.plot(
                np.asarray(x)[hollow],
                np.asarray(y)[hollow],
                "o",
                color=colour,
                markerfacecolor="white",
                zorder=3,  # above the markers of errorbar
            )


def note_resolved(ax):
    """Legend entries saying what filled and hollow markers mean."""
    ax.plot([], [], "o", color="0.3", label="filled: difference resolved")
    ax.plot(
        [],
        [],
        "o",
        color="0.3",
        markerfacecolor="white",
        label="hollow: not resolved (95 % CI of the paired difference contains 0)",
    )


def points_label(prefix, what, ensemble):
    if ensemble is None:
        return f"{prefix}{what}"
    return f"{prefix}{what} ({ensemble_note(ensemble)})"


def draw_backbone(
    ax, backbone, model, colour="C0", label=None, ensemble=None, resolved=None
):
    """Loop tips (ε_a, σ_a) and the fitted hyperbola, strain in %, stress in
    kPa. With an Ensemble, the mean loop tips with the 95 % intervals of
    the mean of ε_a (horizontal) and σ_a (vertical)."""
    strain = backbone["strain_amplitude"]
    eps = np.linspace(0, 1.15 * np.max(strain), 200)
    fitted = eps / (1 / model["E_max"] + eps / model["sigma_ult"])
    prefix = f"{label}: " if label else ""
    if ensemble is None:
        draw_points(
            ax,
            100 * strain,
            backbone["stress_amplitude"] / 1e3,
            colour,
            f"{prefix}loop tips",
            resolved=resolved,
        )
    else:
        draw_points(
            ax,
            100 * ensemble.mean("strain_amplitude"),
            ensemble.mean("stress_amplitude") / 1e3,
            colour,
            points_label(prefix, "loop tips", ensemble),
            xerr=ensemble.errors("strain_amplitude", 100),
            yerr=ensemble.errors("stress_amplitude", 1e-3),
            resolved=resolved,
        )
    if not valid_fit(model):
        note_invalid_fit(ax, model, prefix)
    else:
        ax.plot(
            100 * eps,
            fitted / 1e3,
            "-",
            color=colour,
            label=(
                f"{prefix}fit: $E_{{max}}$ = {model['E_max'] / 1e6:.4g} MPa, "
                f"$\\sigma_{{ult}}$ = {model['sigma_ult'] / 1e3:.4g} kPa, "
                f"$R^2$ = {model['r_squared']:.4f}"
            ),
        )
    ax.set_xlabel("axial strain amplitude $\\varepsilon_a$ (%)")
    ax.set_ylabel("deviator stress amplitude $\\sigma_a$ (kPa)")
    floor_at_zero(ax)
    ax.grid(True, alpha=0.3)


def draw_modulus_reduction(
    ax, backbone, model, colour="C0", label=None, ensemble=None, resolved=None
):
    """G/G_max against γ (log axis, %): measured τ_a/γ_a over G_max and the
    model 1/(1 + γ/γ_r). With an Ensemble, the mean over the specimens of
    their τ_a/γ_a (backbone_ensemble.csv's shear_modulus) over G_max with
    its 95 % interval, and the interval of the mean γ_a."""
    gamma = backbone["shear_strain_amplitude"]
    curve = shear_strain_range(gamma)
    prefix = f"{label}: " if label else ""
    ax.set_xscale("log")
    if ensemble is None:
        ratio = backbone["shear_stress_amplitude"] / gamma / model["G_max"]
        draw_points(ax, 100 * gamma, ratio, colour, f"{prefix}loops", resolved=resolved)
    else:
        draw_points(
            ax,
            100 * ensemble.mean("shear_strain_amplitude"),
            ensemble.mean("shear_modulus") / model["G_max"],
            colour,
            points_label(prefix, "loops", ensemble),
            xerr=ensemble.errors("shear_strain_amplitude", 100),
            yerr=ensemble.errors("shear_modulus", 1 / model["G_max"]),
            resolved=resolved,
        )
    if not valid_fit(model):
        note_invalid_fit(ax, model, prefix)
    else:
        ax.semilogx(
            100 * curve,
            1 / (1 + curve / model["gamma_r"]),
            "-",
            color=colour,
            label=(
                f"{prefix}model: $G_{{max}}$ = {model['G_max'] / 1e6:.4g} MPa, "
                f"$\\gamma_r$ = {100 * model['gamma_r']:.3g} %"
            ),
        )
    ax.set_xlabel("shear strain amplitude $\\gamma_a$ (%)")
    ax.set_ylabel("$G/G_{max}$")
    # Small-strain loops can lie above the fitted G_max: keep them in view.
    floor_at_zero(ax, x=False)
    ax.set_ylim(top=max(1.05, ax.get_ylim()[1]))
    ax.grid(True, which="both", alpha=0.3)


def draw_damping(
    ax, backbone, model, colour="C0", label=None, ensemble=None, resolved=None
):
    """D against γ (log axis, %): loop damping ratios and
    D_max (1 − G/G_max). With an Ensemble, the mean D and γ_a with their
    95 % intervals."""
    gamma = backbone["shear_strain_amplitude"]
    curve = shear_strain_range(gamma)
    ratio = 1 / (1 + curve / model["gamma_r"])
    prefix = f"{label}: " if label else ""
    ax.set_xscale("log")
    if ensemble is None:
        draw_points(
            ax,
            100 * gamma,
            100 * backbone["damping_ratio"],
            colour,
            f"{prefix}loops",
            resolved=resolved,
        )
    else:
        draw_points(
            ax,
            100 * ensemble.mean("shear_strain_amplitude"),
            100 * ensemble.mean("damping_ratio"),
            colour,
            points_label(prefix, "loops", ensemble),
            xerr=ensemble.errors("shear_strain_amplitude", 100),
            yerr=ensemble.errors("damping_ratio", 100),
            resolved=resolved,
        )
    if not valid_fit(model):
        note_invalid_fit(ax, model, prefix)
    else:
        ax.semilogx(
            100 * curve,
            100 * model["D_max"] * (1 - ratio),
            "-",
            color=colour,
            label=f"{prefix}model: $D_{{max}}$ = {100 * model['D_max']:.3g} %",
        )
    ax.set_xlabel("shear strain amplitude $\\gamma_a$ (%)")
    ax.set_ylabel("damping ratio $D$ (%)")
    floor_at_zero(ax, x=False)
    ax.grid(True, which="both", alpha=0.3)


def draw_volumetric_strain(ax, ensemble, colour="C0", label=None):
    """The volumetric strain amplitude against the axial strain amplitude
    (log axis, both in %), the means of an Ensemble with their 95 %
    intervals; needs the file's volumetric_strain_amplitude columns."""
    prefix = f"{label}: " if label else ""
    ax.set_xscale("log")
    draw_points(
        ax,
        100 * ensemble.mean("strain_amplitude"),
        100 * ensemble.mean("volumetric_strain_amplitude"),
        colour,
        points_label(prefix, "loops", ensemble),
        xerr=ensemble.errors("strain_amplitude", 100),
        yerr=ensemble.errors("volumetric_strain_amplitude", 100),
    )
    ax.set_xlabel("axial strain amplitude $\\varepsilon_a$ (%)")
    ax.set_ylabel("volumetric strain amplitude $\\varepsilon_v$ (%)")
    ax.autoscale(enable=True)
    ax.relim()
    include_error_bars(ax)
    ax.autoscale_view()
    ax.grid(True, which="both", alpha=0.3)
