// phong_shader.h — the lecture's "lighting in the fragment shader": the
// eye-space position and normal are interpolated, and the lighting equation
// runs per fragment on 8-pixel packets (F = FloatLanes).
// Inputs: LitVertex (model frame) -> clip position + eye position/normal;
// packet of interpolated varyings -> linear RGBA per lane.
// Does not: interpolate L, V and distance separately as the lecture's
// shaders do (they follow from the position; one pair of varyings serves
// every light).
#pragma once

#include <glm/vec4.hpp>

#include "raster/lane_vec.h"
#include "raster/lanes.h"
#include "raster/shader_api.h"
#include "shading/draw_transforms.h"
#include "shading/fragment_kernels.h"
#include "shading/lane_math.h"
#include "shading/lighting.h"

namespace tessera::shading {

template <class F>
struct PhongVaryings {
  LaneVec3<F> posEye;     // the lecture's interpolated L and V follow from this
  LaneVec3<F> normalEye;  // the lecture's N, unit at the vertices
};

struct PhongVertexShader {
  using Vertex = LitVertex;
  template <class F>
  using Varyings = PhongVaryings<F>;

  const DrawTransforms* transforms;

  raster::ShadedVertex<Varyings<float>> shadeVertex(const Vertex& in) const {
    const glm::vec4 position(in.position, 1.0f);
    // DEVIATION (lecture, "Lighting in the Fragment Shader"): the lecture's
    // vertex shader outputs N = projection * model_view * vNormal and
    // L, V from projection * model_view * vPosition (clip space, no normal
    // matrix). We pass the eye-space position and the normal transformed by
    // the normal matrix, normalized per vertex so that vertices of a scaled
    // model weigh equally in the interpolation.
    const glm::vec3 p = glm::vec3(transforms->eyeFromModel * position);
    const glm::vec3 n = transforms->normalMatrix * in.normal;
    raster::ShadedVertex<Varyings<float>> out;
    out.posClip = transforms->clipFromModel * position;
    out.varyings.posEye = {p.x, p.y, p.z};
    out.varyings.normalEye = safeNormalize(LaneVec3<float>{n.x, n.y, n.z});
    return out;
  }
};

// kMath: the math tier of the per-fragment lighting (shading/math_tier.h);
// the fast instantiations have their own per-target kernel tables
// (shading/builtin_shaders.h, fragment_kernels_fast_*.cpp). kC: the fast
// tier's contraction; the Fused shaders exist only inside the AVX2 and
// AVX-512 fast kernels (fusedTwin, builtin_shaders.h), which a Rounded
// shader's shadeKernel reaches.
template <LightingFeatures kF, bool kTwoSided, MathTier kMath = MathTier::Exact,
          Contraction kC = Contraction::Rounded>
struct PhongFragmentShader {
  template <class F>
  using Varyings = PhongVaryings<F>;

  const PreparedLighting* lighting;  // lighting->back is set iff kTwoSided

  // Compiled once per instruction set (shading/fragment_kernels.h). Without
  // a pow the fast tier runs the exact kernel, the same code (and one fewer
  // instantiation to compile per target).
  static raster::ShadeDeferredFn shadeKernel(raster::Isa isa) {
    static_assert(kC == Contraction::Rounded, "a Fused shader is reached through its Rounded twin's kernel");
    if constexpr (kMath == MathTier::Fast && !lightingHasPow(kF)) {
      return builtinShadeKernel<PhongFragmentShader<kF, kTwoSided, MathTier::Exact>>(isa);
    } else {
      return builtinShadeKernel<PhongFragmentShader>(isa);
    }
  }
  // Per lane a function of its varyings and the facing only: small
  // triangles may share packets (raster/shader_api.h).
  static constexpr bool kPacketsMayMixTriangles = true;

  // Any packet width N (raster/shader_api.h: WideFragmentShader).
  template <int N>
  LaneVec4<raster::BasicFloatLanes<N>> shadeFragments(const Varyings<raster::BasicFloatLanes<N>>& in,
                                                      const raster::BasicFragmentContext<N>& ctx) const {
    using FloatLanes = raster::BasicFloatLanes<N>;
    // The lecture's NN = normalize(N): interpolation shortens unit normals.
    const LaneVec3<FloatLanes> n = safeNormalize<kC>(in.normalEye);
    if constexpr (kTwoSided) {
      // Two-sided: back faces are lit with the flipped normal and the back
      // material (the facing is the same for all lanes of a packet).
      if (!ctx.frontFacing) return evaluateLighting<kF, FloatLanes, kMath, kC>(*lighting, *lighting->back, in.posEye, -n);
    } else {
      (void)ctx;
    }
    // One-sided (OpenGL's default): every face, front or back, is lit with
    // the front material and the unflipped normal.
    return evaluateLighting<kF, FloatLanes, kMath, kC>(*lighting, lighting->front, in.posEye, n);
  }
};

}  // namespace tessera::shading
