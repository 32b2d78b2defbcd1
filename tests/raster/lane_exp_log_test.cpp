// lane_exp_log_test.cpp — pins raster/lane_exp_log.h: the error bound of
// powLane / exp2Lane / log2Lane / powWholeExponentLane against glibc's
// double-precision functions,
// every special value against std::pow, no NaN or Inf over the lighting's
// domain, and FloatLanes (and the kernel vectorized for SSE4.2, AVX2 and
// AVX-512 where this CPU has them) bit-identical to the scalar call.
#include "raster/lane_exp_log.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "raster/lanes.h"
#include "tests/raster/target_variants.h"

namespace tessera::raster {
namespace {

using tessera::testing::targetVariants;

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kMinDenormal = std::numeric_limits<float>::denorm_min();

// The error bound the header states, against the exact value: 0.5 ULP of
// the final rounding plus 2^-13 ULP for the double-precision kernel (its
// relative error is under 2^-37; a float ULP is at least 2^-24 relative).
// The reference (glibc's double pow, < 1 ULP of double) adds ~2^-29 ULP.
constexpr double kMaxUlpFromExact = 0.5 + 0x1p-12;
// pow's bound (raster/lane_exp_log.h): its last step, 2^r, runs in float, so
// the float rounding of r (2^-26 absolute), the polynomial (2^-26.8) and the
// Horner roundings add to the final rounding: at most 1.5 ULP from exact,
// and 2 ULP from the reference rounded to float.
constexpr double kPowMaxUlpFromExact = 1.5;
constexpr std::int64_t kPowMaxUlpFromRounded = 2;

// Size of one float ULP at the exact value v >= 0 (denormal spacing below 2^-126).
double ulpAt(double v) {
  if (v < 0x1p-126) return 0x1p-149;
  int exponent = 0;
  std::frexp(v, &exponent);  // v = m * 2^exponent, m in [0.5, 1)
  return std::ldexp(1.0, exponent - 24);
}

// Distance in ULPs between two floats (ordered by their patterns, across signs).
std::int64_t ulpDistance(float a, float b) {
  auto ordered = [](float f) {
    const auto bits = std::int64_t(std::bit_cast<std::uint32_t>(f));
    return bits & 0x80000000 ? 0x80000000 - bits : bits;
  };
  const std::int64_t d = ordered(a) - ordered(b);
  return d < 0 ? -d : d;
}

// Worst case of one function against its double reference over many inputs.
struct ErrorStats {
  double maxUlpFromExact = 0.0;  // |result - exact| in ULPs of the exact value
  std::int64_t maxUlpFromRounded = 0;  // ULP distance to the reference rounded to float
  long long oneUlpCount = 0, samples = 0;
  float worstX = 0.0f, worstE = 0.0f;

  void add(float result, double exact, float x, float e) {
    ++samples;
    const double err = std::fabs(double(result) - exact) / ulpAt(std::fabs(exact));
    if (err > maxUlpFromExact) {
      maxUlpFromExact = err;
      worstX = x;
      worstE = e;
    }
    const std::int64_t d = ulpDistance(result, float(exact));
    if (d > maxUlpFromRounded) maxUlpFromRounded = d;
    if (d == 1) ++oneUlpCount;
  }
};

void expectWithinBound(const ErrorStats& s, double maxUlpFromExact = kMaxUlpFromExact,
                       std::int64_t maxUlpFromRounded = 1) {
  EXPECT_LE(s.maxUlpFromExact, maxUlpFromExact) << "worst at x = " << s.worstX << " (" << std::hexfloat << s.worstX
                                                << std::defaultfloat << "), e = " << s.worstE;
  EXPECT_LE(s.maxUlpFromRounded, maxUlpFromRounded);
  ::testing::Test::RecordProperty("max_ulp_from_exact", std::to_string(s.maxUlpFromExact));
  std::printf("  %lld samples: max %.9f ULP from exact (at x = %a, e = %a), %lld one-ULP differences\n", s.samples,
              s.maxUlpFromExact, double(s.worstX), double(s.worstE), s.oneUlpCount);
}

void addPow(ErrorStats& s, float x, float e) { s.add(powLane(x, e), std::pow(double(x), double(e)), x, e); }

// Bases in [0, 1]: every binade from the smallest denormal up (random
// mantissas), the top of [0, 1] at the finest spacing (1 - k 2^-24), and 1.
std::vector<float> sweepBases(std::mt19937& rng) {
  std::vector<float> bases{0.0f, kMinDenormal, 0x1p-126f, 1.0f, std::nextafter(1.0f, 0.0f)};
  std::uniform_int_distribution<std::uint32_t> mantissa(0, (1u << 23) - 1);
  for (std::uint32_t field = 0; field < 127; ++field)
    for (int i = 0; i < 6; ++i) bases.push_back(std::bit_cast<float>((field << 23) | mantissa(rng)));
  for (int k = 1; k <= 256; ++k) bases.push_back(1.0f - float(k) * 0x1p-24f);
  for (int k = 1; k <= 64; ++k) bases.push_back(1.0f - float(k) * 0x1p-16f);
  return bases;
}

// Exponents in [0, 1e5]: log-spaced from 1e-7 (dense in the shininess
// range), small integers, and the end point.
std::vector<float> sweepExponents() {
  std::vector<float> exponents{0.0f, 1e5f, kMinDenormal, 0.5f};
  for (int i = 0; i <= 1200; ++i) exponents.push_back(float(1e-7 * std::pow(1e12, i / 1200.0)));
  for (int i = 1; i <= 128; ++i) exponents.push_back(float(i));
  return exponents;
}

TEST(LaneExpLogPow, WithinBoundOverTheLightingDomain) {
  std::mt19937 rng(7);
  ErrorStats stats;
  for (float x : sweepBases(rng))
    for (float e : sweepExponents()) addPow(stats, x, e);
  // Random pairs over the whole domain, base log-uniform down to the denormals.
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 400000; ++i) {
    const float x = float(std::exp2(-150.0 * u(rng) * u(rng)));
    const float e = float(std::pow(10.0, 5.0 * u(rng)) * u(rng));
    addPow(stats, x, e);
  }
  expectWithinBound(stats, kPowMaxUlpFromExact, kPowMaxUlpFromRounded);
}

// The hard regions: base next to 1 with a huge exponent (e * log2 x tiny,
// any error in log2 x is multiplied by e), and results at the underflow
// thresholds, where |e log2 x| is largest and the result turns denormal.
TEST(LaneExpLogPow, WithinBoundInTheHardRegions) {
  ErrorStats nearOne, nearUnderflow;
  addPow(nearOne, 1.0f - 0x1p-24f, 1e5f);
  EXPECT_NEAR(powLane(1.0f - 0x1p-24f, 1e5f), 0.99405f, 1e-5f);
  for (int k = 1; k <= 512; ++k)
    for (int j = 0; j <= 200; ++j) addPow(nearOne, 1.0f - float(k) * 0x1p-24f, float(1e5 * std::pow(1e-4, j / 200.0)));

  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < 300000; ++i) {
    // Aim e * log2 x at [-151, -124]: around 2^-126 (normal/denormal) and 2^-149 (the last denormal).
    const float x = float(std::exp2(-24.0 * u(rng)));
    if (!(x < 1.0f)) continue;
    const double target = -151.0 + 27.0 * u(rng);
    const float e = float(target / std::log2(double(x)));
    if (!(e <= 1e5f)) continue;
    addPow(nearUnderflow, x, e);
  }
  expectWithinBound(nearOne, kPowMaxUlpFromExact, kPowMaxUlpFromRounded);
  expectWithinBound(nearUnderflow, kPowMaxUlpFromExact, kPowMaxUlpFromRounded);
}

// The lighting's pow (powUnitBaseLane, without the selects for negative,
// infinite and NaN inputs) gives powLane's bits wherever the lighting calls
// it: base >= 0 finite (including slightly above 1, a rounded cosine),
// exponent >= 0 finite.
TEST(LaneExpLogPow, UnitBaseVariantHasTheSameBitsOnTheLightingDomain) {
  std::mt19937 rng(13);
  std::vector<float> bases = sweepBases(rng);
  bases.push_back(std::nextafter(1.0f, 2.0f));
  bases.push_back(1.0f + 0x1p-22f);
  std::size_t compared = 0;
  for (float x : bases)
    for (float e : sweepExponents()) {
      ASSERT_EQ(std::bit_cast<std::uint32_t>(powUnitBaseLane(x, e)), std::bit_cast<std::uint32_t>(powLane(x, e)))
          << "pow(" << x << ", " << e << ")";
      ++compared;
    }
  EXPECT_GT(compared, std::size_t(1000000));
  EXPECT_EQ(powUnitBaseLane(0.0f, 0.0f), 1.0f);
  EXPECT_EQ(powUnitBaseLane(0.0f, 64.0f), 0.0f);
  EXPECT_EQ(powUnitBaseLane(1.0f, 1e5f), 1.0f);
  // Lane-wise as well, at both packet widths.
  WideFloatLanes x, e;
  for (int l = 0; l < kWideLanes; ++l) x[l] = float(l) / 15.0f, e[l] = float(l) * 8.0f;
  const WideFloatLanes wide = lanesPowUnitBase(x, e);
  for (int l = 0; l < kWideLanes; ++l) EXPECT_EQ(wide[l], powLane(x[l], e[l]));
}

TEST(LaneExpLogPow, NeverNaNOrInfOverTheLightingDomain) {
  std::mt19937 rng(3);
  std::uniform_int_distribution<std::uint32_t> basePattern(0, std::bit_cast<std::uint32_t>(1.0f));
  std::uniform_int_distribution<std::uint32_t> exponentPattern(0, std::bit_cast<std::uint32_t>(1e5f));
  for (int i = 0; i < 300000; ++i) {
    // Uniform over the float patterns: every binade of both ranges equally often.
    const float x = std::bit_cast<float>(basePattern(rng));
    const float e = std::bit_cast<float>(exponentPattern(rng));
    const float r = powLane(x, e);
    ASSERT_TRUE(r >= 0.0f && r <= 1.0f) << "pow(" << x << ", " << e << ") = " << r;
  }
  for (float x : {0.0f, kMinDenormal, 0x1p-126f, 0.5f, 1.0f - 0x1p-24f, 1.0f})
    for (float e : {0.0f, kMinDenormal, 1e-30f, 1.0f, 128.0f, 1e5f}) {
      const float r = powLane(x, e);
      EXPECT_TRUE(r >= 0.0f && r <= 1.0f) << "pow(" << x << ", " << e << ") = " << r;
    }
}

TEST(LaneExpLogPow, ExactCases) {
  EXPECT_EQ(powLane(0.0f, 0.0f), 1.0f);
  EXPECT_EQ(powLane(0.0f, 1.0f), 0.0f);
  EXPECT_EQ(powLane(0.0f, 1e5f), 0.0f);
  EXPECT_EQ(powLane(0.0f, kMinDenormal), 0.0f);
  EXPECT_EQ(powLane(kMinDenormal, 0.0f), 1.0f);
  EXPECT_EQ(powLane(0.3f, 0.0f), 1.0f);
  EXPECT_EQ(powLane(1.0f, 1e5f), 1.0f);
  EXPECT_EQ(powLane(1.0f, 0.0f), 1.0f);
  EXPECT_EQ(powLane(1.0f, kNaN), 1.0f);
  EXPECT_EQ(powLane(kNaN, 0.0f), 1.0f);
  EXPECT_EQ(powLane(0.5f, 2.0f), 0.25f);
  EXPECT_EQ(powLane(0.5f, 149.0f), kMinDenormal);
  EXPECT_EQ(powLane(0.5f, 150.0f), 0.0f);  // 2^-150: the tie between 0 and 2^-149, to even
  EXPECT_EQ(powLane(0.5f, 151.0f), 0.0f);
  EXPECT_EQ(powLane(kMinDenormal, 1.0f), kMinDenormal);
  EXPECT_EQ(powLane(0.25f, 0.5f), 0.5f);
  EXPECT_EQ(powLane(2.0f, 10.0f), 1024.0f);
}

// Every special input of C99 F.9.4.4 (and finite neighbours): the same
// class as std::pow (NaN, or the same zero/infinity with its sign), and
// finite non-zero results within kPowMaxUlpFromRounded of it.
TEST(LaneExpLogPow, SpecialValuesAsStdPow) {
  const float values[] = {0.0f,  -0.0f, kMinDenormal, -kMinDenormal, 0.5f,     -0.5f, 1.0f,         -1.0f,
                          2.0f,  -2.0f, 3.0f,         -3.0f,         1e30f,    -1e30f, kInf,        -kInf,
                          kNaN,  0.25f, 1e5f,         -1e5f,         16777216.0f, 16777215.0f, -16777215.0f,
                          1e20f, -1e20f, 0.1f,        -0.1f,         127.0f,   -149.0f, 200.0f,     -200.0f};
  for (float x : values)
    for (float e : values) {
      const float got = powLane(x, e);
      const float want = float(std::pow(double(x), double(e)));
      if (std::isnan(want)) {
        EXPECT_TRUE(std::isnan(got)) << "pow(" << x << ", " << e << ") = " << got << ", std::pow: NaN";
      } else if (want == 0.0f || std::isinf(want)) {
        EXPECT_EQ(std::bit_cast<std::uint32_t>(got), std::bit_cast<std::uint32_t>(want))
            << "pow(" << x << ", " << e << ") = " << got << ", std::pow: " << want;
      } else {
        EXPECT_LE(ulpDistance(got, want), kPowMaxUlpFromRounded)
            << "pow(" << x << ", " << e << ") = " << got << ", std::pow: " << want;
      }
    }
}

TEST(LaneExpLogExp2, WithinBoundAndSpecialValues) {
  ErrorStats stats;
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-152.0f, 128.0f);  // 2^y finite
  for (int i = 0; i < 200000; ++i) {
    const float y = u(rng);
    stats.add(exp2Lane(y), std::exp2(double(y)), y, 0.0f);
  }
  for (int n = -149; n <= 127; ++n) EXPECT_EQ(exp2Lane(float(n)), std::ldexp(1.0f, n));
  expectWithinBound(stats);
  EXPECT_EQ(exp2Lane(-kInf), 0.0f);
  EXPECT_EQ(exp2Lane(kInf), kInf);
  EXPECT_EQ(exp2Lane(128.0f), kInf);
  EXPECT_EQ(exp2Lane(-1e30f), 0.0f);
  EXPECT_TRUE(std::isnan(exp2Lane(kNaN)));
}

TEST(LaneExpLogLog2, WithinBoundAndSpecialValues) {
  ErrorStats stats;
  std::mt19937 rng(9);
  std::uniform_int_distribution<std::uint32_t> pattern(1, std::bit_cast<std::uint32_t>(kInf) - 1);
  for (int i = 0; i < 200000; ++i) {
    const float x = std::bit_cast<float>(pattern(rng));  // every positive finite float, denormals included
    stats.add(log2Lane(x), std::log2(double(x)), x, 0.0f);
  }
  for (int k = 1; k <= 4096; ++k) {  // next to 1, where log2 x -> 0 and only a relative bound helps
    stats.add(log2Lane(1.0f - float(k) * 0x1p-24f), std::log2(double(1.0f - float(k) * 0x1p-24f)), 0.0f, 0.0f);
    stats.add(log2Lane(1.0f + float(k) * 0x1p-23f), std::log2(double(1.0f + float(k) * 0x1p-23f)), 0.0f, 0.0f);
  }
  expectWithinBound(stats);
  for (int n = -149; n <= 127; ++n) EXPECT_EQ(log2Lane(std::ldexp(1.0f, n)), float(n));
  EXPECT_EQ(log2Lane(0.0f), -kInf);
  EXPECT_EQ(log2Lane(-0.0f), -kInf);
  EXPECT_EQ(log2Lane(kInf), kInf);
  EXPECT_TRUE(std::isnan(log2Lane(-1.0f)));
  EXPECT_TRUE(std::isnan(log2Lane(-kInf)));
  EXPECT_TRUE(std::isnan(log2Lane(kNaN)));
}

// The per-lane loop compiled for each instruction set the per-ISA kernels
// will use: GCC vectorizes it there (checked with -fopt-info-vec), so these
// are the vector code paths, not the scalar one.
using PowLanesFn = void (*)(const float*, const float*, float*);
template <int kN>
[[gnu::always_inline]] inline void powLoop(const float* x, const float* e, float* r) {
  for (int i = 0; i < kN; ++i) r[i] = powLane(x[i], e[i]);
}
void powDefault(const float* x, const float* e, float* r) {
  FloatLanes a, b;
  std::memcpy(&a.v, x, sizeof a.v);
  std::memcpy(&b.v, e, sizeof b.v);
  const FloatLanes p = lanesPow(a, b);
  std::memcpy(r, &p.v, sizeof p.v);
}
[[gnu::target("sse4.2")]] void powSse42(const float* x, const float* e, float* r) { powLoop<kLanes>(x, e, r); }
[[gnu::target("avx2")]] void powAvx2(const float* x, const float* e, float* r) { powLoop<kLanes>(x, e, r); }
[[gnu::target("avx512f,avx512vl,avx512dq")]] void powAvx512(const float* x, const float* e, float* r) {
  powLoop<kLanes>(x, e, r);
}

TEST(LaneExpLogPow, LanesBitIdenticalToScalarOnEveryInstructionSet) {
  const auto variants = targetVariants<PowLanesFn>(powDefault, powSse42, powAvx2, powAvx512);
  std::mt19937 rng(13);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::uniform_int_distribution<std::uint32_t> anyPattern;
  const float specials[] = {0.0f, -0.0f, 1.0f, -1.0f, kInf, -kInf, kNaN, kMinDenormal, 3.0f, -0.5f, 1e5f};
  for (const auto& v : variants) {
    if (!v.supported) {
      std::printf("  %s: not supported by this CPU, skipped\n", v.name);
      continue;
    }
    for (int packet = 0; packet < 20000; ++packet) {
      alignas(32) float x[kLanes], e[kLanes], r[kLanes];
      for (int i = 0; i < kLanes; ++i) {
        switch (packet % 4) {
          case 0: x[i] = unit(rng), e[i] = 1e5f * unit(rng) * unit(rng) * unit(rng); break;  // the lighting's domain
          case 1: x[i] = 1.0f - 0x1p-24f * float(1 + int(64 * unit(rng))), e[i] = 1e5f * unit(rng); break;
          case 2: x[i] = std::bit_cast<float>(anyPattern(rng)), e[i] = std::bit_cast<float>(anyPattern(rng)); break;
          default: x[i] = specials[rng() % 11], e[i] = specials[rng() % 11]; break;
        }
      }
      v.fn(x, e, r);
      for (int i = 0; i < kLanes; ++i) {
        const float scalar = powLane(x[i], e[i]);
        if (std::isnan(scalar)) {
          ASSERT_TRUE(std::isnan(r[i])) << v.name << ": pow(" << x[i] << ", " << e[i] << ")";
        } else {
          ASSERT_EQ(std::bit_cast<std::uint32_t>(r[i]), std::bit_cast<std::uint32_t>(scalar))
              << v.name << ": pow(" << x[i] << ", " << e[i] << ") lane " << r[i] << " scalar " << scalar;
        }
      }
    }
  }
  // exp2 and log2 through FloatLanes as well.
  FloatLanes y, x;
  for (int i = 0; i < kLanes; ++i) y[i] = -150.0f + 40.0f * float(i), x[i] = std::ldexp(0.7f, -20 * i);
  const FloatLanes ey = lanesExp2(y), lx = lanesLog2(x);
  for (int i = 0; i < kLanes; ++i) {
    EXPECT_EQ(std::bit_cast<std::uint32_t>(ey[i]), std::bit_cast<std::uint32_t>(exp2Lane(y[i])));
    EXPECT_EQ(std::bit_cast<std::uint32_t>(lx[i]), std::bit_cast<std::uint32_t>(log2Lane(x[i])));
  }
}

// The lighting's pow with a per-draw exponent: whole exponents up to
// kMaxWholeExponent take binary exponentiation in double, whose bound
// (lane_exp_log.h) is 0.5 + 2^-10 ULP from exact: tighter than powLane's.
constexpr double kWholePowMaxUlpFromExact = 0.5 + 0x1p-10;

std::vector<std::uint32_t> wholeExponents() {
  std::vector<std::uint32_t> n;
  for (std::uint32_t i = 0; i <= 200; ++i) n.push_back(i);
  for (std::uint32_t i : {255u, 256u, 257u, 1000u, 1023u, 4096u, 10000u, 65535u, 65536u, 99999u, 100000u, 131071u, 131072u})
    n.push_back(i);
  return n;
}

TEST(LaneExpLogWholePow, WithinBoundOverTheLightingDomain) {
  std::mt19937 rng(29);
  std::vector<float> bases = sweepBases(rng);
  bases.push_back(std::nextafter(1.0f, 2.0f));  // a cosine rounded above 1
  ErrorStats stats;
  for (float x : bases)
    for (std::uint32_t n : wholeExponents()) {
      const float e = float(n);
      ASSERT_TRUE(isWholeExponent(e)) << e;
      const float got = powWholeExponentLane(x, n);
      ASSERT_TRUE(std::isfinite(got) && got >= 0.0f) << "pow(" << x << ", " << n << ") = " << got;
      stats.add(got, std::pow(double(x), double(e)), x, e);
    }
  EXPECT_GT(stats.samples, 100000);
  expectWithinBound(stats, kWholePowMaxUlpFromExact, 1);
  // The special values of std::pow on this domain.
  EXPECT_EQ(powWholeExponentLane(0.0f, 0), 1.0f);
  EXPECT_EQ(powWholeExponentLane(0.0f, 64), 0.0f);
  EXPECT_EQ(powWholeExponentLane(1.0f, 131072), 1.0f);
  EXPECT_EQ(powWholeExponentLane(0.5f, 149), 0x1p-149f);  // the smallest denormal, exactly
  EXPECT_EQ(powWholeExponentLane(0.5f, 151), 0.0f);       // 2^-151 rounds to 0
}

TEST(LaneExpLogWholePow, UniformExponentPicksTheKernelByTheExponent) {
  // Whole exponents in range take the squaring kernel; fractional ones, and
  // whole ones beyond 2^17, the general kernel (its bits exactly).
  EXPECT_TRUE(isWholeExponent(0.0f));
  EXPECT_TRUE(isWholeExponent(64.0f));
  EXPECT_TRUE(isWholeExponent(kMaxWholeExponent));
  EXPECT_FALSE(isWholeExponent(64.5f));
  EXPECT_FALSE(isWholeExponent(0x1p-20f));
  EXPECT_FALSE(isWholeExponent(std::nextafter(kMaxWholeExponent, kInf)));
  EXPECT_FALSE(isWholeExponent(1e6f));
  EXPECT_FALSE(isWholeExponent(kNaN));
  EXPECT_FALSE(isWholeExponent(-1.0f));
  std::mt19937 rng(31);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int i = 0; i < 20000; ++i) {
    const float x = unit(rng);
    const float whole = float(int(200 * unit(rng)));
    const float fractional = whole + 0.25f;
    EXPECT_EQ(std::bit_cast<std::uint32_t>(powUniformExponentLane(x, whole)),
              std::bit_cast<std::uint32_t>(powWholeExponentLane(x, std::uint32_t(whole))));
    EXPECT_EQ(std::bit_cast<std::uint32_t>(powUniformExponentLane(x, fractional)),
              std::bit_cast<std::uint32_t>(powUnitBaseLane(x, fractional)));
    EXPECT_EQ(std::bit_cast<std::uint32_t>(powUniformExponentLane(x, 2e5f)),
              std::bit_cast<std::uint32_t>(powUnitBaseLane(x, 2e5f)));
  }
}

// Packets of 8 and 16 lanes, compiled for every instruction set this CPU
// has, give the scalar kernel's bits lane for lane.
template <int N>
[[gnu::always_inline]] inline void uniformPowLoop(const float* x, float e, float* r) {
  BasicFloatLanes<N> a;
  std::memcpy(&a.v, x, sizeof a.v);
  const BasicFloatLanes<N> p = lanesPowUniformExponent(a, e);
  std::memcpy(r, &p.v, sizeof p.v);
}
using UniformPowFn = void (*)(const float*, float, float*);
void uniformPowDefault(const float* x, float e, float* r) {
  uniformPowLoop<kLanes>(x, e, r);
  uniformPowLoop<kLanes>(x + kLanes, e, r + kLanes);
}
[[gnu::target("sse4.2")]] void uniformPowSse42(const float* x, float e, float* r) { uniformPowLoop<kWideLanes>(x, e, r); }
[[gnu::target("avx2")]] void uniformPowAvx2(const float* x, float e, float* r) { uniformPowLoop<kWideLanes>(x, e, r); }
[[gnu::target("avx512f,avx512vl,avx512dq")]] void uniformPowAvx512(const float* x, float e, float* r) {
  uniformPowLoop<kWideLanes>(x, e, r);
}

TEST(LaneExpLogWholePow, LanesBitIdenticalToScalarOnEveryInstructionSet) {
  const auto variants =
      targetVariants<UniformPowFn>(uniformPowDefault, uniformPowSse42, uniformPowAvx2, uniformPowAvx512);
  std::mt19937 rng(37);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const float exponents[] = {0.0f, 1.0f, 5.0f, 64.0f, 128.0f, 1000.0f, 100000.0f, 12.8f, 0.5f};
  for (const auto& v : variants) {
    if (!v.supported) {
      std::printf("  %s: not supported by this CPU, skipped\n", v.name);
      continue;
    }
    for (int packet = 0; packet < 5000; ++packet) {
      alignas(64) float x[kWideLanes], r[kWideLanes];
      for (int i = 0; i < kWideLanes; ++i) x[i] = packet % 2 ? unit(rng) : 1.0f - 0x1p-24f * float(int(512 * unit(rng)));
      x[0] = 0.0f;
      const float e = exponents[packet % 9];
      v.fn(x, e, r);
      for (int i = 0; i < kWideLanes; ++i) {
        ASSERT_EQ(std::bit_cast<std::uint32_t>(r[i]), std::bit_cast<std::uint32_t>(powUniformExponentLane(x[i], e)))
            << v.name << ": pow(" << x[i] << ", " << e << ")";
      }
    }
  }
}

}  // namespace
}  // namespace tessera::raster
