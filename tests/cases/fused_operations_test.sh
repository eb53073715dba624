#!/usr/bin/env bash
# The project's arithmetic is the same on every x86-64 machine and build
# (README.md, "Reproducibility"):
# - no fused multiply-add: a fused a*b + c rounds once, the separate
#   operations twice, so an FMA that only some builds contain changes the
#   results;
# - no call of libm's elementary functions (sin, exp, pow, …), whose code
#   path glibc chooses by CPU at run time: the project has its own
#   (dem/portable_math.h). Checked in this build's
# demfem (the project's libraries are linked in statically; deal.II,
# Trilinos and libm are shared libraries and not part of it), and in the DEM
# core compiled for AVX-512 with 512-bit vectors (-march=skylake-avx512
# -mprefer-vector-width=512), which the machine running the test need not
# have (GCC 12's generic x86-64-v4 tuning takes minutes on system.cc), and
# in the AVX2 copies of the pair kernels and of sincos_many that a generic
# build carries.
#   fused_operations_test.sh DEMFEM CXX WORKDIR SOURCE_DIR -- COMPILE_FLAGS...
set -uo pipefail
demfem=$1 cxx=$2 work=$3 source=$4
shift 4; [[ ${1:-} == -- ]] && shift
fused='[[:space:]]v?f(n)?m(add|sub)(sub|add)?[0-9]{3}[ps][sd][[:space:]]'
rm -rf "$work"; mkdir -p "$work"
status=0
count=$(objdump -d --no-show-raw-insn "$demfem" | grep -cE "$fused")
if [[ $count -ne 0 ]]; then
  echo "demfem holds $count fused multiply-add instructions, in:"
  objdump -d -C --no-show-raw-insn "$demfem" |
    awk -v re="$fused" '/^[0-9a-f]+ <.*>:$/ {f = $0} $0 ~ re {print f}' | sort | uniq -c | sort -rn | head -20
  status=1
fi
libm='^(sin|cos|tan|sincos|asin|acos|atan|atan2|sinh|cosh|tanh|asinh|acosh|atanh|exp|exp2|exp10|expm1|log|log2|log10|log1p|pow|hypot|cbrt|erf|erfc|tgamma|lgamma)f?l?$'
calls=$(nm -D --undefined-only "$demfem" | awk '{print $NF}' | sed 's/@.*//' | grep -E "$libm" | tr '\n' ' ')
[[ -z $calls ]] || { echo "demfem calls libm's $calls"; status=1; }
for file in "$source"/dem/source/*.cc; do
  object="$work/$(basename "$file" .cc).o"
  "$cxx" "$@" -march=skylake-avx512 -mprefer-vector-width=512 -c "$file" -o "$object" 2> "$object.log" ||
    { echo "cannot compile $file for AVX-512:"; cat "$object.log"; status=1; continue; }
  n=$(objdump -d --no-show-raw-insn "$object" | grep -cE "$fused")
  [[ $n -eq 0 ]] || { echo "$(basename "$file") compiled for AVX-512 holds $n fused multiply-add instructions"; status=1; }
done
# The pair kernels and sincos_many of a build for the generic x86-64 with
# their AVX2 copies (dem/kernel_set.h): no fused operation, and the copies
# do use the 256-bit registers.
ymm=0
for file in pair_forces portable_math; do
  object="$work/${file}_avx2_copy.o"
  if "$cxx" "$@" -DDEM_AVX2_KERNELS -c "$source/dem/source/$file.cc" -o "$object" 2> "$object.log"; then
    n=$(objdump -d --no-show-raw-insn "$object" | grep -cE "$fused")
    [[ $n -eq 0 ]] || { echo "$file.cc with its AVX2 copy holds $n fused multiply-add instructions"; status=1; }
    y=$(objdump -d --no-show-raw-insn "$object" | grep -c ymm)
    [[ $y -gt 0 ]] || { echo "$file.cc's AVX2 copy uses no 256-bit register"; status=1; }
    ymm=$((ymm + y))
  else
    echo "cannot compile $file.cc with its AVX2 copy:"; cat "$object.log"; status=1
  fi
done
[[ $status -eq 0 ]] && { echo "no fused multiply-add in demfem, nor in dem/ compiled for AVX-512, nor in the AVX2 copies of the pair kernels and sincos_many ($ymm instructions on 256-bit registers); no call of libm's elementary functions"; rm -rf "$work"; }
exit $status
