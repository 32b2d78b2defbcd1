// lanes_test.cpp — pins lanesPackUnorm8 (raster/lanes.h), the kernels'
// RGBA8 store, and the scalar quantizeUnorm8 it must match: exact rounding on
// every instruction set, and the 16-lane form at every float in [0, 1].
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <vector>

#include <glm/vec4.hpp>
#include <gtest/gtest.h>

#include "raster/framebuffer.h"
#include "raster/lanes.h"
#include "tests/raster/target_variants.h"

namespace tessera::raster {
namespace {

using tessera::testing::targetVariants;

// lanesPackUnorm8 (the kernels' RGBA8 store) compiled for every instruction
// set this CPU has, against the scalar quantizeUnorm8, and that against
// floor(255 c + 1/2) in exact integers, around every rounding boundary
// (the 33 floats nearest (n + 1/2) / 255 for every byte n) and at the ends.
template <int N, bool kFma = (N == kWideLanes)>
[[gnu::always_inline]] inline void packLoop(const float* rgba, std::uint32_t* r) {
  BasicFloatLanes<N> planes[4];
  for (int c = 0; c < 4; ++c) std::memcpy(&planes[c].v, rgba + c * N, sizeof planes[c].v);
  const auto packed = lanesPackUnorm8<N, kFma>(planes);
  std::memcpy(r, &packed, N * sizeof(std::uint32_t));
}
using PackFn = void (*)(const float*, std::uint32_t*);
void packDefault(const float* rgba, std::uint32_t* r) { packLoop<kLanes>(rgba, r); }
[[gnu::target("sse4.2")]] void packSse42(const float* rgba, std::uint32_t* r) { packLoop<kWideLanes>(rgba, r); }
// The AVX2 kernels' form: 8 lanes with the FMA (the default target's is the double one).
[[gnu::target("avx2,fma")]] void packAvx2(const float* rgba, std::uint32_t* r) { packLoop<kLanes, true>(rgba, r); }
[[gnu::target("avx512f,avx512vl,avx512dq")]] void packAvx512(const float* rgba, std::uint32_t* r) {
  packLoop<kWideLanes>(rgba, r);
}
const int kPackLanes[4] = {kLanes, kWideLanes, kLanes, kWideLanes};  // per variant, as above

// floor(255 c + 1/2) for c = m 2^-s in [0, 1], in 128-bit integers.
int exactByte(float c) {
  int exponent = 0;
  const float mantissa = std::frexp(c, &exponent);  // c = mantissa 2^exponent, mantissa in [0.5, 1)
  if (c == 0.0f || exponent < -40) return 0;        // 255 c < 2^-32: rounds to 0
  const __int128 m = __int128(std::ldexp(mantissa, 24));  // c = m 2^(exponent - 24), exact
  const int s = 24 - exponent;                            // 0 < s <= 64
  return int((510 * m + (__int128(1) << s)) >> (s + 1));
}

TEST(LanesPackUnorm8, BitIdenticalToExactRoundingOnEveryInstructionSet) {
  std::vector<float> values = {0.0f, 1.0f, std::nextafter(1.0f, 0.0f), std::numeric_limits<float>::denorm_min(),
                               std::numeric_limits<float>::min(), 0x1p-12f, 0x1p-9f};
  for (int n = 0; n < 255; ++n) {
    float f = float((n + 0.5) / 255.0);
    for (int k = 0; k < 16; ++k) f = std::nextafter(f, 0.0f);
    for (int k = 0; k < 33; ++k, f = std::nextafter(f, 2.0f)) values.push_back(f);
  }
  for (float v : values) ASSERT_EQ(int(quantizeUnorm8(v)), exactByte(v)) << std::hexfloat << v;
  EXPECT_EQ(quantizeUnorm8(std::numeric_limits<float>::quiet_NaN()), 0);
  EXPECT_EQ(quantizeUnorm8(-0.5f), 0);
  EXPECT_EQ(quantizeUnorm8(7.0f), 255);

  const auto variants = targetVariants<PackFn>(packDefault, packSse42, packAvx2, packAvx512);
  for (std::size_t variant = 0; variant < variants.size(); ++variant) {
    const auto& v = variants[variant];
    if (!v.supported) {
      std::printf("  %s: not supported by this CPU, skipped\n", v.name);
      continue;
    }
    const int n = kPackLanes[variant];
    // Each value in every channel, the channels of one lane all different.
    for (std::size_t first = 0; first < values.size(); first += std::size_t(n)) {
      alignas(64) float rgba[4 * kWideLanes];
      for (int c = 0; c < 4; ++c) {
        for (int l = 0; l < n; ++l) rgba[c * n + l] = values[(first + std::size_t(l) + 97 * std::size_t(c)) % values.size()];
      }
      std::uint32_t packed[kWideLanes];
      v.fn(rgba, packed);
      for (int l = 0; l < n; ++l) {
        const glm::vec4 colour(rgba[l], rgba[n + l], rgba[2 * n + l], rgba[3 * n + l]);
        ASSERT_EQ(packed[l], packUnorm8(colour)) << v.name << " lane " << l << " of " << first;
      }
    }
  }
}

// The 16-lane form of lanesPackUnorm8 (one FMA onto the integer grid of
// [2^23, 2^24) per channel) at every float in [0, 1], in all four channels, against the scalar
// quantizeUnorm8 (itself checked against exact integers above): an
// exhaustive proof that the two computations agree. Returns the bits of the
// first float where they differ, or -1.
[[gnu::target("avx512f,avx512vl,avx512dq,avx512bw")]] std::int64_t firstPackMismatchAvx512() {
  constexpr std::uint32_t kOne = 0x3F800000u;  // the bits of 1.0f
  for (std::uint32_t first = 0; first <= kOne; first += kWideLanes) {
    BasicFloatLanes<kWideLanes> planes[4];
    for (int l = 0; l < kWideLanes; ++l) {
      const std::uint32_t bits = first + std::uint32_t(l) <= kOne ? first + std::uint32_t(l) : kOne;
      for (int c = 0; c < 4; ++c) planes[c][l] = std::bit_cast<float>(bits);
    }
    const auto packed = lanesPackUnorm8<kWideLanes>(planes);
    for (int l = 0; l < kWideLanes; ++l) {
      const std::uint32_t expected = std::uint32_t(quantizeUnorm8(planes[0][l])) * 0x01010101u;
      if (packed[l] != expected) return std::int64_t(std::bit_cast<std::uint32_t>(planes[0][l]));
    }
  }
  return -1;
}

TEST(LanesPackUnorm8, WideFormMatchesQuantizeUnorm8AtEveryFloatInTheUnitInterval) {
  if (!__builtin_cpu_supports("avx512f") || !__builtin_cpu_supports("avx512vl") ||
      !__builtin_cpu_supports("avx512dq") || !__builtin_cpu_supports("avx512bw")) {
    GTEST_SKIP() << "AVX-512 not supported by this CPU";
  }
  EXPECT_EQ(firstPackMismatchAvx512(), -1);
}

// a * b + c in code compiled for AVX-512 (where the FMA instruction exists,
// as in the AVX-512 kernels) with the flags every Tessera target gets
// (-ffp-contract=off): rounded twice, never fused. With a = b = 1 + 2^-12
// and c = -(1 + 2^-11), a b = 1 + 2^-11 + 2^-24 rounds to 1 + 2^-11 (a tie,
// to even), so the sum is 0; fused it would be 2^-24. The binary-level
// guard (no_fma.sh) allows FMA instructions in the AVX-512 kernels for the
// RGBA8 pack; this is what keeps the rest of their arithmetic unfused.
volatile float gMulAddInputs[3] = {1.0f + 0x1p-12f, 1.0f + 0x1p-12f, -(1.0f + 0x1p-11f)};
[[gnu::target("avx512f,avx512vl,avx512dq,avx512bw,prefer-vector-width=512")]] void mulAddAvx512(float* out) {
  const float a = gMulAddInputs[0], b = gMulAddInputs[1], c = gMulAddInputs[2];
  out[0] = a * b + c;
  BasicFloatLanes<kWideLanes> va(a), vb(b), vc(c);
  const BasicFloatLanes<kWideLanes> r = va * vb + vc;
  for (int l = 0; l < kWideLanes; ++l) out[1 + l] = r[l];
}
// The same for the AVX2 kernels' target, which has the FMA too.
[[gnu::target("avx2,fma")]] void mulAddAvx2(float* out) {
  const float a = gMulAddInputs[0], b = gMulAddInputs[1], c = gMulAddInputs[2];
  out[0] = a * b + c;
  FloatLanes va(a), vb(b), vc(c);
  const FloatLanes r = va * vb + vc;
  for (int l = 0; l < kLanes; ++l) out[1 + l] = r[l];
}

TEST(FloatContraction, NoneInAvx2Code) {
  if (!__builtin_cpu_supports("avx2") || !__builtin_cpu_supports("fma")) GTEST_SKIP() << "AVX2 with FMA not supported";
  float out[1 + kLanes];
  mulAddAvx2(out);
  for (float v : out) EXPECT_EQ(v, 0.0f);
}

TEST(FloatContraction, NoneInAvx512Code) {
  if (!__builtin_cpu_supports("avx512f") || !__builtin_cpu_supports("avx512vl") ||
      !__builtin_cpu_supports("avx512dq") || !__builtin_cpu_supports("avx512bw")) {
    GTEST_SKIP() << "AVX-512 not supported by this CPU";
  }
  ASSERT_NE(std::fma(gMulAddInputs[0], gMulAddInputs[1], gMulAddInputs[2]), 0.0f);  // the inputs tell the two apart
  float out[1 + kWideLanes];
  mulAddAvx512(out);
  for (float v : out) EXPECT_EQ(v, 0.0f);
}

}  // namespace
}  // namespace tessera::raster
