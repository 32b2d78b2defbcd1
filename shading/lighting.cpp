// lighting.cpp — per-draw preparation of the lighting equation: the eye-space
// light table, the material products, the feature set; and the shininess
// conversion between the Phong and Blinn specular models.
// Does not: evaluate the equation (lighting.h does, per point).
#include "shading/lighting.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

namespace tessera::shading {

namespace {

bool finite3(const glm::vec3& a) { return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z); }

[[noreturn]] void fail(std::size_t light, const std::string& what) {
  throw std::invalid_argument("lights[" + std::to_string(light) + "]: " + what);
}

EyeLight toEyeSpace(const Light& light, std::size_t index, const glm::mat4& eyeFromWorld) {
  // The lecture's two cases: "If the light source is fixed based on the
  // camera frame, no need to transform"; fixed in the world (object) frame,
  // "it must be transformed as well" — by the view matrix only: lighting is
  // done in eye space, not clip space (see DEVIATION in shaders).
  const bool world = light.frame == LightFrame::World;
  const glm::mat4 eyeFromLight = world ? eyeFromWorld : glm::mat4(1.0f);
  const glm::mat3 linear(eyeFromLight);

  EyeLight eye;
  const glm::vec3 xyz(light.position);
  if (!finite3(xyz)) fail(index, "position is not finite");
  if (light.position.w == 1.0f) {
    eye.positional = true;
    eye.position = glm::vec3(eyeFromLight * glm::vec4(xyz, 1.0f));
  } else if (light.position.w == 0.0f) {
    // Directional: a direction transforms with the linear part (w = 0).
    const glm::vec3 direction = linear * xyz;
    if (!(glm::dot(direction, direction) > 0.0f)) fail(index, "directional light has a zero direction");
    eye.position = glm::normalize(direction);
  } else {
    fail(index, "position w must be 0 (directional) or 1 (positional)");
  }

  const glm::vec3& att = light.attenuation;
  if (!finite3(att) || att.x < 0.0f || att.y < 0.0f || att.z < 0.0f || (att.x == 0.0f && att.y == 0.0f && att.z == 0.0f)) {
    fail(index, "attenuation must be finite, non-negative and not all zero");
  }
  eye.attenuation = att;

  if (light.spot) {
    const Spot& spot = *light.spot;
    if (!(spot.exponent >= 0.0f) || !std::isfinite(spot.exponent)) fail(index, "spot exponent must be >= 0");
    const bool noCone = spot.cutoffDegrees == 180.0f;  // OpenGL's GL_SPOT_CUTOFF 180: not a spotlight
    if (!noCone && !(spot.cutoffDegrees >= 0.0f && spot.cutoffDegrees <= 90.0f)) {
      fail(index, "spot cutoff must be in [0, 90] degrees or 180");
    }
    if (!noCone) {
      const glm::vec3 axis = linear * spot.direction;
      if (!finite3(axis) || !(glm::dot(axis, axis) > 0.0f)) fail(index, "spot direction is zero");
      eye.hasSpot = true;
      eye.spotAxis = glm::normalize(axis);
      eye.spotCosCutoff = float(std::cos(double(spot.cutoffDegrees) * (M_PI / 180.0)));
      eye.spotExponent = spot.exponent;
    }
  }
  return eye;
}

MaterialTerms combine(const LightingEnvironment& environment, const Material& material) {
  if (!(material.shininess >= 0.0f) || !std::isfinite(material.shininess)) {
    throw std::invalid_argument("material shininess must be finite and >= 0");
  }
  const glm::vec3 ka(material.ambient);
  MaterialTerms terms;
  glm::vec3 constant = glm::vec3(material.emission) + glm::vec3(environment.globalAmbient) * ka;
  for (const Light& light : environment.lights) {
    constant += ka * glm::vec3(light.ambient);
    terms.diffuseProducts.push_back(glm::vec3(material.diffuse) * glm::vec3(light.diffuse));
    terms.specularProducts.push_back(glm::vec3(material.specular) * glm::vec3(light.specular));
  }
  terms.constant = constant;
  terms.alpha = material.diffuse.a;
  terms.shininess = material.shininess;
  return terms;
}

bool anySpecular(const MaterialTerms& terms) {
  for (const glm::vec3& p : terms.specularProducts) {
    if (p.r != 0.0f || p.g != 0.0f || p.b != 0.0f) return true;
  }
  return false;
}

}  // namespace

PreparedLighting prepareLighting(const LightingEnvironment& environment, const glm::mat4& eyeFromWorld,
                                 const Material& front, const std::optional<Material>& back) {
  PreparedLighting prepared;
  prepared.specularModel = environment.specularModel;
  prepared.lights.reserve(environment.lights.size());
  for (std::size_t i = 0; i < environment.lights.size(); ++i) {
    prepared.lights.push_back(toEyeSpace(environment.lights[i], i, eyeFromWorld));
  }
  prepared.front = combine(environment, front);
  if (back) prepared.back = combine(environment, *back);

  LightingFeatures& features = prepared.features;
  features.hasSpecular = anySpecular(prepared.front) || (prepared.back && anySpecular(*prepared.back));
  features.hasAttenuation = false;
  features.hasSpot = false;
  for (const EyeLight& light : prepared.lights) {
    if (light.positional && light.attenuation != glm::vec3(1.0f, 0.0f, 0.0f)) features.hasAttenuation = true;
    if (light.hasSpot) features.hasSpot = true;
  }
  return prepared;
}

float convertShininess(float shininess, SpecularModel from, SpecularModel to) {
  // psi = phi / 2 (lecture, "The Modified Phong Model"), and for small angles
  // cos^a(2 psi) ~ (1 - 2 psi^2)^a ~ (1 - psi^2/2)^(4a) ~ cos^(4a)(psi).
  constexpr float kBlinnPerPhong = 4.0f;
  if (from == to) return shininess;
  return from == SpecularModel::Phong ? shininess * kBlinnPerPhong : shininess / kBlinnPerPhong;
}

}  // namespace tessera::shading
