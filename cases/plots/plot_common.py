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
    "read_backbone",
    "read_csv",
    "read_json",
    "read_model",
    "read_sweep",
    "run",
    # output
    "draw_backbone",
    "draw_damping",
    "draw_modulus_reduction",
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


def floor_at_zero(ax, x=True):
    """Axes from 0 up to everything drawn on them so far. ax.set_ylim alone
    would also freeze the top at the first data set's, and a second set
    drawn on the same axes (a comparison) would be cut off."""
    ax.autoscale(enable=True)
    ax.relim()
    ax.autoscale_view()
    if x:
        ax.set_xlim(left=0)
    ax.set_ylim(bottom=0)


def draw_backbone(ax, backbone, model, colour="C0", label=None):
    """Loop tips (ε_a, σ_a) and the fitted hyperbola, strain in %, stress in
    kPa."""
    strain = backbone["strain_amplitude"]
    eps = np.linspace(0, 1.15 * np.max(strain), 200)
    fitted = eps / (1 / model["E_max"] + eps / model["sigma_ult"])
    prefix = f"{label}: " if label else ""
    ax.plot(
        100 * strain,
        backbone["stress_amplitude"] / 1e3,
        "o",
        color=colour,
        label=f"{prefix}loop tips",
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


def draw_modulus_reduction(ax, backbone, model, colour="C0", label=None):
    """G/G_max against γ (log axis, %): measured τ_a/γ_a over G_max and the
    model 1/(1 + γ/γ_r)."""
    gamma = backbone["shear_strain_amplitude"]
    ratio = backbone["shear_stress_amplitude"] / gamma / model["G_max"]
    curve = shear_strain_range(gamma)
    prefix = f"{label}: " if label else ""
    ax.semilogx(100 * gamma, ratio, "o", color=colour, label=f"{prefix}loops")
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


def draw_damping(ax, backbone, model, colour="C0", label=None):
    """D against γ (log axis, %): loop damping ratios and
    D_max (1 − G/G_max)."""
    gamma = backbone["shear_strain_amplitude"]
    curve = shear_strain_range(gamma)
    ratio = 1 / (1 + curve / model["gamma_r"])
    prefix = f"{label}: " if label else ""
    ax.semilogx(
        100 * gamma,
        100 * backbone["damping_ratio"],
        "o",
        color=colour,
        label=f"{prefix}loops",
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
