// double_shaders.h — the `--precision double` variants of the four shading
// paths (flat_constant, flat, gouraud, phong): the same coverage as the float
// paths (clip positions come from the same float matrices, so the same
// pixels are covered by the same triangles), but every lighting evaluation
// runs in double: evaluateLighting<kF, double> on tables built by
// prepareLighting<double> — the ONE equation of lighting.h, instantiated on
// double lanes. Used to separate arithmetic error (float vs double at the
// same surface point) from discretization error (tessellation, path).
// What stays float: the mesh positions and normals (as loaded), the
// clip-space positions and everything the rasterizer does, and the
// interpolation of varyings (the pipeline interpolates floats). Per path:
//   phong        vertex: eye position/normal in double, rounded to float
//                varyings; fragment: each lane's interpolated float varyings
//                converted to double, normalized and lit in double, the
//                colour rounded to float.
//   gouraud      vertex lighting in double, the colour rounded to float and
//                interpolated in float (ColorFragmentShader).
//   flat         application-side lighting in double (face normal, eye
//                positions), colours rounded to float, then as the float path.
//   flat_constant the face colours in double, rounded to float.
// Does not: join the per-ISA kernel list (shading/builtin_shaders.h): the
// double fragment shader runs the pipeline's portable pass-2 instantiation.
#pragma once

#include <cstdint>
#include <span>
#include <type_traits>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "raster/lane_vec.h"
#include "raster/lanes.h"
#include "raster/shader_api.h"
#include "shading/color_varyings.h"
#include "shading/draw_transforms.h"
#include "shading/flat_shader.h"
#include "shading/lane_math.h"
#include "shading/lighting.h"
#include "shading/phong_shader.h"

namespace tessera::shading {

using PreparedLightingDouble = BasicPreparedLighting<double>;

// The lighting matrices in double: the product eyeFromWorld * worldFromModel
// of the float inputs, formed in double, and its normal matrix (cofactor
// times sign of the determinant, as shading::normalMatrix, in double).
struct DoubleDrawTransforms {
  glm::dmat4 eyeFromModel{1.0};
  glm::dmat3 normalMatrix{1.0};
};

inline glm::dmat3 normalMatrixDouble(const glm::dmat4& eyeFromModel) {
  const glm::dmat3 m(eyeFromModel);
  const glm::dmat3 cofactor(glm::cross(m[1], m[2]), glm::cross(m[2], m[0]), glm::cross(m[0], m[1]));
  const double det = glm::dot(m[0], cofactor[0]);
  return det < 0.0 ? -cofactor : cofactor;
}

inline LaneVec3<double> toLanes(const glm::dvec3& a) { return {a.x, a.y, a.z}; }
inline glm::vec4 roundToFloat(const LaneVec4<double>& c) { return {float(c.x), float(c.y), float(c.z), float(c.w)}; }
inline LaneVec4<float> roundToFloatLanes(const LaneVec4<double>& c) {
  return {float(c.x), float(c.y), float(c.z), float(c.w)};
}

// --- phong ------------------------------------------------------------------

struct PhongVertexShaderDouble {
  using Vertex = LitVertex;
  template <class F>
  using Varyings = PhongVaryings<F>;

  const DrawTransforms* transforms;  // float: clip position only (same coverage as the float path)
  const DoubleDrawTransforms* doubleTransforms;

  raster::ShadedVertex<Varyings<float>> shadeVertex(const Vertex& in) const {
    const glm::dvec3 p = glm::dvec3(doubleTransforms->eyeFromModel * glm::dvec4(glm::dvec3(in.position), 1.0));
    const glm::dvec3 nEye = doubleTransforms->normalMatrix * glm::dvec3(in.normal);
    const LaneVec3<double> n = safeNormalize(toLanes(nEye));
    raster::ShadedVertex<Varyings<float>> out;
    out.posClip = transforms->clipFromModel * glm::vec4(in.position, 1.0f);
    // The varyings are interpolated in float by the pipeline.
    out.varyings.posEye = {float(p.x), float(p.y), float(p.z)};
    out.varyings.normalEye = {float(n.x), float(n.y), float(n.z)};
    return out;
  }
};

template <LightingFeatures kF, bool kTwoSided>
struct PhongFragmentShaderDouble {
  template <class F>
  using Varyings = PhongVaryings<F>;

  const PreparedLightingDouble* lighting;  // lighting->back is set iff kTwoSided

  LaneVec4<raster::FloatLanes> shadeFragments(const Varyings<raster::FloatLanes>& in,
                                              const raster::FragmentContext& ctx) const {
    const bool back = kTwoSided && !ctx.frontFacing;
    LaneVec4<raster::FloatLanes> out;
    for (int i = 0; i < raster::kLanes; ++i) {
      const LaneVec3<double> p{double(in.posEye.x[i]), double(in.posEye.y[i]), double(in.posEye.z[i])};
      const LaneVec3<double> n =
          safeNormalize(LaneVec3<double>{double(in.normalEye.x[i]), double(in.normalEye.y[i]), double(in.normalEye.z[i])});
      const LaneVec4<double> c = back ? evaluateLighting<kF, double>(*lighting, *lighting->back, p, -n)
                                      : evaluateLighting<kF, double>(*lighting, lighting->front, p, n);
      out.x[i] = float(c.x);
      out.y[i] = float(c.y);
      out.z[i] = float(c.z);
      out.w[i] = float(c.w);
    }
    return out;
  }
};

// --- gouraud ----------------------------------------------------------------

template <LightingFeatures kF, bool kTwoSided>
struct GouraudVertexShaderDouble {
  using Vertex = LitVertex;
  template <class F>
  using Varyings = ColorVaryingsFor<kTwoSided, F>;

  const DrawTransforms* transforms;  // float: clip position only
  const DoubleDrawTransforms* doubleTransforms;
  const PreparedLightingDouble* lighting;

  raster::ShadedVertex<Varyings<float>> shadeVertex(const Vertex& in) const {
    const glm::dvec3 p = glm::dvec3(doubleTransforms->eyeFromModel * glm::dvec4(glm::dvec3(in.position), 1.0));
    const glm::dvec3 nEye = doubleTransforms->normalMatrix * glm::dvec3(in.normal);
    const LaneVec3<double> posEye = toLanes(p);
    const LaneVec3<double> n = safeNormalize(toLanes(nEye));
    raster::ShadedVertex<Varyings<float>> out;
    out.posClip = transforms->clipFromModel * glm::vec4(in.position, 1.0f);
    if constexpr (kTwoSided) {
      out.varyings.front = roundToFloatLanes(evaluateLighting<kF, double>(*lighting, lighting->front, posEye, n));
      out.varyings.back = roundToFloatLanes(evaluateLighting<kF, double>(*lighting, *lighting->back, posEye, -n));
    } else {
      out.varyings.color = roundToFloatLanes(evaluateLighting<kF, double>(*lighting, lighting->front, posEye, n));
    }
    return out;
  }
};

// --- flat and flat_constant (application side) --------------------------------

// The face normal in double, unnormalized ((p1 - p0) x (p2 - p0); the zero
// vector for a degenerate face; normalized after the normal matrix).
inline glm::dvec3 faceNormalDouble(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2) {
  const glm::dvec3 a(p0), b(p1), c(p2);
  return glm::cross(b - a, c - a);
}

// As buildFlatVertices, in double; the colours rounded to float.
template <LightingFeatures kF, bool kTwoSided>
std::vector<FlatVertexFor<kTwoSided>> buildFlatVerticesDouble(std::span<const glm::vec3> positions,
                                                               std::span<const std::uint32_t> indices,
                                                               const DoubleDrawTransforms& transforms,
                                                               const PreparedLightingDouble& lighting) {
  std::vector<FlatVertexFor<kTwoSided>> out(indices.size());
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    const glm::dvec3 face = faceNormalDouble(positions[indices[t]], positions[indices[t + 1]], positions[indices[t + 2]]);
    const LaneVec3<double> n = safeNormalize(toLanes(transforms.normalMatrix * face));
    for (std::size_t k = 0; k < 3; ++k) {
      const glm::vec3& position = positions[indices[t + k]];
      const LaneVec3<double> posEye =
          toLanes(glm::dvec3(transforms.eyeFromModel * glm::dvec4(glm::dvec3(position), 1.0)));
      FlatVertexFor<kTwoSided>& v = out[t + k];
      v.position = position;
      v.front = roundToFloat(evaluateLighting<kF, double>(lighting, lighting.front, posEye, n));
      if constexpr (kTwoSided) v.back = roundToFloat(evaluateLighting<kF, double>(lighting, *lighting.back, posEye, -n));
    }
  }
  return out;
}

// As buildFaceColors, in double (centroid and face normal); rounded to float.
template <LightingFeatures kF>
std::vector<glm::vec4> buildFaceColorsDouble(std::span<const glm::vec3> positions,
                                             std::span<const std::uint32_t> indices,
                                             const DoubleDrawTransforms& transforms,
                                             const PreparedLightingDouble& lighting,
                                             const BasicMaterialTerms<double>& material, bool flipNormal) {
  std::vector<glm::vec4> colors(indices.size() / 3);
  for (std::size_t t = 0; t < colors.size(); ++t) {
    const glm::vec3& p0 = positions[indices[3 * t]];
    const glm::vec3& p1 = positions[indices[3 * t + 1]];
    const glm::vec3& p2 = positions[indices[3 * t + 2]];
    LaneVec3<double> n = safeNormalize(toLanes(transforms.normalMatrix * faceNormalDouble(p0, p1, p2)));
    if (flipNormal) n = -n;
    const glm::dvec3 centroid = (glm::dvec3(p0) + glm::dvec3(p1) + glm::dvec3(p2)) / 3.0;
    const LaneVec3<double> c = toLanes(glm::dvec3(transforms.eyeFromModel * glm::dvec4(centroid, 1.0)));
    colors[t] = roundToFloat(evaluateLighting<kF, double>(lighting, material, c, n));
  }
  return colors;
}

}  // namespace tessera::shading
