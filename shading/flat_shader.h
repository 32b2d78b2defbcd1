// flat_shader.h — the lecture's "lighting in the application": on the CPU,
// per triangle, the face normal; a colour per vertex of the face from the
// same lighting equation (so a point light still varies across the face);
// the colours are then interpolated like any vertex colour.
// Inputs: positions + indices + face normals (model frame) -> 3 unique
// FlatVertex per triangle (buildFlatVertices); FlatVertex -> clip position + colour(s).
// Fragment stage: ColorFragmentShader (color_varyings.h).
// Does not: use the mesh's vertex normals (face normals only).
#pragma once

#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "raster/shader_api.h"
#include "shading/color_varyings.h"
#include "shading/draw_transforms.h"
#include "shading/lane_math.h"
#include "shading/lighting.h"
#include "shading/normals.h"

namespace tessera::shading {

// One vertex of the expanded mesh, with the colour(s) lit on the CPU.
struct FlatVertex {
  glm::vec3 position;  // model frame
  glm::vec4 front;
};
struct FlatTwoSidedVertex {
  glm::vec3 position;
  glm::vec4 front;
  glm::vec4 back;
};

template <bool kTwoSided>
using FlatVertexFor = std::conditional_t<kTwoSided, FlatTwoSidedVertex, FlatVertex>;

inline LaneVec4<float> toLanes(const glm::vec4& c) { return {c.r, c.g, c.b, c.a}; }
inline glm::vec4 toGlm(const LaneVec4<float>& c) { return {c.x, c.y, c.z, c.w}; }

// The application side: expands the indexed mesh to 3 vertices per triangle
// (the lecture's vertices[i], vertices[i+1], vertices[i+2] with colors[i..i+2])
// and lights each with the triangle's face normal, for triangles
// [firstTriangle, endTriangle) into out[3 * firstTriangle ...]. Vertex 3t+k is
// corner k of triangle t, so the draw's index list is 0, 1, 2, ... and
// primitive IDs are unchanged. faceNormals[t] = faceNormal() of triangle t
// in the model frame (PreparedMesh). Each triangle depends on its own inputs
// only, so disjoint ranges may run in parallel with identical results.
// Indices must be valid (PreparedMesh checks them).
template <LightingFeatures kF, bool kTwoSided>
void buildFlatVertices(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices,
                       std::span<const glm::vec3> faceNormals, const DrawTransforms& transforms,
                       const PreparedLighting& lighting, std::size_t firstTriangle, std::size_t endTriangle,
                       FlatVertexFor<kTwoSided>* out) {
  using raster::FloatLanes;
  using raster::kLanes;
  // Per corner: the eye-space position and the face's unit normal, computed
  // as one vertex at a time; the lighting then runs on packets of kLanes
  // corners (evaluateLighting is bit-identical per lane to its float
  // instantiation, lighting.h), the remainder one corner at a time.
  auto normalOf = [&](std::size_t tri) {
    const glm::vec3 faceEye = transforms.normalMatrix * faceNormals[tri];
    return safeNormalize(LaneVec3<float>{faceEye.x, faceEye.y, faceEye.z});
  };
  auto posEyeOf = [&](std::size_t corner) {
    const glm::vec3& position = positions[indices[corner]];
    out[corner].position = position;
    const glm::vec3 p = glm::vec3(transforms.eyeFromModel * glm::vec4(position, 1.0f));
    return LaneVec3<float>{p.x, p.y, p.z};
  };
  const std::size_t firstCorner = 3 * firstTriangle, endCorner = 3 * endTriangle;
  std::size_t corner = firstCorner;
  for (; corner + kLanes <= endCorner; corner += kLanes) {
    LaneVec3<FloatLanes> posEye, n;
    LaneVec3<float> face = normalOf(corner / 3);
    for (int l = 0; l < kLanes; ++l) {
      const std::size_t c = corner + std::size_t(l);
      if (l > 0 && c % 3 == 0) face = normalOf(c / 3);
      const LaneVec3<float> p = posEyeOf(c);
      posEye.x[l] = p.x;
      posEye.y[l] = p.y;
      posEye.z[l] = p.z;
      n.x[l] = face.x;
      n.y[l] = face.y;
      n.z[l] = face.z;
    }
    const LaneVec4<FloatLanes> front = evaluateLighting<kF, FloatLanes>(lighting, lighting.front, posEye, n);
    for (int l = 0; l < kLanes; ++l) out[corner + std::size_t(l)].front = {front.x[l], front.y[l], front.z[l], front.w[l]};
    if constexpr (kTwoSided) {
      const LaneVec4<FloatLanes> back = evaluateLighting<kF, FloatLanes>(lighting, *lighting.back, posEye, -n);
      for (int l = 0; l < kLanes; ++l) out[corner + std::size_t(l)].back = {back.x[l], back.y[l], back.z[l], back.w[l]};
    }
  }
  for (; corner < endCorner; ++corner) {
    const LaneVec3<float> n = normalOf(corner / 3);
    const LaneVec3<float> posEye = posEyeOf(corner);
    FlatVertexFor<kTwoSided>& v = out[corner];
    v.front = toGlm(evaluateLighting<kF, float>(lighting, lighting.front, posEye, n));
    if constexpr (kTwoSided) v.back = toGlm(evaluateLighting<kF, float>(lighting, *lighting.back, posEye, -n));
  }
}

// Vertex stage of the flat path: transforms the position, passes the
// application's colour(s) through.
template <bool kTwoSided>
struct FlatVertexShader {
  using Vertex = FlatVertexFor<kTwoSided>;
  template <class F>
  using Varyings = ColorVaryingsFor<kTwoSided, F>;

  const DrawTransforms* transforms;

  raster::ShadedVertex<Varyings<float>> shadeVertex(const Vertex& in) const {
    raster::ShadedVertex<Varyings<float>> out;
    out.posClip = transforms->clipFromModel * glm::vec4(in.position, 1.0f);
    if constexpr (kTwoSided) {
      out.varyings.front = toLanes(in.front);
      out.varyings.back = toLanes(in.back);
    } else {
      out.varyings.color = toLanes(in.front);
    }
    return out;
  }
};

}  // namespace tessera::shading
