// lanes.h — the packet value type of Tessera's fragment stage.
//
// FloatLanes holds one float per pixel of an 8-pixel packet (structure of
// arrays), with element-wise arithmetic written as plain loops that the
// compiler vectorizes. Every operation is lane-wise and performs exactly the
// float operation a scalar `float` would, in the same order, so a lane of a
// packet computation is bit-identical to the scalar computation of that pixel
// (the build uses -ffp-contract=off, so no FMA is formed behind our back).
// Does not: choose an instruction set at run time (the SIMD issue adds
// per-ISA kernels behind the same type).
#pragma once

#include <cmath>
#include <cstdint>

#include "raster/lane_exp_log.h"

namespace tessera::raster {

// Pixels per fragment packet: a horizontal run of 8 pixels of one row.
inline constexpr int kLanes = 8;

// Bit i set = lane i active.
using LaneMask = std::uint32_t;
inline constexpr LaneMask kAllLanes = (1u << kLanes) - 1u;

struct FloatLanes {
  float v[kLanes];

  FloatLanes() = default;
  // Broadcast: implicit, so scalar constants mix with packets as in GLSL.
  constexpr FloatLanes(float s) : v{s, s, s, s, s, s, s, s} {}

  float& operator[](int i) { return v[i]; }
  float operator[](int i) const { return v[i]; }

#define TESSERA_LANES_BINARY(op)                                               \
  friend FloatLanes operator op(const FloatLanes& a, const FloatLanes& b) {    \
    FloatLanes r;                                                              \
    for (int i = 0; i < kLanes; ++i) r.v[i] = a.v[i] op b.v[i];                \
    return r;                                                                  \
  }                                                                            \
  FloatLanes& operator op##=(const FloatLanes& b) { return *this = *this op b; }
  TESSERA_LANES_BINARY(+)
  TESSERA_LANES_BINARY(-)
  TESSERA_LANES_BINARY(*)
  TESSERA_LANES_BINARY(/)
#undef TESSERA_LANES_BINARY

  friend FloatLanes operator-(const FloatLanes& a) {
    FloatLanes r;
    for (int i = 0; i < kLanes; ++i) r.v[i] = -a.v[i];
    return r;
  }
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

// Lane mask of a comparison, as a packet of booleans.
struct BoolLanes {
  bool v[kLanes];
  bool operator[](int i) const { return v[i]; }
};

#define TESSERA_LANES_COMPARE(op)                                              \
  inline BoolLanes operator op(const FloatLanes& a, const FloatLanes& b) {     \
    BoolLanes r;                                                               \
    for (int i = 0; i < kLanes; ++i) r.v[i] = a.v[i] op b.v[i];                \
    return r;                                                                  \
  }
TESSERA_LANES_COMPARE(<)
TESSERA_LANES_COMPARE(<=)
TESSERA_LANES_COMPARE(>)
TESSERA_LANES_COMPARE(>=)
#undef TESSERA_LANES_COMPARE

inline BoolLanes operator&&(const BoolLanes& a, const BoolLanes& b) {
  BoolLanes r;
  for (int i = 0; i < kLanes; ++i) r.v[i] = a.v[i] && b.v[i];
  return r;
}

// Same semantics as the scalar overloads: max(a,b) = a > b ? a : b, so a NaN
// in `a` yields `b` (max(NaN, 0) == 0 keeps NaN out of clamped terms).
inline FloatLanes lanesMax(const FloatLanes& a, const FloatLanes& b) {
  FloatLanes r;
  for (int i = 0; i < kLanes; ++i) r.v[i] = a.v[i] > b.v[i] ? a.v[i] : b.v[i];
  return r;
}
inline FloatLanes lanesMin(const FloatLanes& a, const FloatLanes& b) {
  FloatLanes r;
  for (int i = 0; i < kLanes; ++i) r.v[i] = a.v[i] < b.v[i] ? a.v[i] : b.v[i];
  return r;
}
inline FloatLanes lanesSelect(const BoolLanes& c, const FloatLanes& a, const FloatLanes& b) {
  FloatLanes r;
  for (int i = 0; i < kLanes; ++i) r.v[i] = c.v[i] ? a.v[i] : b.v[i];
  return r;
}
inline FloatLanes lanesSqrt(const FloatLanes& a) {
  FloatLanes r;
  for (int i = 0; i < kLanes; ++i) r.v[i] = std::sqrt(a.v[i]);
  return r;
}
// GCC vectorizes these loops for every x86-64 level, SSE2 (the default
// build) included: the kernel is branch-free and all its selects use
// 32-bit-comparison masks.
inline FloatLanes lanesPow(const FloatLanes& a, const FloatLanes& b) {
  FloatLanes r;
  for (int i = 0; i < kLanes; ++i) r.v[i] = powLane(a.v[i], b.v[i]);
  return r;
}
inline FloatLanes lanesExp2(const FloatLanes& a) {
  FloatLanes r;
  for (int i = 0; i < kLanes; ++i) r.v[i] = exp2Lane(a.v[i]);
  return r;
}
inline FloatLanes lanesLog2(const FloatLanes& a) {
  FloatLanes r;
  for (int i = 0; i < kLanes; ++i) r.v[i] = log2Lane(a.v[i]);
  return r;
}

}  // namespace tessera::raster
