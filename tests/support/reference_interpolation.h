// reference_interpolation.h — double-precision oracles for what a pixel of a
// triangle should see: perspective-correct weights solved in clip space, and
// Sutherland-Hodgman clipping of a clip-space polygon against one plane.
//
// Clip-space triangle + pixel centre -> the weights alpha with
// sum(alpha_k V_k) projecting onto the centre (the homogeneous definition,
// not the pipeline's screen-space formula). Does not: snap or rasterize.
#pragma once

#include <functional>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "tests/support/reference_raster.h"

namespace tessera::testing {

// NDC of the centre of pixel (px, py) (inverse of the issue-2 viewport).
inline glm::dvec2 ndcOfPixelCentre(int px, int py, int width, int height) {
  return ndcFromWindow({px + 0.5, py + 0.5}, width, height);
}

// Weights alpha (sum 1) of the clip-space point P = sum alpha_k v_k whose
// projection P.xy / P.w is `posNdc`: P.x - x P.w = 0, P.y - y P.w = 0.
// These are the perspective-correct barycentrics: a varying interpolated
// smoothly takes the value sum alpha_k varying_k there.
inline glm::dvec3 clipBarycentrics(const glm::dvec4 (&v)[3], glm::dvec2 posNdc) {
  glm::dmat3 m;  // column k = constraint coefficients of alpha_k (glm is column-major)
  for (int k = 0; k < 3; ++k) {
    m[k] = glm::dvec3(v[k].x - posNdc.x * v[k].w, v[k].y - posNdc.y * v[k].w, 1.0);
  }
  return glm::inverse(m) * glm::dvec3(0.0, 0.0, 1.0);
}

// A clip-space polygon vertex with its varyings.
struct ClipVertexD {
  glm::dvec4 pos;
  std::vector<double> varyings;
};

// Keeps the part of `polygon` where distance(pos) >= 0 (Sutherland-Hodgman),
// interpolating varyings linearly in clip space.
inline std::vector<ClipVertexD> clipPolygonD(const std::vector<ClipVertexD>& polygon,
                                             const std::function<double(const glm::dvec4&)>& distance) {
  std::vector<ClipVertexD> out;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const ClipVertexD& a = polygon[i];
    const ClipVertexD& b = polygon[(i + 1) % polygon.size()];
    const double da = distance(a.pos), db = distance(b.pos);
    if (da >= 0) out.push_back(a);
    if ((da >= 0) != (db >= 0)) {
      const double t = da / (da - db);
      ClipVertexD v{a.pos + t * (b.pos - a.pos), a.varyings};
      for (std::size_t j = 0; j < v.varyings.size(); ++j) v.varyings[j] += t * (b.varyings[j] - a.varyings[j]);
      out.push_back(v);
    }
  }
  return out;
}

// Window position (double, y down) of a clip-space point.
inline glm::dvec2 windowOfClip(const glm::dvec4& p, int width, int height) {
  return windowFromNdc({p.x / p.w, p.y / p.w}, width, height);
}

}  // namespace tessera::testing
