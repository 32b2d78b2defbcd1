#!/bin/sh
# The back end's bit identity across targets (raster/isa.h) rests on every
# target rounding each multiply and each add separately. Two fused
# multiply-adds are allowed, both written as calls and both inlined only
# into the AVX2 and AVX-512 kernels:
#   - the RGBA8 pack's (raster/lanes.h, lanesPackUnorm8), an exact
#     computation of an integer, not an arithmetic result;
#   - the fast tier's Fused contraction (raster/lane_fast_math.h:
#     lanesFusedMulAdd's libm call, and kernelFusedMulAdd's target builtins,
#     which compile only in code for those targets, so the source check
#     below need not list them; shading/math_tier.h), which only the AVX2
#     and AVX-512 fast kernels take, and whose identity is per contraction
#     (FastMathRender.* in tests/shading/fast_math_test.cpp).
# Fails when
#   - the C++ sources under SOURCE_DIR call fma anywhere but those two lines, or
#   - the disassembly of BINARY has an FMA instruction in a function that is
#     not an AVX2 or AVX-512 kernel (its symbol names avx2 or avx512), so
#     an FMA elsewhere is a contraction or a new fma call. Contraction
#     inside those kernels is what FloatContraction.* (lanes_test.cpp) checks.
# Usage: no_fma.sh OBJDUMP BINARY SOURCE_DIR
set -eu
objdump=$1 binary=$2 source_dir=$3
calls=$(cd "$source_dir" && grep -rn --include='*.h' --include='*.cpp' -E '(^|[^A-Za-z_])fmaf?[[:space:]]*\(' \
          raster shading image compare scenes reference glsl suite app cli runners bench 2>/dev/null |
        grep -v '^[^:]*:[0-9]*:[[:space:]]*//' || true)
pack='std::fma(x, 255.0f, 0x1.8p23f)'
fused='lanesFusedMulAdd(float a, float b, float c) { return std::fma(a, b, c); }'
if [ "$(printf '%s\n' "$calls" | grep -c .)" -ne 2 ] ||
   ! printf '%s\n' "$calls" | grep '^raster/lanes.h:' | grep -qF "$pack" ||
   ! printf '%s\n' "$calls" | grep '^raster/lane_fast_math.h:' | grep -qF "$fused"; then
  echo "fma called outside lanesPackUnorm8 (raster/lanes.h) and lanesFusedMulAdd (raster/lane_fast_math.h), or those calls changed:" >&2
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
echo "$binary: $total FMA instructions, all in AVX2 and AVX-512 kernels (the RGBA8 pack, the fast tier's fused lighting); fma called only in lanesPackUnorm8 and lanesFusedMulAdd"
