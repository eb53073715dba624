# Shared by the study scripts: a parameter file from a base file with
# entries replaced (or added to their subsection), and one ensemble sweep.
# Sourced, not run.

# set_entry FILE SUBSECTION ENTRY VALUE: replaces `set ENTRY = …` in FILE
# (the first one of its subsection), or adds it to a new subsection.
set_entry() {
  local file=$1 subsection=$2 entry=$3 value=$4
  /usr/bin/python3 - "$file" "$subsection" "$entry" "$value" <<'PY'
import re, sys
path, subsection, entry, value = sys.argv[1:]
lines = open(path).read().split("\n")
inside, done = False, False
for k, line in enumerate(lines):
    s = line.strip()
    if s.lower() == f"subsection {subsection}".lower():
        inside = True
    elif s == "end":
        if inside and not done:
            lines.insert(k, f"  set {entry} = {value}")
            done = True
        inside = False
    elif inside and not done and re.match(rf"set\s+{re.escape(entry)}\s*=", s):
        lines[k] = f"  set {entry} = {value}"
        done = True
if not done:
    lines += [f"subsection {subsection}", f"  set {entry} = {value}", "end"]
open(path, "w").write("\n".join(lines))
PY
}

# require_specimens SCRIPT K: stops the study before anything runs unless
# K is an integer of at least 2 (the intervals over specimens need two).
require_specimens() {
  [[ $2 =~ ^[0-9]+$ && $2 -ge 2 ]] ||
    { echo "$1: SPECIMENS = $2; the intervals over specimens need an integer of at least 2" >&2; exit 2; }
}

# coupled_file FILE SPECIMENS: FILE, the default coupled case
# (cases/coupled-backbone.prm under $root) with K specimens and no
# snapshots, the base of the coupled studies.
coupled_file() {
  cp "$root/cases/coupled-backbone.prm" "$1"
  set_entry "$1" specimen specimens "$2"
  set_entry "$1" output "snapshot specimens" 0
}

# run_sweep DEMFEM FILE OUT: one `demfem sweep`, its log in OUT.log; stops
# the study with the log if it fails.
run_sweep() {
  local demfem=$1 prm=$2 out=$3
  local start=$(date +%s)
  DEMFEM_NO_PLOTS=1 "$demfem" sweep "$prm" --output "$out" > "$out.log" 2>&1 ||
    { tail -20 "$out.log"; echo "study: demfem sweep $prm failed (log $out.log)" >&2; exit 1; }
  echo "study: $out in $(( $(date +%s) - start )) s"
}

# run_compare DEMFEM FILE OUT: one `demfem compare`, on DEMFEM_RANKS MPI
# ranks (default 2; 1 runs without mpirun), its log in OUT.log; stops the
# study with the log if it fails.
run_compare() {
  local demfem=$1 prm=$2 out=$3 ranks=${DEMFEM_RANKS:-2}
  local start=$(date +%s) launch=("$demfem")
  if [[ $ranks -gt 1 ]] && command -v mpirun > /dev/null; then
    launch=(mpirun --allow-run-as-root --oversubscribe --bind-to none -np "$ranks" "$demfem")
  fi
  DEMFEM_NO_PLOTS=1 "${launch[@]}" compare "$prm" --output "$out" > "$out.log" 2>&1 ||
    { tail -20 "$out.log"; echo "study: demfem compare $prm failed (log $out.log)" >&2; exit 1; }
  echo "study: $out in $(( $(date +%s) - start )) s"
}
