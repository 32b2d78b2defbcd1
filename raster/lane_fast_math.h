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
// Does not: compute a general pow (fractional exponents and exponents above
// kMaxFastWholeExponent take the exact tier's kernel), or anything in double.
#pragma once

#include <cstdint>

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

}  // namespace tessera::raster
