// lane_vec.h — small 3- and 4-vectors over a lane type F (float, double or
// FloatLanes), so one piece of vector math serves a single pixel, a packet
// of pixels (structure of arrays) and double-precision reference code alike.
// GLM covers matrices and application-side math; its vectors cannot hold
// FloatLanes, hence these. Operations mirror GLSL's dot/normalize/length.
#pragma once

#include "raster/lanes.h"

namespace tessera::raster {

template <class F>
struct LaneVec3 {
  F x, y, z;

  friend LaneVec3 operator+(const LaneVec3& a, const LaneVec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
  friend LaneVec3 operator-(const LaneVec3& a, const LaneVec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
  friend LaneVec3 operator-(const LaneVec3& a) { return {-a.x, -a.y, -a.z}; }
  friend LaneVec3 operator*(const LaneVec3& a, const F& s) { return {a.x * s, a.y * s, a.z * s}; }
  friend LaneVec3 operator*(const F& s, const LaneVec3& a) { return {s * a.x, s * a.y, s * a.z}; }
  friend LaneVec3 operator*(const LaneVec3& a, const LaneVec3& b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
};

template <class F>
struct LaneVec4 {
  F x, y, z, w;

  friend LaneVec4 operator+(const LaneVec4& a, const LaneVec4& b) { return {a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w}; }
  friend LaneVec4 operator*(const LaneVec4& a, const F& s) { return {a.x * s, a.y * s, a.z * s, a.w * s}; }
  friend LaneVec4 operator*(const F& s, const LaneVec4& a) { return {s * a.x, s * a.y, s * a.z, s * a.w}; }
  // Component-wise product: the lecture's product(u, v) of a light and a
  // material colour (not a matrix product).
  friend LaneVec4 operator*(const LaneVec4& a, const LaneVec4& b) { return {a.x * b.x, a.y * b.y, a.z * b.z, a.w * b.w}; }
};

template <class F>
inline F dot(const LaneVec3<F>& a, const LaneVec3<F>& b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}

template <class F>
inline F length(const LaneVec3<F>& a) {
  return lanesSqrt(dot(a, a));
}

// GLSL normalize. A zero vector yields a non-finite result, as in GLSL;
// callers that can see one (degenerate normals) guard it themselves.
template <class F>
inline LaneVec3<F> normalize(const LaneVec3<F>& a) {
  const F inv = F(1) / lanesSqrt(dot(a, a));
  return a * inv;
}

}  // namespace tessera::raster
