// lighting_reference.h — an independent double-precision evaluation of the
// lecture's lighting equation, the oracle of the shading tests.
// Written from the lecture directly (angles by acos, no shared code with
// shading/lighting.h): eye-space point + unit normal + the scene's lights and
// material -> RGBA, plus the distance to the nearest discontinuity of the
// equation (l.n = 0, the spot cone's edge), where float and double may
// legitimately fall on different sides.
// Does not: clamp (callers clamp where they compare with the framebuffer).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/glm.hpp>

#include "shading/light.h"

namespace tessera::testing {

struct ReferenceColor {
  glm::dvec4 color;
  double margin = std::numeric_limits<double>::infinity();  // radians / cosine units to the nearest discontinuity
};

inline glm::dvec4 clampReference(glm::dvec4 c) { return glm::clamp(c, glm::dvec4(0.0), glm::dvec4(1.0)); }

inline ReferenceColor referenceLighting(const shading::LightingEnvironment& env, const glm::dmat4& eyeFromWorld,
                                        const shading::Material& m, const glm::dvec3& p, const glm::dvec3& n) {
  ReferenceColor out;
  const glm::dvec3 ka(m.ambient), kd(m.diffuse), ks(m.specular);
  glm::dvec3 sum = glm::dvec3(m.emission) + glm::dvec3(env.globalAmbient) * ka;
  const double pLength = glm::length(p);
  const glm::dvec3 v = pLength > 0.0 ? -p / pLength : glm::dvec3(0.0);
  for (const shading::Light& light : env.lights) {
    const bool world = light.frame == shading::LightFrame::World;
    const glm::dmat4 eyeFromLight = world ? eyeFromWorld : glm::dmat4(1.0);
    const glm::dvec4 position = eyeFromLight * glm::dvec4(light.position);
    sum += ka * glm::dvec3(light.ambient);  // per-light ambient: never attenuated nor spotted (lecture)

    glm::dvec3 l;
    double f = 1.0;
    if (light.position.w == 1.0f) {
      const glm::dvec3 toLight = glm::dvec3(position) - p;
      const double d = glm::length(toLight);
      l = toLight / d;
      f = 1.0 / (double(light.attenuation.x) + double(light.attenuation.y) * d + double(light.attenuation.z) * d * d);
    } else {
      l = glm::normalize(glm::dvec3(position));
    }
    double spot = 1.0;
    if (light.spot && light.spot->cutoffDegrees != 180.0f) {
      const glm::dvec3 axis = glm::normalize(glm::dvec3(eyeFromLight * glm::dvec4(glm::dvec3(light.spot->direction), 0.0)));
      const double cosTheta = glm::dot(-l, axis);
      const double theta = std::acos(std::clamp(cosTheta, -1.0, 1.0));
      const double cutoff = double(light.spot->cutoffDegrees) * M_PI / 180.0;
      out.margin = std::min(out.margin, std::abs(theta - cutoff));
      spot = theta > cutoff ? 0.0 : std::pow(std::max(cosTheta, 0.0), double(light.spot->exponent));
    }
    const double lDotN = glm::dot(l, n);
    out.margin = std::min(out.margin, std::abs(lDotN));
    if (lDotN <= 0.0) continue;  // behind the face: neither diffuse nor specular
    const glm::dvec3 diffuse = kd * glm::dvec3(light.diffuse) * lDotN;
    double cosine;
    if (env.specularModel == shading::SpecularModel::Phong) {
      const glm::dvec3 r = 2.0 * lDotN * n - l;
      cosine = glm::dot(r, v);
    } else {
      const glm::dvec3 h = glm::normalize(l + v);
      cosine = glm::dot(n, h);
    }
    const glm::dvec3 specular = ks * glm::dvec3(light.specular) * std::pow(std::max(cosine, 0.0), double(m.shininess));
    sum += f * spot * (diffuse + specular);
  }
  out.color = glm::dvec4(sum, double(m.diffuse.a));
  return out;
}

}  // namespace tessera::testing
