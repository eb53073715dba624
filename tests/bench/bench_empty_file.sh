#!/usr/bin/env bash
# A new user's first run: `demfem run` and `demfem sweep` of an empty
# parameter file (every entry at its default: the paper's lattice with the
# scaled grains, README "Commands"), REPETITIONS times each, alternating.
# Prints the wall and CPU seconds of every run (whole process, from
# /usr/bin/time), their medians, and the CPU and flags of the build.
#   tests/bench/bench_empty_file.sh [DEMFEM] [REPETITIONS]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
demfem=${1:-$root/build/cases/demfem}
repetitions=${2:-3}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
: > "$work/empty.prm"
declare -A wall cpu
for k in $(seq 1 "$repetitions"); do
  for command in run sweep; do
    ( cd "$work" &&
      /usr/bin/time -f '%e %U %S' -o "$work/time" \
        "$demfem" "$command" empty.prm --output "$work/$command-$k" \
        > "$work/$command-$k.log" 2>&1 ) ||
      { cat "$work/$command-$k.log"; exit 1; }
    read -r w u s < "$work/time"
    c=$(awk -v u="$u" -v s="$s" 'BEGIN {print u + s}')
    wall[$command]="${wall[$command]:-} $w"
    cpu[$command]="${cpu[$command]:-} $c"
    echo "demfem $command (empty file) $k: wall $w s, cpu $c s"
  done
done
median() { tr ' ' '\n' | sed '/^$/d' | sort -g | awk '{a[NR]=$1} END {print (NR%2 ? a[(NR+1)/2] : 0.5*(a[NR/2]+a[NR/2+1]))}'; }
for command in run sweep; do
  echo "demfem $command (empty file): median wall $(echo "${wall[$command]}" | median) s, median cpu $(echo "${cpu[$command]}" | median) s over $repetitions runs"
done
echo "cpu: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ *//'), $(nproc) cores"
grep -E '"(flags|target|cpu_extensions)"' "$work/run-1/run.json" | sed 's/^ */build /'
