// gouraud_shader.h — the lecture's "lighting in the vertex shader": the
// lighting equation per vertex, the colour interpolated across the triangle.
// Inputs: LitVertex (model frame) -> clip position + lit colour(s).
// Fragment stage: ColorFragmentShader (color_varyings.h).
// Does not: light per fragment (phong_shader.h) or use face normals (flat).
#pragma once

#include <cstddef>
#include <cstring>
#include <span>

#include <glm/vec4.hpp>

#include "raster/shader_api.h"
#include "shading/color_varyings.h"
#include "shading/draw_transforms.h"
#include "shading/lane_math.h"
#include "shading/lighting.h"
#include "shading/lighting_kernels.h"

namespace tessera::shading {

template <LightingFeatures kF, bool kTwoSided>
struct GouraudVertexShader {
  using Vertex = LitVertex;
  template <class F>
  using Varyings = ColorVaryingsFor<kTwoSided, F>;

  const DrawTransforms* transforms;
  const PreparedLighting* lighting;  // lighting->back is set iff kTwoSided
  // lightPointsKernel(kF or lighting->features, target), for shadeVertices;
  // null: shadeVertices lights one vertex at a time, as shadeVertex.
  LightPointsFn light = nullptr;

  raster::ShadedVertex<Varyings<float>> shadeVertex(const Vertex& in) const {
    const glm::vec4 position(in.position, 1.0f);
    // DEVIATION (lecture, "Lighting in the vertex shader"): the lecture
    // computes N = normalize(projection * model_view * vNormal) and
    // L = projection * model_view * (light_position - vPosition), i.e. it
    // lights in clip space, where the projection's shear and perspective
    // distort angles and distances, and it transforms normals by the
    // model-view instead of the normal matrix, which is wrong under
    // non-uniform scale. We light in eye space: positions by eyeFromModel,
    // normals by transpose(inverse(mat3(eyeFromModel))); the projection is
    // used for gl_Position only.
    const glm::vec3 p = glm::vec3(transforms->eyeFromModel * position);
    const glm::vec3 nEye = transforms->normalMatrix * in.normal;
    const LaneVec3<float> posEye{p.x, p.y, p.z};
    const LaneVec3<float> n = safeNormalize(LaneVec3<float>{nEye.x, nEye.y, nEye.z});

    raster::ShadedVertex<Varyings<float>> out;
    out.posClip = transforms->clipFromModel * position;
    if constexpr (kTwoSided) {
      // OpenGL two-sided lighting: the back colour uses the back material
      // and the flipped normal; the fragment stage picks by facing.
      out.varyings.front = evaluateLighting<kF, float>(*lighting, lighting->front, posEye, n);
      out.varyings.back = evaluateLighting<kF, float>(*lighting, *lighting->back, posEye, -n);
    } else {
      out.varyings.color = evaluateLighting<kF, float>(*lighting, lighting->front, posEye, n);
    }
    return out;
  }

  // shadeVertex over a range (raster::BatchVertexShader): positions and
  // normals transformed per vertex exactly as above, the lighting in packets
  // of the target's width by the kernel, which gives the same bits per point.
  void shadeVertices(std::span<const Vertex> in, float* out) const {
    constexpr std::size_t kStride = 4 + std::size_t(raster::kVaryingFloats<Varyings<float>>);
    if (light == nullptr) {
      for (std::size_t i = 0; i < in.size(); ++i) {
        const raster::ShadedVertex<Varyings<float>> v = shadeVertex(in[i]);
        static_assert(sizeof v == kStride * sizeof(float));
        std::memcpy(out + i * kStride, &v, sizeof v);
      }
      return;
    }
    constexpr std::size_t kBatch = 256;
    EyePointBatch<kBatch> batch;
    for (std::size_t first = 0; first < in.size(); first += kBatch) {
      const std::size_t count = in.size() - first < kBatch ? in.size() - first : kBatch;
      batch.count = 0;
      for (std::size_t i = 0; i < count; ++i) {
        const Vertex& vertex = in[first + i];
        const glm::vec4 position(vertex.position, 1.0f);
        const glm::vec3 nEye = transforms->normalMatrix * vertex.normal;
        const glm::vec4 posClip = transforms->clipFromModel * position;
        std::memcpy(out + (first + i) * kStride, &posClip, sizeof posClip);
        batch.add(glm::vec3(transforms->eyeFromModel * position), safeNormalize(LaneVec3<float>{nEye.x, nEye.y, nEye.z}));
      }
      const EyePoints points = batch.points();
      // The colour varyings start at float 4; the back colour follows the front.
      std::byte* colours = reinterpret_cast<std::byte*>(out + first * kStride + 4);
      light(*lighting, lighting->front, false, points, colours, kStride * sizeof(float));
      if constexpr (kTwoSided) {
        light(*lighting, *lighting->back, true, points, colours + sizeof(glm::vec4), kStride * sizeof(float));
      }
    }
  }
};

}  // namespace tessera::shading
