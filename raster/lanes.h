// lanes.h — the packet value type of Tessera's fragment stage.
//
// FloatLanes holds one float per pixel of an 8-pixel packet (structure of
// arrays) in a GCC/Clang generic vector, so each operation is one vector
// operation that the compiler lowers to the target's instructions: one ymm
// instruction on AVX2 and AVX-512, two xmm instructions on SSE, and whatever
// the machine has elsewhere (raster/isa.h: the back end is compiled once per
// target). Every operation is lane-wise and performs exactly the float
// operation a scalar `float` would, in the same order, so a lane of a packet
// computation is bit-identical to the scalar computation of that pixel (the
// build uses -ffp-contract=off, so no FMA is formed behind our back, and no
// approximate reciprocal or square root is ever used).
// Why generic vectors rather than arrays and loops: the shading code is a long
// chain of small inline operations; as loops over arrays the compiler unrolls
// them before vectorizing and then rebuilds vectors only in part (measured:
// half the lighting packet stayed scalar with AVX2).
#pragma once

#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>

#include "raster/lane_exp_log.h"

namespace tessera::raster {

// Pixels per fragment packet: a horizontal run of 8 pixels of one row. The
// deferred pass 2 on AVX-512 shades packets of kWideLanes (two such runs, or
// 16 gathered pixels) in one BasicFloatLanes<16>: the lighting is a long
// dependency chain per packet, and 16 lanes give the core two independent
// chains per instruction stream (measured on the development machine's Zen 4:
// a full-screen Blinn-Phong layer's lighting 1.7x faster with 16 lanes in
// zmm registers than with 8 in ymm; with AVX2, 16 lanes in pairs of ymm
// registers are slower than 8, for want of registers). A lane computes the
// same operations in the same order whatever the width, so both widths give
// the same bits.
inline constexpr int kLanes = 8;
inline constexpr int kWideLanes = 16;

// Bit i set = lane i active.
using LaneMask = std::uint32_t;
inline constexpr LaneMask kAllLanes = (1u << kLanes) - 1u;
template <int N>
inline constexpr LaneMask kAllLanesOf = N >= 32 ? ~LaneMask{0} : (LaneMask{1} << N) - 1u;

// GCC/Clang generic vectors of N floats / int32 (an alias template cannot
// carry vector_size, so one specialization per width).
template <int N>
struct LaneVectorTypes;
template <>
struct LaneVectorTypes<8> {
  typedef float Float __attribute__((vector_size(8 * sizeof(float))));
  typedef std::int32_t Mask __attribute__((vector_size(8 * sizeof(float))));
  typedef double HalfDouble __attribute__((vector_size(4 * sizeof(double))));
  typedef float HalfFloat __attribute__((vector_size(4 * sizeof(float))));
  typedef std::int32_t HalfInt __attribute__((vector_size(4 * sizeof(std::int32_t))));
  typedef std::uint32_t UInt __attribute__((vector_size(8 * sizeof(std::uint32_t))));
};
template <>
struct LaneVectorTypes<16> {
  typedef float Float __attribute__((vector_size(16 * sizeof(float))));
  typedef std::int32_t Mask __attribute__((vector_size(16 * sizeof(float))));
  typedef double HalfDouble __attribute__((vector_size(8 * sizeof(double))));
  typedef float HalfFloat __attribute__((vector_size(8 * sizeof(float))));
  typedef std::int32_t HalfInt __attribute__((vector_size(8 * sizeof(std::int32_t))));
  typedef std::uint32_t UInt __attribute__((vector_size(16 * sizeof(std::uint32_t))));
};
template <int N>
using BasicFloatVector = typename LaneVectorTypes<N>::Float;
template <int N>
using BasicMaskVector = typename LaneVectorTypes<N>::Mask;
using FloatVector = BasicFloatVector<kLanes>;
using MaskVector = BasicMaskVector<kLanes>;

// alignas: a generic vector's natural alignment depends on the instruction
// set a translation unit is compiled for (GCC caps it at 16 bytes without
// AVX), and the kernels are compiled for several; stating it makes the type's
// layout the same everywhere, so memory allocated by baseline code is
// aligned as the AVX kernels' aligned loads expect.
template <int N>
struct alignas(N * sizeof(float)) BasicFloatLanes {
  using Vector = BasicFloatVector<N>;
  static constexpr int kWidth = N;
  Vector v;

  BasicFloatLanes() = default;
  // Broadcast: implicit, so scalar constants mix with packets as in GLSL.
  constexpr BasicFloatLanes(float s) : v(Vector{} + s) {}
  explicit constexpr BasicFloatLanes(Vector lanes) : v(lanes) {}

  // Lane access (a subscripted generic vector is an lvalue in GCC; clang
  // does not bind a reference to one, so the clang build used for fuzzing,
  // tools/fuzz.sh, goes through the element type, which vectors alias).
#if defined(__clang__)
  float& operator[](int i) { return reinterpret_cast<float*>(&v)[i]; }
#else
  float& operator[](int i) { return v[i]; }
#endif
  float operator[](int i) const { return v[i]; }

#define TESSERA_LANES_BINARY(op)                                                          \
  friend BasicFloatLanes operator op(const BasicFloatLanes& a, const BasicFloatLanes& b) { \
    return BasicFloatLanes(a.v op b.v);                                                   \
  }                                                                                       \
  BasicFloatLanes& operator op##=(const BasicFloatLanes& b) { return *this = *this op b; }
  TESSERA_LANES_BINARY(+)
  TESSERA_LANES_BINARY(-)
  TESSERA_LANES_BINARY(*)
  TESSERA_LANES_BINARY(/)
#undef TESSERA_LANES_BINARY

  friend BasicFloatLanes operator-(const BasicFloatLanes& a) { return BasicFloatLanes(-a.v); }
};
using FloatLanes = BasicFloatLanes<kLanes>;
using WideFloatLanes = BasicFloatLanes<kWideLanes>;

// Lane-generic helpers. Each has a float overload with the same semantics so
// shading code written once as a template on F in {float, FloatLanes} (and
// double for reference code) compiles for both.
inline float lanesMax(float a, float b) { return a > b ? a : b; }
inline float lanesMin(float a, float b) { return a < b ? a : b; }
inline double lanesMax(double a, double b) { return a > b ? a : b; }
inline double lanesMin(double a, double b) { return a < b ? a : b; }
// select(c, a, b): a where c holds, else b (c is bool for scalars).
inline float lanesSelect(bool c, float a, float b) { return c ? a : b; }
inline double lanesSelect(bool c, double a, double b) { return c ? a : b; }
inline float lanesSqrt(float a) { return std::sqrt(a); }
inline double lanesSqrt(double a) { return std::sqrt(a); }
// pow, exp2, log2: one branch-free kernel per lane (raster/lane_exp_log.h),
// within 1 ULP of the correctly rounded result, so float and every lane of a
// FloatLanes agree bit for bit on any instruction set. The double overload is
// the double-precision reference path and stays std::pow.
inline float lanesPow(float a, float b) { return powLane(a, b); }
inline float lanesExp2(float a) { return exp2Lane(a); }
inline float lanesLog2(float a) { return log2Lane(a); }
inline double lanesPow(double a, double b) { return std::pow(a, b); }
// pow on the lighting's domain (base >= 0 finite, exponent >= 0 finite;
// powUnitBaseLane): the same bits as lanesPow there, fewer operations.
inline float lanesPowUnitBase(float a, float b) { return powUnitBaseLane(a, b); }
inline double lanesPowUnitBase(double a, double b) { return std::pow(a, b); }
// pow with an exponent that is the same for every lane of a draw (shininess,
// spot exponent), on the lighting's domain (powUniformExponentLane).
inline float lanesPowUniformExponent(float a, float e) { return powUniformExponentLane(a, e); }
inline double lanesPowUniformExponent(double a, double e) { return std::pow(a, e); }

// Lane mask of a comparison: all ones (-1) where it holds, 0 elsewhere, one
// 32-bit integer per float lane, so comparisons, && and selects are the
// target's vector compare, and and blend.
template <int N>
struct alignas(N * sizeof(float)) BasicBoolLanes {
  BasicMaskVector<N> v;
  bool operator[](int i) const { return v[i] != 0; }
};
using BoolLanes = BasicBoolLanes<kLanes>;

#define TESSERA_LANES_COMPARE(op)                                                              \
  template <int N>                                                                             \
  inline BasicBoolLanes<N> operator op(const BasicFloatLanes<N>& a, const BasicFloatLanes<N>& b) { \
    return BasicBoolLanes<N>{a.v op b.v};                                                      \
  }
TESSERA_LANES_COMPARE(<)
TESSERA_LANES_COMPARE(<=)
TESSERA_LANES_COMPARE(>)
TESSERA_LANES_COMPARE(>=)
#undef TESSERA_LANES_COMPARE

template <int N>
inline BasicBoolLanes<N> operator&&(const BasicBoolLanes<N>& a, const BasicBoolLanes<N>& b) {
  return BasicBoolLanes<N>{a.v & b.v};
}

// select(c, a, b) as a bitwise blend: exactly a's or b's bits per lane.
template <int N>
inline BasicFloatLanes<N> lanesSelect(const BasicBoolLanes<N>& c, const BasicFloatLanes<N>& a,
                                      const BasicFloatLanes<N>& b) {
  using Mask = BasicMaskVector<N>;
  const Mask bits = (c.v & std::bit_cast<Mask>(a.v)) | (~c.v & std::bit_cast<Mask>(b.v));
  return BasicFloatLanes<N>(std::bit_cast<BasicFloatVector<N>>(bits));
}

// Same semantics as the scalar overloads: max(a,b) = a > b ? a : b, so a NaN
// in `a` yields `b` (max(NaN, 0) == 0 keeps NaN out of clamped terms).
template <int N>
inline BasicFloatLanes<N> lanesMax(const BasicFloatLanes<N>& a, const BasicFloatLanes<N>& b) {
  return lanesSelect(a > b, a, b);
}
template <int N>
inline BasicFloatLanes<N> lanesMin(const BasicFloatLanes<N>& a, const BasicFloatLanes<N>& b) {
  return lanesSelect(a < b, a, b);
}

// Per-lane functions over a plain array, which the compiler vectorizes as a
// loop (the kernels are branch-free; lane_exp_log.h). always_inline for the
// reason given at lanesPowUniformExponent: an out-of-line copy returning 16
// lanes to an AVX-512 caller disagrees with it on the return registers.
template <int N, class Fn>
[[gnu::always_inline]] inline BasicFloatLanes<N> lanesApply(const BasicFloatLanes<N>& a, Fn fn) {
  float in[N], out[N];
  std::memcpy(in, &a.v, sizeof in);
  for (int i = 0; i < N; ++i) out[i] = fn(in[i]);
  BasicFloatLanes<N> r;
  std::memcpy(&r.v, out, sizeof out);
  return r;
}
template <int N>
inline BasicFloatLanes<N> lanesSqrt(const BasicFloatLanes<N>& a) {
  return lanesApply(a, [](float x) { return std::sqrt(x); });
}
template <int N>
inline BasicFloatLanes<N> lanesExp2(const BasicFloatLanes<N>& a) {
  return lanesApply(a, exp2Lane);
}
template <int N>
inline BasicFloatLanes<N> lanesLog2(const BasicFloatLanes<N>& a) {
  return lanesApply(a, log2Lane);
}
// The same for two-argument per-lane functions.
template <int N, class Fn>
[[gnu::always_inline]] inline BasicFloatLanes<N> lanesApply(const BasicFloatLanes<N>& a, const BasicFloatLanes<N>& b, Fn fn) {
  float x[N], y[N], out[N];
  std::memcpy(x, &a.v, sizeof x);
  std::memcpy(y, &b.v, sizeof y);
  for (int i = 0; i < N; ++i) out[i] = fn(x[i], y[i]);
  BasicFloatLanes<N> r;
  std::memcpy(&r.v, out, sizeof out);
  return r;
}
template <int N>
[[gnu::always_inline]] inline BasicFloatLanes<N> lanesPowUnitBase(const BasicFloatLanes<N>& a,
                                                                   const BasicFloatLanes<N>& b) {
  return lanesApply(a, b, [](float x, float e) { return powUnitBaseLane(x, e); });
}
// A whole exponent runs powWholeDouble on vectors of double, the same
// multiplications as the scalar kernel, in two halves of N / 2 doubles: one
// zmm register each for the 16-lane packets of AVX-512, one ymm register for
// the 8-lane packets of AVX2. A generic vector wider than the target's
// registers (16 doubles in one vector) is kept in memory by GCC and every
// operation on it goes through the stack: the loop then ran 5x slower.
//
// always_inline, and no helper lambda: a kernel entry compiled for AVX-512
// that called an out-of-line copy (compiled for the baseline) returning a
// 16-lane value would disagree with it on where the value is returned (GCC's
// -Wpsabi note; the TSan build, which inlines less, crashed on it).
template <int N>
[[gnu::always_inline]] inline BasicFloatLanes<N> lanesPowUniformExponent(const BasicFloatLanes<N>& a, float e) {
  if (!isWholeExponent(e)) return lanesPowUnitBase(a, BasicFloatLanes<N>(e));
  static_assert(N == 8 || N == 16);
  using Half = typename LaneVectorTypes<N>::HalfDouble;
  using HalfFloat = typename LaneVectorTypes<N>::HalfFloat;
  Half low, high;
  if constexpr (N == 8) {
    low = __builtin_convertvector(__builtin_shufflevector(a.v, a.v, 0, 1, 2, 3), Half);
    high = __builtin_convertvector(__builtin_shufflevector(a.v, a.v, 4, 5, 6, 7), Half);
  } else {
    low = __builtin_convertvector(__builtin_shufflevector(a.v, a.v, 0, 1, 2, 3, 4, 5, 6, 7), Half);
    high = __builtin_convertvector(__builtin_shufflevector(a.v, a.v, 8, 9, 10, 11, 12, 13, 14, 15), Half);
  }
  Half lowPower = Half{} + 1.0, highPower = Half{} + 1.0;
  // powWholeDouble on both halves at once (the same sequence per lane).
  for (std::uint32_t n = std::uint32_t(e); n != 0;) {
    if (n & 1u) {
      lowPower = lowPower * low;
      highPower = highPower * high;
    }
    n >>= 1;
    if (n != 0) {
      low = low * low;
      high = high * high;
    }
  }
  const HalfFloat lowFloat = __builtin_convertvector(lowPower, HalfFloat);
  const HalfFloat highFloat = __builtin_convertvector(highPower, HalfFloat);
  if constexpr (N == 8) {
    return BasicFloatLanes<N>(__builtin_shufflevector(lowFloat, highFloat, 0, 1, 2, 3, 4, 5, 6, 7));
  } else {
    return BasicFloatLanes<N>(
        __builtin_shufflevector(lowFloat, highFloat, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
  }
}
// ColorPlane::Unorm8 pixels of a packet's colour (framebuffer.h): per lane
// and channel quantizeUnorm8, floor(255 c + 1/2), packed
// r | g << 8 | b << 16 | a << 24. The channels must already be in [0, 1]
// (clampUnit), which is quantizeUnorm8's own clamp for such values.
// Two exact computations of the same integer (kFma picks):
// - kFma (16 lanes, the AVX-512 packets; 8 lanes in the AVX2 kernels, whose
//   target has the FMA: fragment_kernels_avx2.cpp): one fused multiply-add
//   per channel,
//     z = fma(c, 255, 1.5 * 2^23),   byte = the low 8 bits of z's bits.
//   Exact: 255 c + 1.5 * 2^23 lies in [2^23, 2^24), where floats are the
//   integers, so the FMA's one rounding (to nearest, ties to even: the
//   default mode, which nothing in Tessera changes) gives 1.5 * 2^23 +
//   rint(255 c), whose bits are 0x4B400000 + rint(255 c). rint(255 c)
//   equals floor(255 c + 1/2) except at a tie 255 c = k + 1/2 with k even;
//   such a c is (2k + 1) / 510, a float only when 255 divides 2k + 1 <=
//   511, i.e. c = 1/2, k = 127 (odd): rint(127.5) = 128 = floor(128). So no
//   lane differs. Every AVX-512 CPU has the FMA (it is part of AVX-512F);
//   std::fma in a lane loop compiles to vfmadd on the AVX2 and AVX-512
//   targets and to a correctly rounded libm call elsewhere (the tests'
//   16-lane SSE4 variant).
//   It replaced an integer form from the float's bits (a variable shift per
//   channel, about 50 vector instructions a packet), which cost a quarter of
//   the lighting-plus-pack loop of a Blinn-Phong packet (measured on the
//   development machine's Zen 4, 1 thread, exact tier 6.6 -> 5.0 ms per
//   2.07 Mpx, fast tier 5.7 -> 3.7 ms); the conversion to double before
//   that took a tenth of a full-screen Phong layer's pass 2 (perf). In the
//   AVX2 kernels' 8-lane packets, against the double form below: exact 13.0
//   -> 9.7 ms, fast 11.5 -> 7.1 ms.
// - otherwise (8 lanes: SSE4, the scalar target, the raster tile kernels):
//   in double, by halves of 4 lanes, as quantizeUnorm8 does it (x = 255 c
//   has at most 32 significant bits, exact in double).
// tests/raster/lanes_test.cpp checks both against exact integers at
// every rounding boundary and the 16-lane form at every float in [0, 1].
// always_inline for the reason given at lanesPowUniformExponent.
template <int N, bool kFma = (N == kWideLanes)>
[[gnu::always_inline]] inline typename LaneVectorTypes<N>::UInt lanesPackUnorm8(const BasicFloatLanes<N> (&rgba)[4]) {
  static_assert(N == 8 || N == 16);
  static_assert(kFma || N == 8, "16-lane packets exist only on AVX-512, which has the FMA");
  using UInt = typename LaneVectorTypes<N>::UInt;
  UInt packed = UInt{};
  if constexpr (kFma) {
    for (int c = 0; c < 4; ++c) {
      const BasicFloatLanes<N> z = lanesApply(rgba[c], [](float x) { return std::fma(x, 255.0f, 0x1.8p23f); });
      packed |= (std::bit_cast<UInt>(z.v) & 0xFFu) << (8 * c);
    }
  } else {
    using Half = typename LaneVectorTypes<N>::HalfDouble;
    using HalfInt = typename LaneVectorTypes<N>::HalfInt;
    for (int c = 0; c < 4; ++c) {
      const auto& v = rgba[c].v;
      const Half low = __builtin_convertvector(__builtin_shufflevector(v, v, 0, 1, 2, 3), Half);
      const Half high = __builtin_convertvector(__builtin_shufflevector(v, v, 4, 5, 6, 7), Half);
      // int(x * 255.0 + 0.5): conversion truncates, as quantizeUnorm8's int().
      const HalfInt lowByte = __builtin_convertvector(low * 255.0 + 0.5, HalfInt);
      const HalfInt highByte = __builtin_convertvector(high * 255.0 + 0.5, HalfInt);
      const UInt channel = UInt(__builtin_shufflevector(lowByte, highByte, 0, 1, 2, 3, 4, 5, 6, 7));
      packed |= channel << (8 * c);
    }
  }
  return packed;
}

template <int N>
inline BasicFloatLanes<N> lanesPow(const BasicFloatLanes<N>& a, const BasicFloatLanes<N>& b) {
  return lanesApply(a, b, [](float x, float e) { return powLane(x, e); });
}

}  // namespace tessera::raster
