// lane_fast_math_test.cpp — pins raster/lane_fast_math.h: powFastWhole's
// error bound against std::pow in double over the lighting's domain (bases
// dense in [0, 1], near 1 and down to the denormals; every exponent up to 130
// and the powers of two around 256, 512, 1024), its exact cases, which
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

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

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
  const BasicFloatLanes<N> p = lanesFastPowUniformExponent(a, e);
  std::memcpy(out, &p.v, sizeof p.v);
}
using FastFn = void (*)(const float*, float, float*);
void fastDefault(const float* x, float e, float* out) {
  fastLoop<kLanes>(x, e, out);
  fastLoop<kLanes>(x + kLanes, e, out + kLanes);
}
[[gnu::target("sse4.2")]] void fastSse42(const float* x, float e, float* out) { fastLoop<kWideLanes>(x, e, out); }
[[gnu::target("avx2")]] void fastAvx2(const float* x, float e, float* out) { fastLoop<kWideLanes>(x, e, out); }
[[gnu::target("avx512f,avx512vl,avx512dq")]] void fastAvx512(const float* x, float e, float* out) {
  fastLoop<kWideLanes>(x, e, out);
}

TEST(FastMathPow, LanesBitIdenticalToScalarOnEveryInstructionSet) {
  const auto variants = targetVariants<FastFn>(fastDefault, fastSse42, fastAvx2, fastAvx512);
  std::mt19937 rng(47);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  const float exponents[] = {0.0f, 1.0f, 5.0f, 64.0f, 128.0f, 1024.0f, 12.8f, 2000.0f};
  for (const auto& v : variants) {
    if (!v.supported) {
      std::printf("  %s: not supported by this CPU, skipped\n", v.name);
      continue;
    }
    for (int packet = 0; packet < 5000; ++packet) {
      alignas(64) float x[kWideLanes], out[kWideLanes];
      for (int i = 0; i < kWideLanes; ++i) x[i] = packet % 2 ? unit(rng) : 1.0f - 0x1p-24f * float(int(512 * unit(rng)));
      x[0] = 0.0f;
      x[1] = std::numeric_limits<float>::denorm_min();
      const float e = exponents[packet % 8];
      v.fn(x, e, out);
      for (int i = 0; i < kWideLanes; ++i) {
        ASSERT_EQ(std::bit_cast<std::uint32_t>(out[i]), std::bit_cast<std::uint32_t>(lanesFastPowUniformExponent(x[i], e)))
            << v.name << ": pow(" << x[i] << ", " << e << ")";
      }
    }
  }
}

}  // namespace
}  // namespace tessera::raster
