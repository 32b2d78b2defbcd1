// lane_fast_math_test.cpp — pins raster/lane_fast_math.h: the error bound
// each fast-tier kernel states (fastRsqrtLane, fastReciprocalLane,
// powFastWhole) against double-precision references, at every float of one
// octave pair and per binade down to the denormals, the special values, which
// exponents take which kernel, and packets of 8 and 16 lanes, compiled for
// SSE4.2, AVX2 and AVX-512 where this CPU has them, bit-identical to the
// scalar call.
#include "raster/lane_fast_math.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "raster/lanes.h"
#include "tests/raster/target_variants.h"

namespace tessera::raster {
namespace {

using tessera::testing::targetVariants;

constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// The bounds stated in raster/lane_fast_math.h.
constexpr double kRsqrtMaxRelativeError = 7.3e-7;
constexpr double kReciprocalMaxRelativeError = 1.52e-6;

double relativeError(float got, double exact) { return std::fabs(double(got) - exact) / exact; }

// Every float of [1, 4): the kernel commutes with x -> 4x, so this is every
// normal input (the next test checks the commutation and the scaled tails).
template <class Fn>
double worstOverOctavePair(Fn relative, float* worstAt) {
  double worst = 0.0;
  for (std::uint32_t b = std::bit_cast<std::uint32_t>(1.0f); b < std::bit_cast<std::uint32_t>(4.0f); ++b) {
    const float x = std::bit_cast<float>(b);
    const double e = relative(x);
    if (e > worst) worst = e, *worstAt = x;
  }
  return worst;
}

// The published first step alone (Moroz et al. 2018, as lane_fast_math.h
// cites it): its worst relative error is 6.50196699e-4. Written out here
// from the constants so that a wrong constant shows up as this bound, not
// only as the final one.
TEST(FastMathRsqrt, FirstStepMatchesThePublishedBound) {
  using namespace fast_math_detail;
  float at = 0.0f;
  const double worst = worstOverOctavePair(
      [](float x) {
        float y = std::bit_cast<float>(kRsqrtMagic - (std::bit_cast<std::uint32_t>(x) >> 1));
        y = (kRsqrtK1 * y) * (kRsqrtK2 - (x * y) * y);
        return relativeError(y, 1.0 / std::sqrt(double(x)));
      },
      &at);
  EXPECT_NEAR(worst, 6.50196699e-4, 2e-7) << "at " << at;
}

TEST(FastMathRsqrt, ExhaustiveOverOneOctavePairWithinBound) {
  float at = 0.0f;
  const double worst = worstOverOctavePair(
      [](float x) { return relativeError(fastRsqrtLane(x), 1.0 / std::sqrt(double(x))); }, &at);
  std::printf("  fastRsqrt: worst relative error %.4g (2^%.2f) at %a\n", worst, std::log2(worst), double(at));
  EXPECT_LE(worst, kRsqrtMaxRelativeError) << "at " << at;
  // The header's measured worst, 7.26e-7: a change to the kernel must update the documented figure.
  EXPECT_GT(worst, 7.2e-7);
}

// Every binade from the smallest denormal to the largest float (2048 points
// each, and the binade's ends), and the exact commutation with x -> 4x.
TEST(FastMathRsqrt, EveryBinadeAndTheDenormalsWithinBound) {
  std::vector<float> xs = {std::numeric_limits<float>::denorm_min(), std::numeric_limits<float>::min(),
                           std::numeric_limits<float>::max(), 0x1p-64f, std::nextafter(0x1p-64f, 0.0f),
                           1e-30f, 1e30f};
  for (int k = -149; k <= 127; ++k)
    for (int i = 0; i < 2048; ++i) {
      const float x = std::ldexp(1.0f + float(i) / 2048.0f, k);
      if (x > 0.0f && x < kInf) xs.push_back(x);
    }
  for (float x : xs) {
    const float got = fastRsqrtLane(x);
    ASSERT_LE(relativeError(got, 1.0 / std::sqrt(double(x))), kRsqrtMaxRelativeError) << "x = " << x;
    if (x >= 0x1p-64f && x <= 0x1p125f) {
      ASSERT_EQ(fastRsqrtLane(4.0f * x), got * 0.5f) << "x = " << x;  // the octave pair covers every normal input
    }
  }
}

TEST(FastMathRsqrt, SpecialValues) {
  EXPECT_EQ(fastRsqrtLane(kInf), 0.0f);
  EXPECT_EQ(fastRsqrtLane(kNaN), 0.0f);
  // +0: a large finite value, never inf or NaN (the callers' guards select 0 there).
  EXPECT_TRUE(std::isfinite(fastRsqrtLane(0.0f)));
  EXPECT_GT(fastRsqrtLane(0.0f), 1e28f);
  EXPECT_EQ(fastRsqrtLane(1.0f), 1.0f);
}

TEST(FastMathReciprocal, ExhaustiveOverOneOctavePairWithinBound) {
  float at = 0.0f;
  const double worst =
      worstOverOctavePair([](float x) { return relativeError(fastReciprocalLane(x), 1.0 / double(x)); }, &at);
  std::printf("  fastReciprocal: worst relative error %.4g (2^%.2f) at %a\n", worst, std::log2(worst), double(at));
  EXPECT_LE(worst, kReciprocalMaxRelativeError) << "at " << at;
  EXPECT_GT(worst, 1.49e-6);  // the header's measured 1.50e-6
}

// The attenuation's domain: [1e-30, FLT_MAX] and +inf. Relative bound while
// 1/x is normal; 2^-149 absolute where it is a denormal.
TEST(FastMathReciprocal, AttenuationDomainWithinBound) {
  for (int k = -100; k <= 127; ++k)
    for (int i = 0; i < 2048; ++i) {
      const float x = std::ldexp(1.0f + float(i) / 2048.0f, k);
      if (!(x < kInf)) continue;
      const double exact = 1.0 / double(x);
      const float got = fastReciprocalLane(x);
      ASSERT_TRUE(std::isfinite(got)) << x;
      ASSERT_LE(std::fabs(double(got) - exact), kReciprocalMaxRelativeError * exact + 0x1p-149) << "x = " << x;
    }
  const float clamp = 1e-30f;  // kMinAttenuationDenominator (shading/lighting.h, G4)
  EXPECT_LE(relativeError(fastReciprocalLane(clamp), 1.0 / double(clamp)), kReciprocalMaxRelativeError);
  EXPECT_EQ(fastReciprocalLane(kInf), 0.0f);
  EXPECT_GE(fastReciprocalLane(std::numeric_limits<float>::max()), 0.0f);
}

// x^n by squaring in float: gamma_{n-1} relative (Higham 3.1) while x^n is
// normal, n 2^-149 absolute below.
double wholePowBound(double exact, std::uint32_t n) {
  const double gamma = n == 0 ? 0.0 : std::pow(1.0 + 0x1p-24, double(n - 1)) - 1.0;
  return gamma * exact * (1.0 + 1e-12) + double(n) * 0x1p-149;
}

std::vector<float> lightingBases(std::mt19937& rng) {
  std::vector<float> bases = {0.0f, 1.0f, std::nextafter(1.0f, 2.0f), 0.5f, 0x1p-20f, 0.999f};
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int i = 0; i < 4000; ++i) bases.push_back(unit(rng));
  for (int k = 1; k <= 4096; k += 3) bases.push_back(1.0f - 0x1p-24f * float(k));  // cosines near 1
  for (int k = 1; k <= 149; ++k) bases.push_back(std::ldexp(0.7f, -k));
  return bases;
}

std::vector<std::uint32_t> fastWholeExponents() {
  std::vector<std::uint32_t> n;
  for (std::uint32_t i = 0; i <= 130; ++i) n.push_back(i);
  for (std::uint32_t i : {255u, 256u, 257u, 511u, 512u, 640u, 1000u, 1023u, 1024u}) n.push_back(i);
  return n;
}

TEST(FastMathPow, WholeExponentsWithinBoundOverTheLightingDomain) {
  std::mt19937 rng(41);
  double worstRelative = 0.0;  // in units of gamma_{n-1}, for the printout
  int samples = 0;
  for (float x : lightingBases(rng))
    for (std::uint32_t n : fastWholeExponents()) {
      const float got = powFastWhole(x, n);
      const double exact = std::pow(double(x), double(n));
      ASSERT_TRUE(std::isfinite(got) && got >= 0.0f) << "pow(" << x << ", " << n << ") = " << got;
      ASSERT_LE(std::fabs(double(got) - exact), wholePowBound(exact, n)) << "pow(" << x << ", " << n << ")";
      if (n > 1 && exact >= 0x1p-126) {
        worstRelative = std::max(worstRelative, std::fabs(double(got) - exact) / exact / (double(n - 1) * 0x1p-24));
      }
      ++samples;
    }
  std::printf("  powFastWhole: %d samples, worst error %.3f gamma_{n-1}\n", samples, worstRelative);
  EXPECT_GT(samples, 700000);
  EXPECT_EQ(powFastWhole(0.0f, 0), 1.0f);
  EXPECT_EQ(powFastWhole(0.0f, 64), 0.0f);
  EXPECT_EQ(powFastWhole(1.0f, 1024), 1.0f);
  EXPECT_EQ(powFastWhole(0.5f, 149), 0x1p-149f);  // exact powers of two down to the smallest denormal
  EXPECT_EQ(powFastWhole(0.5f, 150), 0.0f);       // 2^-150 ties to even: 0
}

TEST(FastMathPow, UniformExponentPicksTheKernelByTheExponent) {
  EXPECT_TRUE(isFastWholeExponent(0.0f));
  EXPECT_TRUE(isFastWholeExponent(64.0f));
  EXPECT_TRUE(isFastWholeExponent(kMaxFastWholeExponent));
  EXPECT_FALSE(isFastWholeExponent(kMaxFastWholeExponent + 1.0f));
  EXPECT_FALSE(isFastWholeExponent(64.5f));
  EXPECT_FALSE(isFastWholeExponent(kNaN));
  std::mt19937 rng(43);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (int i = 0; i < 20000; ++i) {
    const float x = unit(rng);
    const float whole = float(int(1024 * unit(rng)));
    EXPECT_EQ(std::bit_cast<std::uint32_t>(lanesFastPowUniformExponent(x, whole)),
              std::bit_cast<std::uint32_t>(powFastWhole(x, std::uint32_t(whole))));
    // Fractional and large whole exponents: the exact tier's bits.
    for (float e : {whole + 0.25f, 2000.0f, 1e5f}) {
      EXPECT_EQ(std::bit_cast<std::uint32_t>(lanesFastPowUniformExponent(x, e)),
                std::bit_cast<std::uint32_t>(powUniformExponentLane(x, e)))
          << x << "^" << e;
    }
  }
}

// Packets of 16 lanes (8 for the default target, twice), compiled for every
// instruction set this CPU has: the scalar kernels' bits lane for lane.
template <int N>
[[gnu::always_inline]] inline void fastLoop(const float* x, float e, float* out) {
  BasicFloatLanes<N> a;
  std::memcpy(&a.v, x, sizeof a.v);
  const BasicFloatLanes<N> r = lanesFastRsqrt(a), q = lanesFastReciprocal(a), p = lanesFastPowUniformExponent(a, e);
  std::memcpy(out, &r.v, sizeof r.v);
  std::memcpy(out + 16, &q.v, sizeof q.v);
  std::memcpy(out + 32, &p.v, sizeof p.v);
}
using FastFn = void (*)(const float*, float, float*);
void fastDefault(const float* x, float e, float* out) {
  alignas(64) float low[48], high[48];
  fastLoop<kLanes>(x, e, low);
  fastLoop<kLanes>(x + kLanes, e, high);
  for (int part = 0; part < 3; ++part) {
    std::memcpy(out + 16 * part, low + 16 * part, kLanes * sizeof(float));
    std::memcpy(out + 16 * part + kLanes, high + 16 * part, kLanes * sizeof(float));
  }
}
[[gnu::target("sse4.2")]] void fastSse42(const float* x, float e, float* out) { fastLoop<kWideLanes>(x, e, out); }
[[gnu::target("avx2")]] void fastAvx2(const float* x, float e, float* out) { fastLoop<kWideLanes>(x, e, out); }
[[gnu::target("avx512f,avx512vl,avx512dq")]] void fastAvx512(const float* x, float e, float* out) {
  fastLoop<kWideLanes>(x, e, out);
}

TEST(FastMath, LanesBitIdenticalToScalarOnEveryInstructionSet) {
  const auto variants = targetVariants<FastFn>(fastDefault, fastSse42, fastAvx2, fastAvx512);
  std::mt19937 rng(47);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::uniform_int_distribution<std::uint32_t> positivePattern(0, 0x7f800000u);  // +0 .. +inf
  const float exponents[] = {0.0f, 1.0f, 5.0f, 64.0f, 128.0f, 1024.0f, 12.8f, 2000.0f};
  for (const auto& v : variants) {
    if (!v.supported) {
      std::printf("  %s: not supported by this CPU, skipped\n", v.name);
      continue;
    }
    for (int packet = 0; packet < 5000; ++packet) {
      alignas(64) float x[kWideLanes], out[48];
      for (int i = 0; i < kWideLanes; ++i) {
        x[i] = packet % 2 ? unit(rng) : std::bit_cast<float>(positivePattern(rng));
      }
      x[0] = 0.0f;
      x[1] = std::numeric_limits<float>::denorm_min();
      const float e = exponents[packet % 8];
      v.fn(x, e, out);
      for (int i = 0; i < kWideLanes; ++i) {
        ASSERT_EQ(std::bit_cast<std::uint32_t>(out[i]), std::bit_cast<std::uint32_t>(fastRsqrtLane(x[i])))
            << v.name << ": rsqrt(" << x[i] << ")";
        ASSERT_EQ(std::bit_cast<std::uint32_t>(out[16 + i]), std::bit_cast<std::uint32_t>(fastReciprocalLane(x[i])))
            << v.name << ": 1/" << x[i];
        if (x[i] <= 1.0f) {  // pow's domain
          ASSERT_EQ(std::bit_cast<std::uint32_t>(out[32 + i]),
                    std::bit_cast<std::uint32_t>(lanesFastPowUniformExponent(x[i], e)))
              << v.name << ": pow(" << x[i] << ", " << e << ")";
        }
      }
    }
  }
}

}  // namespace
}  // namespace tessera::raster
