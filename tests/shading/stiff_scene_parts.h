// stiff_scene_parts.h — the small lights, materials and environments the
// stiff-case tests build their cases from (stiff_cases_test.cpp, and the
// fast tier's run of the same cases in fast_math_test.cpp): a point light
// with no ambient, a grey material with white specular, one-light
// environments with no global ambient, so that a case's colour is its
// diffuse and specular terms alone.
// Does not: evaluate anything (lighting_reference.h is the oracle).
#pragma once

#include <glm/glm.hpp>

#include "shading/light.h"

namespace tessera::shading::testing_parts {

inline Light point(glm::vec3 at, glm::vec3 attenuation = {1.0f, 0.0f, 0.0f}) {
  Light l;
  l.position = glm::vec4(at, 1.0f);
  l.attenuation = attenuation;
  l.ambient = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  return l;
}

inline Material shiny(float shininess) {
  Material m;
  m.ambient = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  m.diffuse = glm::vec4(0.5f, 0.5f, 0.5f, 1.0f);
  m.specular = glm::vec4(1.0f);
  m.shininess = shininess;
  return m;
}

inline LightingEnvironment env1(const Light& light, SpecularModel model = SpecularModel::Blinn) {
  LightingEnvironment env;
  env.globalAmbient = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  env.lights = {light};
  env.specularModel = model;
  return env;
}

}  // namespace tessera::shading::testing_parts
