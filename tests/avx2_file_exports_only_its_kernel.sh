#!/bin/sh
# A file built with -mavx2 (the *_avx2.cc files of sim/camera, sim/slam and sim/dense)
# must define no symbol but its kernel: an inline function it emitted with external linkage
# (a std:: template, a helper from a header) could be the copy the linker keeps for every
# caller, and then a CPU without AVX2 would crash on it (the files' lanes headers). Nor may it
# have a static initializer (a _GLOBAL__sub_I_ function), which would run AVX2 code at start-up
# on every CPU.
# Usage: avx2_file_exports_only_its_kernel.sh LIBRARY.a OBJECT.o KERNEL_NAME[|KERNEL_NAME...]
set -eu
library=$1
object=$2
kernel=$3
all=$(nm -C --defined-only "$library" 2>/dev/null |
  awk -v header="$object:" '$0 == header {inside = 1; next} /\.o:$/ {inside = 0} inside {print}')
if printf '%s\n' "$all" | grep -q '_GLOBAL__sub_I'; then
  echo "$object has a static initializer, which would run AVX2 code on every CPU at start-up:" >&2
  printf '%s\n' "$all" | grep '_GLOBAL__sub_I' >&2
  exit 1
fi
symbols=$(nm -C --defined-only "$library" 2>/dev/null |
  awk -v header="$object:" '$0 == header {inside = 1; next} /\.o:$/ {inside = 0} inside && NF >= 3 && $2 ~ /^[A-Z]$/ {print}')
if [ -z "$symbols" ]; then
  echo "no external symbol from $object in $library: is it still in the library?" >&2
  exit 1
fi
others=$(printf '%s\n' "$symbols" | grep -Ev "($kernel)\(" || true)
if [ -n "$others" ]; then
  echo "$object defines symbols besides $kernel (AVX2 code other files may link to):" >&2
  printf '%s\n' "$others" >&2
  exit 1
fi
echo "$object defines only: $symbols"
