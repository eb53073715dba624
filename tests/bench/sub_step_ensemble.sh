#!/usr/bin/env bash
# Sub-stepping on a random specimen: `demfem run` of one parameter file with
# `elastic frame/sub steps` = 1 and = M, RUNS times each. The runs of one m
# differ only in the frame's Rayleigh stiffness damping, scaled by
# 1 + k·10⁻³ (k = 0 … RUNS−1): far too little to matter by itself (ζ ≈ 3·10⁻⁵
# at 10 Hz), but the chaos of a packing turns it into another specimen
# state, so each m gives an ensemble. Prints, per run and per m (mean,
# standard deviation, range), the consolidated height and width and the
# stress amplitude and damping ratio of the cycles, and the difference of
# the mean stress amplitudes with its standard error. `sub steps` is the m
# of the cycles: where FILE.prm keeps `consolidation sub steps = 1` (the
# default), run k of either m cycles from the same consolidated state, and
# the script prints the paired differences too; `consolidation sub steps =
# auto` runs each m throughout.
#   tests/bench/sub_step_ensemble.sh [DEMFEM] [FILE.prm] [RUNS] [M]
# FILE.prm must set `rayleigh stiffness` and have one amplitude (`set
# amplitude = ...`). Two runs go at a time (one per core).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
demfem=${1:-$root/build/cases/demfem}
prm=${2:?usage: sub_step_ensemble.sh DEMFEM FILE.prm [RUNS] [M]}
runs=${3:-5}
m_default=${4:-4}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export DEMFEM_NO_PLOTS=1
grep -q '^ *set rayleigh stiffness *=' "$prm" ||
  { echo "$prm: no 'set rayleigh stiffness' entry" >&2; exit 2; }
grep -q '^ *subsection elastic frame' "$prm" ||
  { echo "$prm: no 'subsection elastic frame'" >&2; exit 2; }
grep -q '^ *set amplitude *=' "$prm" ||
  { echo "$prm: needs one amplitude ('set amplitude = ...')" >&2; exit 2; }
alpha=$(sed -n 's/^ *set rayleigh stiffness *= *\([^ #]*\).*/\1/p' "$prm" | head -n 1)

one_run() { # m k
  local m=$1 k=$2 file="$work/m$1-$2.prm"
  local a
  a=$(awk -v a="$alpha" -v k="$k" 'BEGIN {printf "%.17g", a * (1 + 1e-3 * k)}')
  # The sub steps entry goes first in its subsection (added if there is none).
  sed -e '/^ *set sub steps *=/d' \
    -e "s/^\( *set rayleigh stiffness *=\).*/\1 $a/" \
    -e "s/^\( *subsection elastic frame\)/\1\n  set sub steps = $m/" "$prm" > "$file"
  "$demfem" run "$file" --output "$work/m$m-$k" > "$work/m$m-$k.log" 2>&1 ||
    { echo "run m = $m, k = $k failed:" >&2; tail -n 3 "$work/m$m-$k.log" >&2; return 1; }
}

for m in 1 "$m_default"; do
  for k in $(seq 0 2 $((runs - 1))); do
    pids=()
    one_run "$m" "$k" & pids+=($!)
    if [ $((k + 1)) -lt "$runs" ]; then one_run "$m" $((k + 1)) & pids+=($!); fi
    for pid in "${pids[@]}"; do wait "$pid"; done
  done
done

/usr/bin/python3 - "$work" "$runs" "$m_default" <<'PY'
import math, re, statistics as st, sys
work, runs, m_default = sys.argv[1], int(sys.argv[2]), sys.argv[3]
def read(m, k):
    text = open(f"{work}/m{m}-{k}.log").read()
    c = re.search(r"consolidated at t = \S+ s, L0 = (\S+) m, h0 = (\S+) m", text)
    r = re.search(r"stress amplitude (\S+) Pa, damping ratio ([0-9.eE+-]+)", text)
    return {"L0": 1e3 * float(c.group(1)), "h0": 1e3 * float(c.group(2)),
            "amplitude": 1e-3 * float(r.group(1)), "D": float(r.group(2))}
data = {m: [read(m, k) for k in range(runs)] for m in ("1", m_default)}
units = {"h0": "mm", "L0": "mm", "amplitude": "kPa", "D": ""}
for m, rows in data.items():
    print(f"m = {m}, {runs} runs:")
    for key in ("h0", "L0", "amplitude", "D"):
        v = [r[key] for r in rows]
        sd = st.stdev(v) if len(v) > 1 else float("nan")
        print(f"  {key:9s} mean {st.mean(v):.6g} {units[key]}, sd {sd:.3g}, "
              f"range {min(v):.6g}-{max(v):.6g}: " + " ".join(f"{x:.6g}" for x in v))
a1 = [r["amplitude"] for r in data["1"]]
am = [r["amplitude"] for r in data[m_default]]
if runs > 1:
    se = math.sqrt(st.variance(a1) / runs + st.variance(am) / runs) / st.mean(a1)
    print(f"stress amplitude, m = {m_default} against m = 1: "
          f"{100 * (st.mean(am) / st.mean(a1) - 1):+.2f} % "
          f"(standard error {100 * se:.2f} %)")
# Runs k of the two m's from the same consolidated state: paired.
if all(data["1"][k][key] == data[m_default][k][key]
       for k in range(runs) for key in ("h0", "L0")):
    d = [100 * (data[m_default][k]["amplitude"] / data["1"][k]["amplitude"] - 1)
         for k in range(runs)]
    dD = [100 * (data[m_default][k]["D"] / data["1"][k]["D"] - 1) for k in range(runs)]
    se = st.stdev(d) / math.sqrt(runs) if runs > 1 else float("nan")
    print(f"paired (the same consolidated state): stress amplitude "
          f"{min(d):+.2f} to {max(d):+.2f} %, mean {st.mean(d):+.2f} % "
          f"(standard error {se:.2f} %); damping ratio {min(dD):+.0f} to {max(dD):+.0f} %")
PY
