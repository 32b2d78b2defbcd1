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

// Pixels per fragment packet: a horizontal run of 8 pixels of one row.
inline constexpr int kLanes = 8;

// Bit i set = lane i active.
using LaneMask = std::uint32_t;
inline constexpr LaneMask kAllLanes = (1u << kLanes) - 1u;

using FloatVector = float __attribute__((vector_size(kLanes * sizeof(float))));
using MaskVector = std::int32_t __attribute__((vector_size(kLanes * sizeof(float))));

struct FloatLanes {
  FloatVector v;

  FloatLanes() = default;
  // Broadcast: implicit, so scalar constants mix with packets as in GLSL.
  constexpr FloatLanes(float s) : v{s, s, s, s, s, s, s, s} {}
  explicit constexpr FloatLanes(FloatVector lanes) : v(lanes) {}

  // Lane access (a subscripted generic vector is an lvalue in GCC; clang
  // does not bind a reference to one, so the clang build used for fuzzing,
  // tools/fuzz.sh, goes through the element type, which vectors alias).
#if defined(__clang__)
  float& operator[](int i) { return reinterpret_cast<float*>(&v)[i]; }
#else
  float& operator[](int i) { return v[i]; }
#endif
  float operator[](int i) const { return v[i]; }

#define TESSERA_LANES_BINARY(op)                                               \
  friend FloatLanes operator op(const FloatLanes& a, const FloatLanes& b) {    \
    return FloatLanes(a.v op b.v);                                             \
  }                                                                            \
  FloatLanes& operator op##=(const FloatLanes& b) { return *this = *this op b; }
  TESSERA_LANES_BINARY(+)
  TESSERA_LANES_BINARY(-)
  TESSERA_LANES_BINARY(*)
  TESSERA_LANES_BINARY(/)
#undef TESSERA_LANES_BINARY

  friend FloatLanes operator-(const FloatLanes& a) { return FloatLanes(-a.v); }
};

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

// Lane mask of a comparison: all ones (-1) where it holds, 0 elsewhere, one
// 32-bit integer per float lane, so comparisons, && and selects are the
// target's vector compare, and and blend.
struct BoolLanes {
  MaskVector v;
  bool operator[](int i) const { return v[i] != 0; }
};

#define TESSERA_LANES_COMPARE(op)                                              \
  inline BoolLanes operator op(const FloatLanes& a, const FloatLanes& b) {     \
    return BoolLanes{a.v op b.v};                                              \
  }
TESSERA_LANES_COMPARE(<)
TESSERA_LANES_COMPARE(<=)
TESSERA_LANES_COMPARE(>)
TESSERA_LANES_COMPARE(>=)
#undef TESSERA_LANES_COMPARE

inline BoolLanes operator&&(const BoolLanes& a, const BoolLanes& b) { return BoolLanes{a.v & b.v}; }

// select(c, a, b) as a bitwise blend: exactly a's or b's bits per lane.
inline FloatLanes lanesSelect(const BoolLanes& c, const FloatLanes& a, const FloatLanes& b) {
  const MaskVector bits = (c.v & std::bit_cast<MaskVector>(a.v)) | (~c.v & std::bit_cast<MaskVector>(b.v));
  return FloatLanes(std::bit_cast<FloatVector>(bits));
}

// Same semantics as the scalar overloads: max(a,b) = a > b ? a : b, so a NaN
// in `a` yields `b` (max(NaN, 0) == 0 keeps NaN out of clamped terms).
inline FloatLanes lanesMax(const FloatLanes& a, const FloatLanes& b) { return lanesSelect(a > b, a, b); }
inline FloatLanes lanesMin(const FloatLanes& a, const FloatLanes& b) { return lanesSelect(a < b, a, b); }

// Per-lane functions over a plain array, which the compiler vectorizes as a
// loop (the kernels are branch-free; lane_exp_log.h).
template <class Fn>
inline FloatLanes lanesApply(const FloatLanes& a, Fn fn) {
  float in[kLanes], out[kLanes];
  std::memcpy(in, &a.v, sizeof in);
  for (int i = 0; i < kLanes; ++i) out[i] = fn(in[i]);
  FloatLanes r;
  std::memcpy(&r.v, out, sizeof out);
  return r;
}
inline FloatLanes lanesSqrt(const FloatLanes& a) {
  return lanesApply(a, [](float x) { return std::sqrt(x); });
}
inline FloatLanes lanesExp2(const FloatLanes& a) { return lanesApply(a, exp2Lane); }
inline FloatLanes lanesLog2(const FloatLanes& a) { return lanesApply(a, log2Lane); }
inline FloatLanes lanesPow(const FloatLanes& a, const FloatLanes& b) {
  float base[kLanes], exponent[kLanes], out[kLanes];
  std::memcpy(base, &a.v, sizeof base);
  std::memcpy(exponent, &b.v, sizeof exponent);
  for (int i = 0; i < kLanes; ++i) out[i] = powLane(base[i], exponent[i]);
  FloatLanes r;
  std::memcpy(&r.v, out, sizeof out);
  return r;
}

}  // namespace tessera::raster
