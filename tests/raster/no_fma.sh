#!/bin/sh
# The back end's bit identity across targets (raster/isa.h) rests on every
# target rounding each multiply and each add separately. The one fused
# multiply-add allowed is the AVX-512 RGBA8 pack's (raster/lanes.h,
# lanesPackUnorm8), an exact computation of an integer, not an arithmetic
# result. Fails when
#   - the C++ sources under SOURCE_DIR call fma anywhere but that one line, or
#   - the disassembly of BINARY has an FMA instruction in a function that is
#     not an AVX2 or AVX-512 kernel (its symbol names avx2 or avx512): the
#     pack is inlined only there, so an FMA elsewhere is a contraction or a
#     new fma call. Contraction inside those kernels is what
#     FloatContraction.* (lanes_test.cpp) checks.
# Usage: no_fma.sh OBJDUMP BINARY SOURCE_DIR
set -eu
objdump=$1 binary=$2 source_dir=$3
calls=$(cd "$source_dir" && grep -rn --include='*.h' --include='*.cpp' -E '(^|[^A-Za-z_])fmaf?[[:space:]]*\(' \
          raster shading image compare scenes reference glsl suite app cli runners bench 2>/dev/null |
        grep -v '^[^:]*:[0-9]*:[[:space:]]*//' || true)
allowed='raster/lanes.h:.*std::fma(x, 255.0f, 0x1.8p23f)'
if [ "$(printf '%s\n' "$calls" | grep -c .)" -ne 1 ] || ! printf '%s\n' "$calls" | grep -q "$allowed"; then
  echo "fma called outside lanesPackUnorm8 (raster/lanes.h), or that call changed:" >&2
  printf '%s\n' "$calls" >&2
  exit 1
fi
report=$("$objdump" -d --no-show-raw-insn "$binary" | awk '
  /^[0-9a-f]+ <.*>:$/ { fn = $2; next }
  /[ \t]vfn?m(add|sub|addsub|subadd)[0-9]+[ps][sd]/ {
    total++
    if (tolower(fn) !~ /avx(2|512)/) { outside++; if (first == "") first = fn ": " $0 }
  }
  END { printf "%d %d %s\n", total, outside, first }')
set -- $report
total=$1 outside=$2
if [ "$outside" -ne 0 ]; then
  echo "$binary: $outside FMA instruction(s) outside the AVX2 and AVX-512 kernels, e.g. ${report#* * }" >&2
  exit 1
fi
echo "$binary: $total FMA instructions, all in AVX2 and AVX-512 kernels (the RGBA8 pack); fma called only in lanesPackUnorm8"
