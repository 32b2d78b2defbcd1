// lane_math.h — the few lane-generic vector helpers shading needs beyond
// raster/lane_vec.h: broadcasting uniforms into lanes, a normalize that
// cannot produce NaN, lane-wise selection of vectors, and the per-tier
// choices of pow and of a product plus a sum (mulAdd, dotFor).
// Inputs: LaneVec3<F> / glm values; outputs: LaneVec3<F> / LaneVec4<F>.
// Does not: add operations to raster/ (its lane types stay minimal).
#pragma once

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "raster/lane_vec.h"
#include "raster/lane_fast_math.h"
#include "raster/lanes.h"
#include "shading/math_tier.h"

namespace tessera::shading {

using raster::LaneVec3;
using raster::LaneVec4;

// A uniform (per-draw) vector broadcast to every lane (float tables into
// float or FloatLanes, double tables into double).
template <class F, class T, glm::qualifier Q>
inline LaneVec3<F> broadcast(const glm::vec<3, T, Q>& a) {
  return {F(a.x), F(a.y), F(a.z)};
}

// select(c, a, b) per component: a where c holds, else b.
template <class F, class Cond>
inline LaneVec3<F> lanesSelect(const Cond& c, const LaneVec3<F>& a, const LaneVec3<F>& b) {
  using raster::lanesSelect;
  return {lanesSelect(c, a.x, b.x), lanesSelect(c, a.y, b.y), lanesSelect(c, a.z, b.z)};
}

// a * b + c in contraction kC (shading/math_tier.h): rounded twice, or
// fused and rounded once (raster::kernelFusedMulAdd: Fused packets exist
// only inside the AVX2 and AVX-512 kernels; scalar float anywhere).
template <Contraction kC, class F>
[[gnu::always_inline]] inline F mulAdd(const F& a, const F& b, const F& c) {
  if constexpr (kC == Contraction::Fused) {
    return raster::kernelFusedMulAdd(a, b, c);
  } else {
    return a * b + c;
  }
}

// dot(a, b) in contraction kC: Rounded is raster::dot's
// (a.x b.x + a.y b.y) + a.z b.z; Fused accumulates the same products in
// the same order, fma(a.z, b.z, fma(a.y, b.y, a.x b.x)): two roundings
// fewer, error within gamma_2 |a|.|b| instead of gamma_3 (Higham, 2nd ed.,
// 3.1).
template <Contraction kC, class F>
[[gnu::always_inline]] inline F dotFor(const LaneVec3<F>& a, const LaneVec3<F>& b) {
  if constexpr (kC == Contraction::Fused) {
    return mulAdd<kC>(a.z, b.z, mulAdd<kC>(a.y, b.y, a.x * b.x));
  } else {
    return dot(a, b);
  }
}

// normalize(a), except that a zero vector yields the zero vector instead of
// NaN. Zero vectors do occur: a surface point exactly at the eye (v), a point
// light exactly on the surface (l), interpolation between opposite normals
// (n), l = -v (Blinn's h). A zero result then contributes nothing to the
// dot products, which keeps NaN out of the framebuffer. The test is
// `dot(a, a) > 0` (no epsilon): any positive float, denormals included, has a
// finite 1/sqrt, and the scaled components stay finite because |a_i|^2 <= dot(a, a)
// (in both contractions: a fused dot(a, a) is a sum of the same non-negative
// products, rounded fewer times, and rounding is monotone).
template <Contraction kC = Contraction::Rounded, class F>
inline LaneVec3<F> safeNormalize(const LaneVec3<F>& a) {
  using raster::lanesSelect;
  using raster::lanesSqrt;
  const F lengthSquared = dotFor<kC>(a, a);
  const F inv = lanesSelect(lengthSquared > F(0), F(1) / lanesSqrt(lengthSquared), F(0));
  return a * inv;
}

// The tier's pow with a per-draw exponent (lanesPowUniformExponent's
// domain: base >= 0 finite, exponent >= 0 finite). Exact is the only tier
// for double (the ground truth).
template <MathTier kMath, class F, class E>
inline F powUniformExponentFor(const F& base, E exponent) {
  if constexpr (kMath == MathTier::Fast) {
    return raster::lanesFastPowUniformExponent(base, exponent);
  } else {
    return raster::lanesPowUniformExponent(base, exponent);
  }
}

}  // namespace tessera::shading
