// lane_fast_math.h — the kernels of the fast-math tier (`--math fast`,
// shading/math_tier.h): a reciprocal square root and a reciprocal from a
// bit-pattern estimate refined by Newton steps, and a whole-exponent pow by
// squaring in float, for one float lane and for packets (BasicFloatLanes<N>).
// They replace the exact tier's IEEE square roots, divisions and double pow
// in the per-fragment lighting; the exact kernels (lane_exp_log.h, lanes.h)
// are not changed.
//
// Identity: like the exact kernels, these use only correctly rounded IEEE
// float operations in a fixed order (+ - *, compares) and integer operations
// on the bit patterns: no FMA, no hardware estimate (rsqrtps is 12-bit on
// AVX2 and vrsqrt14ps 14-bit on AVX-512, and their bits differ between CPU
// vendors), no table, no branch on a lane's value. So a lane gives the same
// bits on the scalar, SSE4, AVX2 and AVX-512 targets, at any packet width,
// thread count and tile size. FMA would shorten each Newton step by two
// operations but needs the fma target (SSE4 has none: a libm call per lane)
// and the binary's no-FMA check (tests/raster/no_fma.cmake) an exception;
// left out of this first slice.
// Requires the default floating-point environment (round to nearest, no
// flush-to-zero), as lane_exp_log.h.
// Does not: compute a general pow (non-whole exponents and exponents above
// kMaxFastWholeExponent take the exact tier's kernel), or anything in double.
#pragma once

#include <bit>
#include <cstdint>

#include "raster/lane_exp_log.h"
#include "raster/lanes.h"

namespace tessera::raster {
namespace fast_math_detail {

// The estimate and first step of Moroz, Walczyk, Hrynchyshyn, Holimath and
// Cieslinski, "Fast calculation of inverse square root with the use of magic
// constant - analytical approach", Applied Mathematics and Computation 316
// (2018): y0 = bits(R - bits(x)/2), y1 = k1 y0 (k2 - x y0^2), whose constants
// minimize the worst relative error of y1 (6.5e-4, checked by
// FastMathRsqrt.FirstStepMatchesThePublishedBound). One ordinary Newton step
// y2 = y1 + y1/2 (1 - x y1^2) then squares that error (3/2 e^2 ~ 6.3e-7 plus
// the float roundings).
inline constexpr std::uint32_t kRsqrtMagic = 0x5F1FFFF9u;
inline constexpr float kRsqrtK1 = 0.703952253f;
inline constexpr float kRsqrtK2 = 2.38924456f;

// Inputs below 2^-64 (denormals included, whose exponent field the bit trick
// misreads) are scaled by 2^64 and the result by 2^32: both exact, and the
// scaled input is a normal float (>= 2^-85).
inline constexpr float kTinyInput = 0x1p-64f;
inline constexpr float kTinyScale = 0x1p64f;
inline constexpr float kTinyResultScale = 0x1p32f;

}  // namespace fast_math_detail

// 1/sqrt(x) for x >= +0, branch-free. Relative error at most 7.3e-7
// (2^-20.38; 12 ULP) for every x in (0, +inf), measured at every float of
// [1, 4) (FastMathRsqrt.ExhaustiveOverOneOctaveOfFour: worst 7.26e-7 at x =
// 0x1.ee0dcap+0); the kernel commutes exactly with x -> 4x (the estimate
// halves, every product scales by a power of two), so that octave pair is
// every normal float, and the tiny-input scaling carries it to the
// denormals (tested per binade). Special values: +inf -> +0, NaN -> +0, and
// +0 -> a large finite value (1.25e29): the callers keep their own zero
// guard (docs/numerics.md G1, G3), so no 0 * inf can occur. Negative inputs
// are outside the domain (finite garbage).
[[gnu::always_inline]] inline float fastRsqrtLane(float x) {
  using namespace fast_math_detail;
  using exp_log_detail::maskOf;
  using exp_log_detail::select;
  const exp_log_detail::LaneMask32 tiny = maskOf(x < kTinyInput);
  const float s = x * select(tiny, kTinyScale, 1.0f);
  float y = std::bit_cast<float>(kRsqrtMagic - (std::bit_cast<std::uint32_t>(s) >> 1));
  y = (kRsqrtK1 * y) * (kRsqrtK2 - (s * y) * y);
  y = y + (0.5f * y) * (1.0f - (s * y) * y);
  y = y * select(tiny, kTinyResultScale, 1.0f);
  return select(maskOf(x < exp_log_detail::kInfF), y, 0.0f);  // false for +inf and NaN
}

// 1/x for x >= 2^-126 (and +inf -> +0) as fastRsqrt(x)^2: one kernel serves
// the normalizations and the divisions. Relative error at most 1.52e-6 (2 x
// 7.3e-7 plus one rounding; measured 1.50e-6 over every float of [1, 4),
// FastMathReciprocal.ExhaustiveOverOneOctaveOfFour) while 1/x is a normal
// float (x <= 2^126); above that the square is a denormal, within 2^-149 of
// exact. The lighting's attenuation uses it on denominators clamped to
// [1e-30, +inf] (G4: 1/1e-30 = 1e30 stays finite).
[[gnu::always_inline]] inline float fastReciprocalLane(float x) {
  const float r = fastRsqrtLane(x);
  return r * r;
}

// The largest whole exponent the fast tier raises by squaring in float.
// x^n by squaring rounds each of its multiplications once, and an error of
// a factor squared k times is raised to 2^k: over the whole computation the
// result carries at most (1 + 2^-24)^(n-1) - 1 ~ (n - 1) 2^-24 relative
// (Higham, Accuracy and Stability of Numerical Algorithms, 2nd ed., 3.1:
// gamma_{n-1}; the factors' error exponents add up to n - 1 for any
// addition chain). At n = 1024 that is 6.1e-5, a sixtieth of an 8-bit
// level; beyond, the error grows with n and the exact kernel is used.
inline constexpr float kMaxFastWholeExponent = 1024.0f;

// Whether the fast tier takes powFastWholeLane for exponent e.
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

// Packets: the per-lane kernels over each lane (lanesApply vectorizes the
// branch-free loop; the same operations per lane as the scalar calls).
inline float lanesFastRsqrt(float a) { return fastRsqrtLane(a); }
inline float lanesFastReciprocal(float a) { return fastReciprocalLane(a); }
template <int N>
[[gnu::always_inline]] inline BasicFloatLanes<N> lanesFastRsqrt(const BasicFloatLanes<N>& a) {
  return lanesApply(a, [](float x) { return fastRsqrtLane(x); });
}
template <int N>
[[gnu::always_inline]] inline BasicFloatLanes<N> lanesFastReciprocal(const BasicFloatLanes<N>& a) {
  const BasicFloatLanes<N> r = lanesFastRsqrt(a);
  return r * r;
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

}  // namespace tessera::raster
