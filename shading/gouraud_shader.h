// gouraud_shader.h — the lecture's "lighting in the vertex shader": the
// lighting equation per vertex, the colour interpolated across the triangle.
// Inputs: LitVertex (model frame) -> clip position + lit colour(s).
// Fragment stage: ColorFragmentShader (color_varyings.h).
// Does not: light per fragment (phong_shader.h) or use face normals (flat).
#pragma once

#include <glm/vec4.hpp>

#include "raster/shader_api.h"
#include "shading/color_varyings.h"
#include "shading/draw_transforms.h"
#include "shading/lane_math.h"
#include "shading/lighting.h"

namespace tessera::shading {

template <LightingFeatures kF, bool kTwoSided>
struct GouraudVertexShader {
  using Vertex = LitVertex;
  template <class F>
  using Varyings = ColorVaryingsFor<kTwoSided, F>;

  const DrawTransforms* transforms;
  const PreparedLighting* lighting;  // lighting->back is set iff kTwoSided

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
};

}  // namespace tessera::shading
