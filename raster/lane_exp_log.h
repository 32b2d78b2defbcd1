// lane_exp_log.h — exp2, log2 and pow for one float lane, written once and
// used both for scalar floats and, lane by lane, for FloatLanes (raster/lanes.h
// wraps them as lanesExp2 / lanesLog2 / lanesPow). Bit-identical for every
// instruction set: the kernels use only correctly rounded IEEE operations
// (+ - * / on double and float, float<->double conversions, compares) and
// integer operations on the bit patterns; no FMA (the build has
// -ffp-contract=off), no libm call, no table, no branch (selects only, so the
// per-lane loop vectorizes). Requires the default floating-point environment
// (round to nearest, no flush-to-zero / denormals-are-zero in MXCSR).
// Does not: handle double inputs (lanesPow(double, double) stays std::pow,
// the double reference), or set the rounding mode.
//
// Algorithm (float in, float out; log2 and the product in double):
//   pow(x, e) = 2^(e * log2|x|), with the C99 Annex F special cases selected.
//   log2: |x| as a double (exact; float denormals are normal doubles) is split
//     as 2^k * m, m in [sqrt(1/2), sqrt(2)), by integer arithmetic on its bits;
//     log2 m = s * P(s^2), s = (m-1)/(m+1) (m-1 and m+1 are exact), the atanh
//     series ln m = 2 atanh s (Abramowitz & Stegun 4.1.27) economized to
//     degree 5 in s^2: relative error 2^-45.1.
//   exp2: y = e * log2|x| (one double rounding; e is exact in double) is
//     reduced as y = n + r, n = nearest integer (the 1.5*2^52 shifter: adding
//     it rounds y to an integer, r = y - n is exact, |r| <= 1/2; Cody & Waite,
//     Software Manual for the Elementary Functions, 1980, ch. 6, with ln 2
//     replaced by 1 since the base is 2 and no split constant is needed).
//     exp2Lane: 2^r is 1 + r q(r) in double, q of degree 7 (relative error
//     2^-38.7), 2^n built in the exponent field, the product rounded to float
//     ONCE. powLane: r is rounded to float (|r| <= 1/2: at most 2^-26 off) and
//     2^r is 1 + r q(r) in float, q of degree 5 (2^-26.8 with float
//     coefficients), scaled by 2^n as two float factors (the first product
//     exact, the second rounding once, so denormal results are rounded once
//     and results beyond the float range become 0 or +inf). Both are exact at
//     r = 0, so integer powers of two come out exact.
//   Coefficients: tools/fit_exp_log_coefficients.py (exact-rational Taylor
//   series, Chebyshev-economized, rounded to double or float; it prints these
//   tables and the errors above).
//   Error: y carries under 2^-37 relative (|y| <= 160 where it matters: the
//   log2 error adds <= 160 * 2^-45 * ln 2 ~ 2^-38.4). exp2Lane's double value
//   is within 2^-37, so after its final rounding it is at most 0.5 + 2^-13 ULP
//   from exact (log2Lane likewise). powLane adds r's rounding (2^-26 * ln 2
//   relative), the float polynomial (2^-26.8) and the float Horner roundings
//   (the last add rounds once, 0.5 ULP; r q(r) <= 0.42 carries a few 2^-24
//   of itself) to the final rounding: under 1.5 ULP.
//
// Measured (tests/raster/lane_exp_log_test.cpp, LaneExpLog*) against glibc's
// double pow (< 1 ULP of double, so exact for this purpose): over base in
// [0, 1] x exponent in [0, 1e5] (1.85 million points: every binade of the
// base down to the denormals, the top of [0, 1] at spacing 2^-24 and 2^-16,
// exponents log-spaced from 1e-7, small integers, random pairs; and 12
// million random pairs in a separate run), powLane's worst error is 1.234
// ULP of the exact value (x = 0x1.142cf4p-16, e = 0x1.9ac888p+0); 671 of 12
// million points are more than 1 ULP off. The test asserts 1.5 ULP from
// exact and 2 ULP from the reference rounded to float, also in the hard
// regions (base 1 - k 2^-24, k <= 512, with e up to 1e5: pow(1 - 2^-24,
// 1e5) = 0.99405...; results between 2^-151 and 2^-124, the normal/denormal
// boundary and the last denormal). exp2Lane and log2Lane: 0.5 + 2^-12 ULP
// and 1 ULP. Results that round below 2^-150 are +0.
// (Until this version powLane ran 2^r in double too, at 0.500016 ULP; the
// float last step costs up to 0.75 ULP more and makes the lighting's pow 30 %
// cheaper, bench/pow_bench.cpp.)
//
// Why double for log2 and the product: in float, log2 x carries ~2^-24
// relative error and e * log2 x multiplies it by |y| (up to ~150 before
// underflow), i.e. up to ~100 ULP in the result; a float hi/lo (Dekker)
// split of log2 and of the product needs ~17 operations per two-product
// without FMA, where a double multiply is one. Once y is reduced, r needs
// only float precision. bench/pow_bench.cpp compares with a float-only kernel.
// Special values, as std::pow (C99 F.9.4.4):
//   pow(x, +-0) = 1 for any x, NaN included; pow(1, e) = 1 for any e, NaN included;
//   pow(+-0, e > 0) = +0 (-0 for odd integer e with x = -0); pow(+-0, e < 0) = +inf (-inf likewise);
//   pow(x, +inf) = 0 for |x| < 1, +inf for |x| > 1; pow(x, -inf) the reverse; pow(-1, +-inf) = 1;
//   pow(+inf, e) = +inf (e > 0) or +0 (e < 0); pow(-inf, e) likewise with the sign of odd integer e;
//   x < 0 finite: (-1)^e |x|^e for integer e, NaN for non-integer finite e;
//   NaN otherwise when x or e is NaN; overflow gives +-inf, underflow +-0 or the correctly rounded denormal.
// In the lighting's domain (x in [0, 1], e in [0, 1e5], finite) the result is
// finite, in [0, 1], never NaN; x = 1 or e = 0 give exactly 1.
#pragma once

#include <bit>
#include <cstdint>
#include <limits>

namespace tessera::raster {
namespace exp_log_detail {

// 2^r on [-1/2, 1/2], power basis, constant term first and exactly 1, so
// 2^n is exact for integer n (relative error 2^-38.7).
inline constexpr double kExp2Coefficients[] = {
    0x1.0000000000000p+0,  0x1.62e42fef9cc61p-1, 0x1.ebfbdff823ce7p-3,
    0x1.c6b08da70ef55p-5,  0x1.3b2ab7181c3b6p-7, 0x1.5d8775955631bp-10,
    0x1.4308ac841e77ep-13, 0x1.00c0e6cb3daa7p-16, 0x1.63d137fb23633p-20,
};
// P(z) with log2 m = s * P(s^2) on z in [0, ((sqrt2-1)/(sqrt2+1))^2] (relative error 2^-45.1).
inline constexpr double kLog2Coefficients[] = {
    0x1.71547652b8251p+1, 0x1.ec709dc53bc31p-1, 0x1.2776c293f64f2p-1,
    0x1.a61a2e3a19268p-2, 0x1.47956d1330963p-2, 0x1.21afa5289a32bp-2,
};

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr std::uint64_t kMantissaMask = (std::uint64_t{1} << 52) - 1;
// 1.5 * 2^52: for |y| < 2^51, y + kShifter lies in [2^52, 2^53), where the
// spacing of doubles is 1, so the addition rounds y to the nearest integer n
// (ties to even) and n sits in the low bits of the sum's pattern.
inline constexpr double kShifter = 0x1.8p52;
// Clamp of the exp2 argument: 2^-160 rounds to float +0 and 2^130 to +inf, and
// with n in [-160, 130] the scale 2^n is a normal double. NaN passes through.
inline constexpr double kExp2Min = -160.0;
inline constexpr double kExp2Max = 130.0;

template <std::size_t N>
[[gnu::always_inline]] inline double horner(const double (&c)[N], double x) {
  double p = c[N - 1];
  for (std::size_t i = N - 1; i-- > 0;) p = p * x + c[i];
  return p;
}

// 2^y for y in [kExp2Min, kExp2Max] or NaN (NaN in, NaN out).
[[gnu::always_inline]] inline double exp2Reduced(double y) {
  const double shifted = y + kShifter;
  const double n = shifted - kShifter;  // exact
  const double r = y - n;               // exact, |r| <= 1/2
  const double p = horner(kExp2Coefficients, r);
  // n + 1023 in the exponent field: the pattern difference is n (mod 2^64).
  const std::uint64_t nBits = std::bit_cast<std::uint64_t>(shifted) - std::bit_cast<std::uint64_t>(kShifter);
  const double scale = std::bit_cast<double>((nBits + 1023) << 52);
  return p * scale;  // exact: a power-of-two scaling inside the normal range
}

// log2 a for a positive, finite, normal double a.
[[gnu::always_inline]] inline double log2Positive(double a) {
  // a = 2^k * m with m in [sqrt(1/2), sqrt(2)): subtracting the pattern of
  // sqrt(1/2) leaves k in the exponent field (borrowing when the mantissa of
  // a is below that of sqrt(1/2)) and m's offset from sqrt(1/2) in the
  // mantissa field. The field is read with a +1023 bias, so k + 1023 > 0 is
  // read unsigned, and turned into a double by the 2^52 shifter (no int64 ->
  // double conversion, which SIMD lacks below AVX-512DQ).
  constexpr std::uint64_t kSqrtHalfBits = std::bit_cast<std::uint64_t>(0x1.6a09e667f3bcdp-1);
  const std::uint64_t offset = std::bit_cast<std::uint64_t>(a) - kSqrtHalfBits;
  const std::uint64_t biasedK = (offset + (std::uint64_t{1023} << 52)) >> 52;
  const double k = std::bit_cast<double>(biasedK | std::bit_cast<std::uint64_t>(0x1p52)) - (0x1p52 + 1023.0);
  const double m = std::bit_cast<double>((offset & kMantissaMask) + kSqrtHalfBits);
  const double s = (m - 1.0) / (m + 1.0);  // m - 1 exact (Sterbenz); |s| <= 0.1716
  return k + s * horner(kLog2Coefficients, s * s);
}

// Branch-free selects: c ? a : b as a bitwise blend under a lane mask
// (all ones or all zeros). A C++ `?:` is lowered to a branch first; GCC then
// sinks the (possibly trapping, under the default -ftrapping-math)
// arithmetic feeding it into the branch, or threads a clamped constant
// through the rest of the kernel, and the loop no longer vectorizes. A blend
// gives it no branch to move code into. Every condition is a float (32-bit)
// comparison; a double select sign-extends the 32-bit mask, because a mask
// made from a 64-bit comparison needs SSE4.2 to vectorize.
using LaneMask32 = std::uint32_t;
[[gnu::always_inline]] inline LaneMask32 maskOf(bool c) { return LaneMask32{0} - LaneMask32{c}; }
[[gnu::always_inline]] inline float select(LaneMask32 mask, float a, float b) {
  return std::bit_cast<float>((std::bit_cast<std::uint32_t>(a) & mask) | (std::bit_cast<std::uint32_t>(b) & ~mask));
}
[[gnu::always_inline]] inline double select(LaneMask32 mask32, double a, double b) {
  const auto mask = std::uint64_t(std::int64_t(std::int32_t(mask32)));
  return std::bit_cast<double>((std::bit_cast<std::uint64_t>(a) & mask) | (std::bit_cast<std::uint64_t>(b) & ~mask));
}

inline constexpr float kInfF = std::numeric_limits<float>::infinity();
inline constexpr float kNaNF = std::numeric_limits<float>::quiet_NaN();

[[gnu::always_inline]] inline float absFloat(float a) {
  return std::bit_cast<float>(std::bit_cast<std::uint32_t>(a) & 0x7fffffffu);
}

// log2 a for any float a >= 0 (the sign bit clear), in double: -inf at 0,
// +inf at +inf, NaN at NaN. The kernel runs on 1 in those lanes (giving +0)
// and the special value is added.
[[gnu::always_inline]] inline double log2NonNegative(float a) {
  const LaneMask32 regular = maskOf((a > 0.0f) & (a < kInfF));  // false for NaN
  const double l = log2Positive(double(select(regular, a, 1.0f)));
  const float special = select(regular, 0.0f, select(maskOf(a == 0.0f), -kInfF, a));
  return l + double(special);
}

// y clamped to [kExp2Min, kExp2Max], NaN passed through. The clamp tests
// float(y): it differs from y only by rounding, which moves the bounds by
// less than 2^-16 (still in range).
[[gnu::always_inline]] inline double clampExp2Argument(double y) {
  const float yf = float(y);
  y = select(maskOf(yf < float(kExp2Min)), kExp2Min, y);  // comparisons with NaN are false: NaN passes
  return select(maskOf(yf > float(kExp2Max)), kExp2Max, y);
}

// 2^y for any double y.
[[gnu::always_inline]] inline double exp2Clamped(double y) { return exp2Reduced(clampExp2Argument(y)); }

// 2^r on [-1/2, 1/2] in float, 1 + r q(r), of degree 6 (tools/
// fit_exp_log_coefficients.py, third table: relative error 2^-26.8 with the
// coefficients rounded to float, exact at r = 0).
inline constexpr float kExp2FloatCoefficients[] = {
    0x1.000000p+0f,  0x1.62e430p-1f,  0x1.ebfbe0p-3f, 0x1.c6af6cp-5f,
    0x1.3b2a1cp-7f,  0x1.5f0896p-10f, 0x1.444004p-13f,
};

template <std::size_t N>
[[gnu::always_inline]] inline float hornerFloat(const float (&c)[N], float x) {
  float p = c[N - 1];
  for (std::size_t i = N - 1; i-- > 0;) p = p * x + c[i];
  return p;
}

// 2^y rounded to float, for y in [kExp2Min, kExp2Max] or NaN: the reduction
// y = n + r in double (exact, as exp2Reduced), then 2^r in float from r
// rounded to float (|r| <= 1/2, so at most 2^-26 off) and the scale 2^n
// applied as two float factors 2^h 2^(n-h), h = floor(n/2): both normal for
// n in [-160, 130], the first product is exact (p in [0.7, 1.42] stays a
// normal float), the second rounds once, so denormal results are rounded
// once from p 2^n and results beyond the float range become 0 or +inf.
// Half the width of double lanes: the pow of the lighting uses it (powLane).
[[gnu::always_inline]] inline float exp2ReducedToFloat(double y) {
  const double shifted = y + kShifter;
  const double n = shifted - kShifter;  // exact
  const float r = float(y - n);         // y - n exact, |r| <= 1/2
  const float p = hornerFloat(kExp2FloatCoefficients, r);
  // n in the low bits of the pattern difference (two's complement mod 2^32).
  const auto nBits = std::int32_t(std::uint32_t(std::bit_cast<std::uint64_t>(shifted) - std::bit_cast<std::uint64_t>(kShifter)));
  const std::int32_t h = nBits >> 1;  // floor(n / 2): arithmetic shift
  const float scaleHigh = std::bit_cast<float>(std::uint32_t(h + 127) << 23);
  const float scaleLow = std::bit_cast<float>(std::uint32_t(nBits - h + 127) << 23);
  return (p * scaleHigh) * scaleLow;
}

}  // namespace exp_log_detail

// 2^y, rounded to float once from a double value within 2^-38 relative.
// exp2Lane(-inf) = 0, exp2Lane(+inf) = +inf, NaN -> NaN.
[[gnu::always_inline]] inline float exp2Lane(float y) {
  return float(exp_log_detail::exp2Clamped(double(y)));
}

// log2 x, rounded to float once from a double value within 2^-44 relative.
// log2Lane(+-0) = -inf, log2Lane(+inf) = +inf, x < 0 or NaN -> NaN.
[[gnu::always_inline]] inline float log2Lane(float x) {
  using namespace exp_log_detail;
  const double l = log2NonNegative(absFloat(x));
  return select(maskOf(x < 0.0f), kNaNF, float(l));
}

// pow(x, e), special values as std::pow (see the header comment).
[[gnu::always_inline]] inline float powLane(float x, float e) {
  using namespace exp_log_detail;
  const float a = absFloat(x);
  const float magnitude = exp2ReducedToFloat(clampExp2Argument(double(e) * log2NonNegative(a)));
  // 0 * inf = NaN above only for e = 0 or (|x| = 1, e = +-inf), both selected to 1 here.
  float result = select(maskOf((e == 0.0f) | (a == 1.0f)), 1.0f, magnitude);

  // Negative bases: the sign of odd integer exponents, NaN for non-integer
  // finite exponents. Every float with |e| >= 2^24 is an even integer (and
  // +-inf counts as one, C99 F.9.4.4), every one in [2^23, 2^24) an integer;
  // below 2^23, |e| + 2^23 has spacing 1, so it equals |e| + 2^23 exactly iff
  // |e| is an integer. An integer below 2^24 is odd iff half of it (exact) is
  // not an integer.
  const float absExponent = absFloat(e);
  const bool below23 = absExponent < 0x1p23f;
  const bool integer23 = below23 & ((absExponent + 0x1p23f) - 0x1p23f == absExponent);
  const bool isInteger = (absExponent >= 0x1p23f) | integer23;  // NaN: neither
  const float halfExponent = absExponent * 0.5f;
  const bool halfInteger = (halfExponent >= 0x1p23f) | ((halfExponent + 0x1p23f) - 0x1p23f == halfExponent);
  const bool isOdd = isInteger & (absExponent < 0x1p24f) & !halfInteger;
  const bool negativeBase = (std::bit_cast<std::uint32_t>(x) >> 31) != 0;  // -0 included
  result = select(maskOf(negativeBase & isOdd), -result, result);
  const bool finiteNegative = (x < 0.0f) & (x > -kInfF);
  return select(maskOf(finiteNegative & !isInteger), kNaNF, result);
}

// pow(x, e) for the lighting's domain only: x >= 0 finite (a clamped
// cosine, at most 1 plus rounding), e >= 0 finite (a validated shininess or
// spot exponent). There it returns exactly powLane's bits (the same
// operations on the same values: tested) without the selects for negative,
// infinite and NaN inputs, which cost the lighting's packet 15 % (measured).
// pow(0, 0) = pow(x, 0) = 1, pow(0, e > 0) = 0, pow(1, e) = 1.
[[gnu::always_inline]] inline float powUnitBaseLane(float x, float e) {
  using namespace exp_log_detail;
  const LaneMask32 positive = maskOf(x > 0.0f);
  const double l = log2Positive(double(select(positive, x, 1.0f)));
  const float magnitude = exp2ReducedToFloat(clampExp2Argument(double(e) * l));
  return select(maskOf(e == 0.0f), 1.0f, select(positive, magnitude, 0.0f));
}


// pow(x, n) for a whole exponent n in [0, kMaxWholeExponent] (every
// shininess and spot exponent a scene is likely to use: 64, 128, 1e5 ...),
// x >= 0 finite: binary exponentiation in double, rounded to float once.
// Its result is within 0.5 + 2^-10 ULP of exact, closer than powLane's 1.5:
// each of the at most 2 * 17 multiplications rounds with relative error
// 2^-53 and squaring doubles an error, so the double value carries at most
// (n + popcount(n)) 2^-53 < 2^-35 relative, far below a float ULP (2^-24);
// intermediate values below double's normal range only occur when the
// result is below 2^-1021, which rounds to float 0 either way. It is also
// about 5x cheaper per lane than powLane (lanes.h, lanesPowUniformExponent,
// measured with bench/pow_bench.cpp): up to 34 double multiplications
// instead of a double log2 with a division, two polynomials and the
// reduction. The multiplications depend only on n, which is the same for
// every lane of a draw, so the loop below is the same on every target and
// the result the same bits.
inline constexpr float kMaxWholeExponent = 131072.0f;  // 2^17

// Whether e takes powWholeExponentLane: a whole number in [0, kMaxWholeExponent] (NaN: no).
[[gnu::always_inline]] inline bool isWholeExponent(float e) {
  return e >= 0.0f && e <= kMaxWholeExponent && float(std::uint32_t(e)) == e;
}

// x^n by squaring: result *= x^(2^i) for each set bit i of n, lowest first.
// Generic over double and vectors of double (lanes.h), one sequence of
// multiplications for both.
template <class D>
[[gnu::always_inline]] inline D powWholeDouble(D base, std::uint32_t n) {
  D result = D{} + 1.0;  // 1 in every lane
  while (n != 0) {
    if (n & 1u) result = result * base;
    n >>= 1;
    if (n != 0) base = base * base;
  }
  return result;
}

[[gnu::always_inline]] inline float powWholeExponentLane(float x, std::uint32_t n) {
  return float(powWholeDouble(double(x), n));
}

// The lighting's pow with a per-draw exponent e (shininess, spot exponent)
// on its domain (x >= 0 finite, e >= 0 finite): the whole-exponent kernel
// when e is a whole number up to kMaxWholeExponent, powUnitBaseLane
// otherwise. pow(0, 0) = pow(x, 0) = 1, pow(0, e > 0) = 0, pow(1, e) = 1.
[[gnu::always_inline]] inline float powUniformExponentLane(float x, float e) {
  return isWholeExponent(e) ? powWholeExponentLane(x, std::uint32_t(e)) : powUnitBaseLane(x, e);
}

}  // namespace tessera::raster
