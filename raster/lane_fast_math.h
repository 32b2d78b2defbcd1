// lane_fast_math.h — the kernel of the fast-math tier (`--math fast`,
// shading/math_tier.h): pow with a whole exponent up to 1024 by squaring in
// float, for one float lane and for packets (BasicFloatLanes<N>), in place
// of the exact tier's squaring in double rounded once (lane_exp_log.h).
//
// Identity: like the exact kernels it uses only correctly rounded float
// multiplications in an order fixed by the exponent alone, so a lane gives
// the same bits on the scalar, SSE4, AVX2 and AVX-512 targets, at any
// packet width, thread count and tile size. No FMA (there is nothing to
// fuse), no table, no branch on a lane's value.
// Tried and left out (docs/fast-math.md, "What was measured"): reciprocal
// square roots and reciprocals from a bit-pattern estimate and Newton steps
// (7.3e-7 and 1.5e-6 relative) made the Phong lighting 40 % slower than
// IEEE sqrt and division on the development machine's Zen 4.
// Also here: the fused multiply-add of the tier's Fused contraction
// (shading/math_tier.h), which the AVX2 and AVX-512 fast kernels use.
// Does not: compute a general pow (fractional exponents and exponents above
// kMaxFastWholeExponent take the exact tier's kernel), or anything in double.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#include "raster/kernel_targets.h"
// immintrin.h declares the target builtins kernelFusedMulAdd names (GCC
// declares them only once a target that has them has been seen).
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define TESSERA_KERNEL_FMA_BUILTINS TESSERA_KERNELS_FLATTENED
#else
#define TESSERA_KERNEL_FMA_BUILTINS 0
#endif

#include "raster/lane_exp_log.h"
#include "raster/lanes.h"

namespace tessera::raster {

// The largest whole exponent the fast tier raises by squaring in float.
// x^n by squaring rounds each of its multiplications once, and an error of
// a factor squared k times is raised to 2^k: over the whole computation the
// result carries at most (1 + 2^-24)^(n-1) - 1 ~ (n - 1) 2^-24 relative
// (Higham, Accuracy and Stability of Numerical Algorithms, 2nd ed., 3.1:
// gamma_{n-1}; the factors' error exponents add up to n - 1 for any
// addition chain). At n = 1024 that is 6.1e-5, a sixtieth of an 8-bit
// level; beyond, the error grows with n and the exact kernel is used.
inline constexpr float kMaxFastWholeExponent = 1024.0f;

// Whether the fast tier takes powFastWhole for exponent e.
[[gnu::always_inline]] inline bool isFastWholeExponent(float e) {
  return isWholeExponent(e) && e <= kMaxFastWholeExponent;
}

// x^n in float by squaring, for x in [0, 1 + 2^-20] (a clamped cosine) and
// n <= kMaxFastWholeExponent. Error at most gamma_{n-1} x^n relative while
// x^n >= 2^-126 (every intermediate is then at least x^n, so none
// underflows), plus 2^-149 n absolute below (tested against std::pow in
// double, FastMathPow.*). x^0 = 1 (0^0 included), 0^n = 0, 1^n = 1 exactly.
// Generic over float and BasicFloatLanes<N>: the same multiplications, in
// the same order, for a scalar and for every lane.
template <class F>
[[gnu::always_inline]] inline F powFastWhole(F base, std::uint32_t n) {
  F result(1.0f);
  while (n != 0) {
    if (n & 1u) result = result * base;
    n >>= 1;
    if (n != 0) base = base * base;
  }
  return result;
}

// The fast tier's pow with a per-draw exponent on the lighting's domain
// (base >= 0 finite, exponent >= 0 finite): squaring in float for whole
// exponents up to kMaxFastWholeExponent, the exact tier's
// lanesPowUniformExponent otherwise (the same bits as exact there).
inline float lanesFastPowUniformExponent(float a, float e) {
  return isFastWholeExponent(e) ? powFastWhole(a, std::uint32_t(e)) : lanesPowUniformExponent(a, e);
}
template <int N>
[[gnu::always_inline]] inline BasicFloatLanes<N> lanesFastPowUniformExponent(const BasicFloatLanes<N>& a, float e) {
  if (isFastWholeExponent(e)) return powFastWhole(a, std::uint32_t(e));
  return lanesPowUniformExponent(a, e);
}

// a * b + c rounded once (IEEE 754 fusedMultiplyAdd), for one float and
// per lane: the float nearest a * b + c, so never further from it than the
// rounded form round(round(a * b) + c), which also carries the product's
// rounding error (at most half an ULP of a * b: large where the sum
// cancels). Two forms of the same bits:
// - lanesFusedMulAdd: portable, for any target; a libm call per lane unless
//   the compiler vectorizes the loop (it does on the FMA targets in small
//   functions, and scalarized much of it inside the pass-2 kernels: 528
//   scalar vfmadd in the AVX-512 fast kernels' object).
// - kernelFusedMulAdd: one vfmadd per packet, for code that is inlined into
//   a kernel entry compiled for AVX2 (8 lanes) or AVX-512 (16 lanes)
//   (kernel_targets.h): the builtins expand in the function they end up in,
//   and only a target with the FMA can expand them. Sanitizer builds do not
//   flatten the entries (the lighting is then a baseline-compiled function),
//   so there it is the portable form.
// The scalar overload (libm, correctly rounded) is the lanes' reference in
// the tests. always_inline for the reason given at lanesPowUniformExponent
// (lanes.h).
inline float lanesFusedMulAdd(float a, float b, float c) { return std::fma(a, b, c); }
template <int N>
[[gnu::always_inline]] inline BasicFloatLanes<N> lanesFusedMulAdd(const BasicFloatLanes<N>& a, const BasicFloatLanes<N>& b,
                                                                   const BasicFloatLanes<N>& c) {
  float x[N], y[N], z[N], out[N];
  std::memcpy(x, &a.v, sizeof x);
  std::memcpy(y, &b.v, sizeof y);
  std::memcpy(z, &c.v, sizeof z);
  for (int i = 0; i < N; ++i) out[i] = lanesFusedMulAdd(x[i], y[i], z[i]);
  BasicFloatLanes<N> r;
  std::memcpy(&r.v, out, sizeof out);
  return r;
}

inline float kernelFusedMulAdd(float a, float b, float c) { return lanesFusedMulAdd(a, b, c); }
template <int N>
[[gnu::always_inline]] inline BasicFloatLanes<N> kernelFusedMulAdd(const BasicFloatLanes<N>& a, const BasicFloatLanes<N>& b,
                                                                    const BasicFloatLanes<N>& c) {
#if TESSERA_KERNEL_FMA_BUILTINS
  static_assert(N == 8 || N == 16);
  if constexpr (N == 16) {
    // _MM_FROUND_CUR_DIRECTION (4): the current rounding mode, to nearest.
    return BasicFloatLanes<N>(__builtin_ia32_vfmaddps512_mask(a.v, b.v, c.v, static_cast<__mmask16>(-1), 4));
  } else {
    return BasicFloatLanes<N>(__builtin_ia32_vfmaddps256(a.v, b.v, c.v));
  }
#else
  return lanesFusedMulAdd(a, b, c);
#endif
}

}  // namespace tessera::raster
