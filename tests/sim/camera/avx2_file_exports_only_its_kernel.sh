#!/bin/sh
# The file built with -mavx2 (sim/camera/round_object_avx2.cc) must define no symbol other
# than its kernel: an inline function it emitted with external linkage (a std:: template, a
# helper from a header) could be the copy the linker keeps for every caller, and then a CPU
# without AVX2 would crash on it (sim/camera/round_object_lanes.h).
# Usage: avx2_file_exports_only_its_kernel.sh path/to/libuavrecon_sim_camera.a
set -eu
library=$1
symbols=$(nm -C --defined-only "$library" 2>/dev/null |
  awk '/^round_object_avx2\.cc\.o:$/ {inside = 1; next} /\.o:$/ {inside = 0} inside && NF >= 3 && $2 ~ /^[A-Z]$/ {print}')
if [ -z "$symbols" ]; then
  echo "no external symbol from round_object_avx2.cc.o in $library: is it still in the library?" >&2
  exit 1
fi
others=$(printf '%s\n' "$symbols" | grep -v 'IntersectRoundObjectRowAvx2(' || true)
if [ -n "$others" ]; then
  echo "round_object_avx2.cc.o defines symbols besides its kernel (AVX2 code other files may link to):" >&2
  printf '%s\n' "$others" >&2
  exit 1
fi
echo "round_object_avx2.cc.o defines only: $symbols"
