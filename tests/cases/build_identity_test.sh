#!/usr/bin/env bash
# A second build of demfem for the generic x86-64 instruction set
# (-DDEMFEM_NATIVE=OFF, in its own build folder, only the executable) gives
# the same bits as this build (README.md, "Reproducibility"). Each case runs
# in both builds to a stop time in its cyclic phase (checkpoint.h5), then
# continues to the end (history.csv, history.h5, loops.csv); every file must
# be equal byte for byte between the builds. The generic build runs each case
# twice: with the pair kernels it picks (its AVX2 copy on a CPU with AVX2)
# and with DEMFEM_KERNELS=baseline (SSE2); both must give the native bits
# (dem/kernel_set.h), and its test KernelSet.* must pass.
#   build_identity_test.sh DEMFEM SOURCE_DIR BUILD_TYPE WORKDIR PRM...
set -uo pipefail
demfem=$1 source=$2 build_type=$3 work=$4
shift 4
generic_build="$work/generic-build"
mkdir -p "$work"
export DEMFEM_NO_PLOTS=1
echo "building demfem with -DDEMFEM_NATIVE=OFF in $generic_build"
cmake -S "$source" -B "$generic_build" -DCMAKE_BUILD_TYPE="$build_type" \
  -DDEMFEM_NATIVE=OFF -DDEMFEM_BUILD_BENCHMARKS=OFF > "$work/configure.log" 2>&1 ||
  { cat "$work/configure.log"; exit 1; }
cmake --build "$generic_build" -j "$(nproc)" --target demfem dem_test_kernel_set > "$work/build.log" 2>&1 ||
  { tail -40 "$work/build.log"; exit 1; }
generic="$generic_build/cases/demfem"
status=0
# The generic executable runs on any x86-64 CPU: AVX (VEX-encoded)
# instructions only in the AVX2 copies, the functions named *_avx2.
outside=$(objdump -d -C --no-show-raw-insn "$generic" |
  awk '/^[0-9a-f]+ <.*>:$/ {f = $0} $2 ~ /^v[a-z0-9]+$/ {print f}' | sort -u | grep -v '_avx2' | head -5)
[[ -z $outside ]] || { echo "the generic demfem has AVX instructions outside its AVX2 copies, in:"; echo "$outside"; status=1; }
copies=$(objdump -d -C --no-show-raw-insn "$generic" |
  awk '/^[0-9a-f]+ <.*>:$/ {f = $0} $2 ~ /^v[a-z0-9]+$/ {print f}' | sort -u | grep -c '_avx2')
echo "generic build: AVX instructions in $copies functions, all of the AVX2 copies"
"$generic_build/tests/dem/dem_test_kernel_set" > "$work/kernel_set.log" 2>&1 ||
  { echo "the generic build's dem_test_kernel_set failed:"; cat "$work/kernel_set.log"; status=1; }
grep -E "^\[ +(OK|SKIPPED) +\]" "$work/kernel_set.log" | sed 's/^/generic build: /'
for prm in "$@"; do
  name=$(basename "$prm" .prm)
  runs="$work/$name"
  rm -rf "$runs"; mkdir -p "$runs"
  # The stop time: halfway through the cyclic phase of the native run.
  "$demfem" run "$prm" --output "$runs/full" > "$runs/full.log" 2>&1 || { cat "$runs/full.log"; exit 1; }
  consolidated=$(sed -n 's/^run: consolidated at t = \([0-9.e+-]*\) s.*/\1/p' "$runs/full.log")
  end=$(awk -F, 'END {print $1}' "$runs/full/history.csv")
  [[ -n $consolidated && -n $end ]] || { echo "$name: cannot read the run's stages"; cat "$runs/full.log"; exit 1; }
  stop=$(awk -v a="$consolidated" -v b="$end" 'BEGIN {printf "%.9g", 0.5 * (a + b)}')
  { cat "$prm"; printf 'subsection output\n  set stop time = %s\nend\n' "$stop"; } > "$runs/stop.prm"
  # Both builds write into the same folder (the checkpoint records it).
  out="$runs/run"
  for build in native generic generic-baseline; do
    exe=$demfem; [[ $build == generic* ]] && exe=$generic
    kernels=; [[ $build == generic-baseline ]] && kernels=baseline
    log="$runs/$build"
    DEMFEM_KERNELS=$kernels "$exe" run "$runs/stop.prm" --output "$out" > "$log.log" 2>&1 || { echo "$name, $build build: the run failed"; cat "$log.log"; exit 1; }
    [[ -f "$out/checkpoint.h5" ]] || { echo "$name, $build build: no checkpoint at t = $stop s"; exit 1; }
    cp "$out/checkpoint.h5" "$runs/$build-checkpoint.h5"
    DEMFEM_KERNELS=$kernels "$exe" restart "$out/checkpoint.h5" > "$log.restart.log" 2>&1 || { echo "$name, $build build: the restart failed"; cat "$log.restart.log"; exit 1; }
    mv "$out" "$runs/$build"
    echo "$name, $build build: pair kernels $(sed -n 's/.*"kernels": *"\([a-z0-9]*\)".*/\1/p' "$runs/$build/run.json")"
  done
  for generic_run in generic generic-baseline; do
    cmp "$runs/native-checkpoint.h5" "$runs/$generic_run-checkpoint.h5" ||
      { echo "$name: checkpoint.h5 at t = $stop s differs between the native and the $generic_run run"; status=1; }
    for f in history.csv history.h5 loops.csv; do
      cmp "$runs/native/$f" "$runs/$generic_run/$f" || { echo "$name: $f differs between the native and the $generic_run run"; status=1; }
    done
  done
  for f in history.csv history.h5 loops.csv; do
    cmp -s "$runs/full/$f" "$runs/native/$f" ||
      { echo "$name: $f of the stopped and continued run differs from the uninterrupted one"; status=1; }
  done
  [[ $status -eq 0 ]] && echo "$name: checkpoint at t = $stop s, history.csv, history.h5 and loops.csv bitwise equal in the native and the generic build, with either of its kernel sets"
  [[ $status -eq 0 ]] && rm -rf "$runs"
done
exit $status
