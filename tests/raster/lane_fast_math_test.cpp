// lane_fast_math_test.cpp — pins raster/lane_fast_math.h: powFastWhole's
// error bound against std::pow in double over the lighting's domain (bases
// dense in [0, 1], near 1 and down to the denormals; every exponent up to 130
// and the powers of two around 256, 512, 1024), its exact cases, which
// exponents take which kernel, and packets of 8 and 16 lanes, compiled for
// SSE4.2, AVX2 and AVX-512 where this CPU has them, bit-identical to the
// scalar call; and lanesFusedMulAdd per lane on every target: a b + c
// rounded once (against the sum computed exactly in double).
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

// lanesFusedMulAdd per lane, compiled for every target (AVX2 with the
// FMA, as the fast kernels are: raster/kernel_targets.h); kernelFusedMulAdd
// (kKernel) for the two it exists for.
template <int N, bool kKernel = false>
[[gnu::always_inline]] inline void fusedLoop(const float* a, const float* b, const float* c, float* out) {
  BasicFloatLanes<N> x, y, z;
  std::memcpy(&x.v, a, sizeof x.v);
  std::memcpy(&y.v, b, sizeof y.v);
  std::memcpy(&z.v, c, sizeof z.v);
  const BasicFloatLanes<N> r = kKernel ? kernelFusedMulAdd(x, y, z) : lanesFusedMulAdd(x, y, z);
  std::memcpy(out, &r.v, sizeof r.v);
}
using FusedFn = void (*)(const float*, const float*, const float*, float*);
void fusedDefault(const float* a, const float* b, const float* c, float* out) {
  fusedLoop<kLanes>(a, b, c, out);
  fusedLoop<kLanes>(a + kLanes, b + kLanes, c + kLanes, out + kLanes);
}
[[gnu::target("sse4.2")]] void fusedSse42(const float* a, const float* b, const float* c, float* out) {
  fusedLoop<kWideLanes>(a, b, c, out);
}
[[gnu::target("avx2,fma")]] void fusedAvx2(const float* a, const float* b, const float* c, float* out) {
  fusedLoop<kWideLanes>(a, b, c, out);
}
[[gnu::target("avx512f,avx512vl,avx512dq")]] void fusedAvx512(const float* a, const float* b, const float* c,
                                                              float* out) {
  fusedLoop<kWideLanes>(a, b, c, out);
}
[[gnu::target("avx2,fma")]] void kernelAvx2(const float* a, const float* b, const float* c, float* out) {
  fusedLoop<kLanes, true>(a, b, c, out);
  fusedLoop<kLanes, true>(a + kLanes, b + kLanes, c + kLanes, out + kLanes);
}
[[gnu::target("avx512f,avx512vl,avx512dq")]] void kernelAvx512(const float* a, const float* b, const float* c,
                                                               float* out) {
  fusedLoop<kWideLanes, true>(a, b, c, out);
}

// The independent value: a and b of magnitude in [1/2, 1) and c either in
// [2^-8, 1] or cancelling a b to about 2^-20 of it, so that a b + c, its
// bits spanning at most 50 places (a b has 48 significant bits), is exact in
// double, and one rounding of that double to float is the fused result.
// The rounded a * b + c differs from it in many of these lanes (counted, so
// the kernel cannot be the unfused form).
TEST(FastMathFused, RoundedOnceOnEveryInstructionSet) {
  auto variants = std::vector<tessera::testing::TargetVariant<FusedFn>>();
  for (const auto& v : targetVariants<FusedFn>(fusedDefault, fusedSse42, fusedAvx2, fusedAvx512)) variants.push_back(v);
  // kernelFusedMulAdd, the kernels' form: 8 lanes on AVX2, 16 on AVX-512.
  const auto kernels = targetVariants<FusedFn>(nullptr, nullptr, kernelAvx2, kernelAvx512);
  variants.push_back({"kernelFusedMulAdd, avx2", kernels[2].fn, kernels[2].supported});
  variants.push_back({"kernelFusedMulAdd, avx512", kernels[3].fn, kernels[3].supported});
  std::mt19937 rng(59);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  auto signedMagnitude = [&](float low) { return (unit(rng) < 0.5f ? -1.0f : 1.0f) * (low + (1.0f - low) * unit(rng)); };
  for (const auto& v : variants) {
    if (!v.supported) {
      std::printf("  %s: not supported by this CPU, skipped\n", v.name);
      continue;
    }
    int differsFromRounded = 0;
    for (int packet = 0; packet < 4000; ++packet) {
      alignas(64) float a[kWideLanes], b[kWideLanes], c[kWideLanes], out[kWideLanes];
      for (int i = 0; i < kWideLanes; ++i) {
        a[i] = signedMagnitude(0.5f);
        b[i] = signedMagnitude(0.5f);
        // c near -a b: the cancelling sums of dot products, where fusing
        // matters most; or of any size down to 2^-8.
        c[i] = packet % 2 ? -a[i] * b[i] * (1.0f + 0x1p-20f * (2.0f * unit(rng) - 1.0f)) : signedMagnitude(0x1p-8f);
      }
      // 1 + 2^-12 squared is 1 + 2^-11 + 2^-24, a tie that rounds to
      // 1 + 2^-11: rounded, the sum with -1 is 2^-11, fused 2^-11 + 2^-24.
      a[0] = b[0] = 1.0f + 0x1p-12f;
      c[0] = -1.0f;
      v.fn(a, b, c, out);
      for (int i = 0; i < kWideLanes; ++i) {
        const float once = float(double(a[i]) * double(b[i]) + double(c[i]));
        ASSERT_EQ(std::bit_cast<std::uint32_t>(out[i]), std::bit_cast<std::uint32_t>(once))
            << v.name << ": fma(" << a[i] << ", " << b[i] << ", " << c[i] << ")";
        ASSERT_EQ(std::bit_cast<std::uint32_t>(out[i]), std::bit_cast<std::uint32_t>(lanesFusedMulAdd(a[i], b[i], c[i])));
        if (out[i] != a[i] * b[i] + c[i]) ++differsFromRounded;
      }
      ASSERT_EQ(out[0], 0x1p-11f + 0x1p-24f) << v.name;
    }
    EXPECT_GT(differsFromRounded, 4000) << v.name;
  }
}

}  // namespace
}  // namespace tessera::raster
