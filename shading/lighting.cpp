// lighting.cpp — per-draw preparation of the lighting equation: the eye-space
// light table, the material products, the feature set (in float for the
// rasterizer, in double for the ground truth); and the shininess
// conversion between the Phong and Blinn specular models.
// Does not: evaluate the equation (lighting.h does, per point).
#include "shading/lighting.h"

#include "shading/vec_finite.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

namespace tessera::shading {

namespace {

constexpr const char* kZeroDirection = "directional light has a zero direction";

[[noreturn]] void fail(std::size_t light, const std::string& what) {
  throw std::invalid_argument("lights[" + std::to_string(light) + "]: " + what);
}

// Computed in T; for T = float every operation is the one the float-only
// version performed, so the rasterizer's tables are unchanged bit for bit.
template <class T>
BasicEyeLight<T> toEyeSpace(const Light& light, std::size_t index, const glm::mat<4, 4, T>& eyeFromWorld) {
  using Vec3 = glm::vec<3, T>;
  using Vec4 = glm::vec<4, T>;
  using Mat4 = glm::mat<4, 4, T>;
  // The lecture's two cases: "If the light source is fixed based on the
  // camera frame, no need to transform"; fixed in the world (object) frame,
  // "it must be transformed as well" — by the view matrix only: lighting is
  // done in eye space, not clip space (see DEVIATION in shaders).
  const bool world = light.frame == LightFrame::World;
  const Mat4 eyeFromLight = world ? eyeFromWorld : Mat4(T(1));
  const glm::mat<3, 3, T> linear(eyeFromLight);

  BasicEyeLight<T> eye;
  if (const char* problem = lightPositionProblem(light.position)) fail(index, problem);
  const Vec3 xyz(light.position);
  if (light.position.w == 1.0f) {
    eye.positional = true;
    eye.position = Vec3(eyeFromLight * Vec4(xyz, T(1)));
  } else {
    // Directional: a direction transforms with the linear part (w = 0).
    // Non-zero (lightPositionProblem), it can still vanish here: a
    // singular view matrix, or a float square that underflows (1e-30).
    const Vec3 direction = linear * xyz;
    if (!(glm::dot(direction, direction) > T(0))) fail(index, kZeroDirection);
    eye.position = glm::normalize(direction);
  }

  const glm::vec3& att = light.attenuation;
  if (!allFinite(att) || att.x < 0.0f || att.y < 0.0f || att.z < 0.0f || (att.x == 0.0f && att.y == 0.0f && att.z == 0.0f)) {
    fail(index, "attenuation must be finite, non-negative and not all zero");
  }
  eye.attenuation = Vec3(att);

  if (light.spot) {
    const Spot& spot = *light.spot;
    if (!(spot.exponent >= 0.0f) || !std::isfinite(spot.exponent)) fail(index, "spot exponent must be >= 0");
    const bool noCone = spot.cutoffDegrees == 180.0f;  // OpenGL's GL_SPOT_CUTOFF 180: not a spotlight
    if (!noCone && !(spot.cutoffDegrees >= 0.0f && spot.cutoffDegrees <= 90.0f)) {
      fail(index, "spot cutoff must be in [0, 90] degrees or 180");
    }
    if (!noCone) {
      const Vec3 axis = linear * Vec3(spot.direction);
      if (!allFinite(axis) || !(glm::dot(axis, axis) > T(0))) fail(index, "spot direction is zero");
      eye.hasSpot = true;
      eye.spotAxis = glm::normalize(axis);
      eye.spotCosCutoff = T(std::cos(double(spot.cutoffDegrees) * (M_PI / 180.0)));
      eye.spotExponent = T(spot.exponent);
    }
  }
  return eye;
}

template <class T>
BasicMaterialTerms<T> combine(const LightingEnvironment& environment, const Material& material) {
  using Vec3 = glm::vec<3, T>;
  if (!(material.shininess >= 0.0f) || !std::isfinite(material.shininess)) {
    throw std::invalid_argument("material shininess must be finite and >= 0");
  }
  const Vec3 ka(material.ambient);
  BasicMaterialTerms<T> terms;
  Vec3 constant = Vec3(material.emission) + Vec3(environment.globalAmbient) * ka;
  for (const Light& light : environment.lights) {
    constant += ka * Vec3(light.ambient);
    terms.diffuseProducts.push_back(Vec3(material.diffuse) * Vec3(light.diffuse));
    terms.specularProducts.push_back(Vec3(material.specular) * Vec3(light.specular));
  }
  terms.constant = constant;
  terms.alpha = T(material.diffuse.a);
  terms.shininess = T(material.shininess);
  return terms;
}

template <class T>
bool anySpecular(const BasicMaterialTerms<T>& terms) {
  for (const glm::vec<3, T>& p : terms.specularProducts) {
    if (p.r != T(0) || p.g != T(0) || p.b != T(0)) return true;
  }
  return false;
}

}  // namespace

const char* shadingPathName(ShadingPath path) {
  switch (path) {
    case ShadingPath::Flat: return "flat";
    case ShadingPath::FlatConstant: return "flat_constant";
    case ShadingPath::Gouraud: return "gouraud";
    case ShadingPath::Phong: return "phong";
  }
  return "?";
}

const char* specularModelName(SpecularModel model) { return model == SpecularModel::Blinn ? "blinn" : "phong"; }

// By the names above, so that a name and its value cannot disagree.
std::optional<ShadingPath> shadingPathNamed(std::string_view name) {
  for (ShadingPath path : {ShadingPath::Flat, ShadingPath::FlatConstant, ShadingPath::Gouraud, ShadingPath::Phong}) {
    if (name == shadingPathName(path)) return path;
  }
  return std::nullopt;
}

std::optional<SpecularModel> specularModelNamed(std::string_view name) {
  for (SpecularModel model : {SpecularModel::Phong, SpecularModel::Blinn}) {
    if (name == specularModelName(model)) return model;
  }
  return std::nullopt;
}

const char* lightPositionProblem(const glm::vec4& position) {
  if (!allFinite(position)) return "position is not finite";
  if (position.w != 0.0f && position.w != 1.0f) return "position w must be 0 (directional) or 1 (positional)";
  if (position.w == 0.0f && position.x == 0.0f && position.y == 0.0f && position.z == 0.0f) return kZeroDirection;
  return nullptr;
}

template <class T>
BasicPreparedLighting<T> prepareLighting(const LightingEnvironment& environment, const glm::mat<4, 4, T>& eyeFromWorld,
                                         const Material& front, const std::optional<Material>& back) {
  BasicPreparedLighting<T> prepared;
  prepared.specularModel = environment.specularModel;
  prepared.lights.reserve(environment.lights.size());
  for (std::size_t i = 0; i < environment.lights.size(); ++i) {
    prepared.lights.push_back(toEyeSpace<T>(environment.lights[i], i, eyeFromWorld));
  }
  prepared.front = combine<T>(environment, front);
  if (back) prepared.back = combine<T>(environment, *back);

  LightingFeatures& features = prepared.features;
  features.hasSpecular = anySpecular(prepared.front) || (prepared.back && anySpecular(*prepared.back));
  features.hasAttenuation = false;
  features.hasSpot = false;
  for (const BasicEyeLight<T>& light : prepared.lights) {
    if (light.positional && light.attenuation != glm::vec<3, T>(T(1), T(0), T(0))) features.hasAttenuation = true;
    if (light.hasSpot) features.hasSpot = true;
  }
  return prepared;
}

template BasicPreparedLighting<float> prepareLighting<float>(const LightingEnvironment&, const glm::mat4&,
                                                             const Material&, const std::optional<Material>&);
template BasicPreparedLighting<double> prepareLighting<double>(const LightingEnvironment&, const glm::dmat4&,
                                                               const Material&, const std::optional<Material>&);

float convertShininess(float shininess, SpecularModel from, SpecularModel to) {
  // psi = phi / 2 (lecture, "The Modified Phong Model"), and for small angles
  // cos^a(2 psi) ~ (1 - 2 psi^2)^a ~ (1 - psi^2/2)^(4a) ~ cos^(4a)(psi).
  constexpr float kBlinnPerPhong = 4.0f;
  if (from == to) return shininess;
  return from == SpecularModel::Phong ? shininess * kBlinnPerPhong : shininess / kBlinnPerPhong;
}

}  // namespace tessera::shading
