#!/usr/bin/env bash
# DEM scaling with N and threads: bench_dem on the dense disk packing for
# N = 10^3 ... 10^6 with 1 and 2 OpenMP threads, REPETITIONS runs each.
# Prints, per N and thread count, the median particle-steps per second, the
# time per step, the contacts per particle, the median peak memory and the
# memory per particle (from the difference to the smallest N). SETTLE
# (default 10000) settling steps before the 1000 timed ones: the packing of
# compare_lammps.py settles 40000 steps and is denser (more contacts per
# particle, lower throughput). SCENE (default disks) is bench_dem's --scene:
# `SCENE=lattice0 SETTLE=0` times the regular lattice, dense from the first
# step, so that N = 10^6 needs no settling.
#   SETTLE=10000 tests/bench/bench_scaling.sh [BENCH_DEM] [REPETITIONS] [N ...]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bench=${1:-$root/build/tests/bench/bench_dem}
repetitions=${2:-5}
shift 2 2>/dev/null || shift $#
sizes=${*:-1000 10000 100000 1000000}
settle=${SETTLE:-10000}
scene=${SCENE:-disks}
printf "%9s %7s %16s %14s %9s %14s %16s\n" N threads particle_steps/s s_per_step contacts max_rss_MB bytes_per_particle
first_rss=""; first_n=""
for n in $sizes; do
  for threads in 1 2; do
    rates=(); rss=(); contacts=""
    for k in $(seq 1 "$repetitions"); do
      line=$(OMP_NUM_THREADS=$threads "$bench" --n "$n" --steps 1000 --settle "$settle" --scene "$scene")
      rates+=("$(sed -n 's/.*particle_steps_per_second \([^ ]*\).*/\1/p' <<< "$line")")
      rss+=("$(sed -n 's/.*max_rss_bytes \([^ ]*\).*/\1/p' <<< "$line")")
      contacts=$(sed -n 's/.*contacts_per_particle \([^ ]*\).*/\1/p' <<< "$line")
    done
    rate=$(printf "%s\n" "${rates[@]}" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
    mem=$(printf "%s\n" "${rss[@]}" | sort -g | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
    [[ -z "$first_rss" ]] && { first_rss=$mem; first_n=$n; }
    per=$(awk -v m="$mem" -v m0="$first_rss" -v n="$n" -v n0="$first_n" 'BEGIN {print (n > n0) ? sprintf("%.0f", (m - m0) / (n - n0)) : "-"}')
    awk -v n="$n" -v t="$threads" -v r="$rate" -v c="$contacts" -v m="$mem" -v p="$per" \
      'BEGIN {printf "%9d %7d %16.4g %14.4g %9.3g %14.1f %16s\n", n, t, r, n / r, c, m / 1048576, p}'
  done
done
