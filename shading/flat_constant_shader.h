// flat_constant_shader.h — flat shading with one colour per face: each
// triangle is lit once on the CPU at its centroid with its face normal
// (the lecture's "constant diffuse shading"); no varyings are interpolated,
// the fragment stage looks the face's colour up by primitive ID.
// Inputs: positions + indices + face normals -> a colour per face (buildFaceColors);
// model-frame position -> clip position; primitive ID -> colour.
// Does not: vary within a face, even under a point light (use flat for that).
#pragma once

#include <algorithm>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "raster/lane_vec.h"
#include "raster/lanes.h"
#include "raster/shader_api.h"
#include "shading/fragment_kernels.h"
#include "shading/draw_transforms.h"
#include "shading/lane_math.h"
#include "shading/lighting.h"
#include "shading/lighting_kernels.h"
#include "shading/normals.h"

namespace tessera::shading {

// No varyings. Stands in for raster::NoVaryings, which fails
// raster::VaryingsFamily's `alignof(Varyings<float>) == alignof(float)`
// (an empty struct has alignment 1; reported to the raster owner, issue 2).
// alignas(float) satisfies it; std::is_empty_v still holds, so the pipeline
// interpolates 0 floats.
template <class F>
struct alignas(float) FlatConstantVaryings {};

// Colour of the listed faces lit with `material` (lighting.front or
// *lighting.back), at the eye-space centroid, with the face normal
// (faceNormals[t], model frame; flipped when `flipNormal`, for the back side
// of two-sided lighting), into colors[t]. A face's colour depends on its own
// inputs only (the kernel is lane-wise), so disjoint lists may run in
// parallel and any list gives it the same bits; the draw calls this through
// its on-demand fill with the triangles that reach setup. `light` is
// lightPointsKernel(lighting.features or a superset, target). Indices must
// be valid.
inline void buildFaceColors(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices,
                            std::span<const glm::vec3> faceNormals, const DrawTransforms& transforms,
                            const PreparedLighting& lighting, LightPointsFn light, const MaterialTerms& material,
                            bool flipNormal, std::span<const std::uint32_t> triangles, glm::vec4* colors) {
  // Centroid and normal per face in scalar float, lit in packets by the
  // kernel, then copied to the faces.
  constexpr std::size_t kBatch = 256;
  EyePointBatch<kBatch> batch;
  glm::vec4 lit[kBatch];
  for (std::size_t first = 0; first < triangles.size(); first += kBatch) {
    const std::span<const std::uint32_t> group = triangles.subspan(first, std::min(kBatch, triangles.size() - first));
    batch.count = 0;
    for (const std::uint32_t t : group) {
      const glm::vec3& p0 = positions[indices[3 * std::size_t(t)]];
      const glm::vec3& p1 = positions[indices[3 * std::size_t(t) + 1]];
      const glm::vec3& p2 = positions[indices[3 * std::size_t(t) + 2]];
      const glm::vec3 faceEye = transforms.normalMatrix * faceNormals[t];
      const LaneVec3<float> n = safeNormalize(LaneVec3<float>{faceEye.x, faceEye.y, faceEye.z});
      const glm::vec3 centroid = (p0 + p1 + p2) / 3.0f;
      batch.add(glm::vec3(transforms.eyeFromModel * glm::vec4(centroid, 1.0f)), n);
    }
    light(lighting, material, flipNormal, batch.points(), reinterpret_cast<std::byte*>(lit), sizeof(glm::vec4));
    for (std::size_t i = 0; i < group.size(); ++i) colors[group[i]] = lit[i];
  }
}

struct FlatConstantVertexShader {
  using Vertex = glm::vec3;  // the mesh's positions, used in place
  template <class F>
  using Varyings = FlatConstantVaryings<F>;

  const DrawTransforms* transforms;

  raster::ShadedVertex<Varyings<float>> shadeVertex(const Vertex& in) const {
    return {transforms->clipFromModel * glm::vec4(in, 1.0f), {}};
  }
};

template <bool kTwoSided>
struct FlatConstantFragmentShader {
  template <class F>
  using Varyings = FlatConstantVaryings<F>;

  const glm::vec4* frontColors;  // one per triangle of the draw
  const glm::vec4* backColors;   // set iff kTwoSided
  std::uint32_t firstPrimitiveId;

  // Compiled once per instruction set (shading/fragment_kernels.h).
  static raster::ShadeDeferredFn shadeKernel(raster::Isa isa) { return builtinShadeKernel<FlatConstantFragmentShader>(isa); }



  // Any packet width N (raster/shader_api.h: WideFragmentShader).
  template <int N>
  LaneVec4<raster::BasicFloatLanes<N>> shadeFragments(const Varyings<raster::BasicFloatLanes<N>>&,
                                                      const raster::BasicFragmentContext<N>& ctx) const {
    using FloatLanes = raster::BasicFloatLanes<N>;
    const std::uint32_t face = ctx.primitiveId - firstPrimitiveId;
    const glm::vec4& c = (kTwoSided && !ctx.frontFacing) ? backColors[face] : frontColors[face];
    return {FloatLanes(c.r), FloatLanes(c.g), FloatLanes(c.b), FloatLanes(c.a)};
  }
};

}  // namespace tessera::shading
