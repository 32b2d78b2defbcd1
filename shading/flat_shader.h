// flat_shader.h — the lecture's "lighting in the application": on the CPU,
// per triangle, the face normal; a colour per vertex of the face from the
// same lighting equation (so a point light still varies across the face);
// the colours are then interpolated like any vertex colour.
// Inputs: positions + indices + face normals (model frame) -> a colour (or
// front and back colours) per corner of each triangle (buildFlatCornerColors),
// drawn with the shared positions (Renderer::drawWithCornerVaryings,
// FlatConstantVertexShader). The double-precision path (double_shaders.h)
// expands 3 FlatVertex per triangle instead; FlatVertexShader draws those.
// Fragment stage: ColorFragmentShader (color_varyings.h).
// Does not: use the mesh's vertex normals (face normals only).
#pragma once

#include <algorithm>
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
#include "shading/lighting_kernels.h"
#include "shading/normals.h"

namespace tessera::shading {

// One vertex of the expanded mesh, with the colour(s) lit on the CPU (the
// double-precision path's flat draw).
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

// The application side: lights each corner of the listed triangles with the
// triangle's face normal (the lecture's vertices[i], vertices[i+1],
// vertices[i+2] with colors[i..i+2]): corner k of triangle t into out[3t + k],
// the per-corner varyings of Renderer::drawWithCornerVaryings, which draws
// the mesh's shared positions with them (no vertex array of 3 copies per
// triangle, and each position transformed once) and calls this through its
// on-demand fill with the triangles that reach setup. faceNormals[t] =
// faceNormal() of triangle t in the model frame (PreparedMesh). Each
// triangle's colours depend on its own inputs only (the kernel is lane-wise),
// so disjoint lists may run in parallel, and any list gives a triangle the
// same bits. `light` is lightPointsKernel(lighting.features or a superset,
// target). Indices must be valid (PreparedMesh checks them).
template <bool kTwoSided>
void buildFlatCornerColors(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices,
                           std::span<const glm::vec3> faceNormals, const DrawTransforms& transforms,
                           const PreparedLighting& lighting, LightPointsFn light,
                           std::span<const std::uint32_t> triangles, ColorVaryingsFor<kTwoSided, float>* out) {
  // Per corner, in scalar float as the per-vertex shaders do: the eye-space
  // position and the face's unit normal, into a batch of structure-of-arrays
  // that the kernel lights in packets of the target's width, then copied to
  // the triangles' corners.
  constexpr std::size_t kBatchTriangles = 128;
  EyePointBatch<3 * kBatchTriangles> batch;
  ColorVaryingsFor<kTwoSided, float> lit[3 * kBatchTriangles];
  for (std::size_t first = 0; first < triangles.size(); first += kBatchTriangles) {
    const std::span<const std::uint32_t> group =
        triangles.subspan(first, std::min(kBatchTriangles, triangles.size() - first));
    batch.count = 0;
    for (const std::uint32_t tri : group) {
      const glm::vec3 faceEye = transforms.normalMatrix * faceNormals[tri];
      const LaneVec3<float> n = safeNormalize(LaneVec3<float>{faceEye.x, faceEye.y, faceEye.z});
      for (std::size_t k = 0; k < 3; ++k) {
        const glm::vec3& position = positions[indices[3 * std::size_t(tri) + k]];
        batch.add(glm::vec3(transforms.eyeFromModel * glm::vec4(position, 1.0f)), n);
      }
    }
    constexpr std::size_t kStride = sizeof lit[0];
    if constexpr (kTwoSided) {
      light(lighting, lighting.front, false, batch.points(), reinterpret_cast<std::byte*>(&lit[0].front), kStride);
      light(lighting, *lighting.back, true, batch.points(), reinterpret_cast<std::byte*>(&lit[0].back), kStride);
    } else {
      light(lighting, lighting.front, false, batch.points(), reinterpret_cast<std::byte*>(&lit[0].color), kStride);
    }
    for (std::size_t i = 0; i < group.size(); ++i) {
      for (std::size_t k = 0; k < 3; ++k) out[3 * std::size_t(group[i]) + k] = lit[3 * i + k];
    }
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
