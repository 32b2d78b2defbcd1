// light.h — light sources and materials as the scene describes them (the
// lecture's "Specifying Lighting Parameter" and "material" struct). Plain
// data; shading/lighting.h turns them into eye-space values per draw.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace tessera::shading {

// The lecture's two cases for a light's position: fixed in the camera frame
// (already in eye space, not transformed) or in the world frame (transformed
// by the view matrix every frame).
enum class LightFrame { Camera, World };

struct Spot {
  glm::vec3 direction{0.0f, 0.0f, -1.0f};  // axis of the cone, in the light's frame; non-zero
  float cutoffDegrees = 180.0f;           // half-angle of the cone, in [0, 90] (180 = no cone)
  float exponent = 0.0f;                  // the lecture's e in cos^e(theta), >= 0
};

struct Light {
  // w = 1: a point (or spot) light at xyz; w = 0: a distant light, xyz is the
  // direction towards the light (lecture, "Distance Light Sources").
  glm::vec4 position{0.0f, 0.0f, 1.0f, 0.0f};
  glm::vec4 ambient{0.0f, 0.0f, 0.0f, 1.0f};
  glm::vec4 diffuse{1.0f, 1.0f, 1.0f, 1.0f};
  glm::vec4 specular{1.0f, 1.0f, 1.0f, 1.0f};
  glm::vec3 attenuation{1.0f, 0.0f, 0.0f};  // f(d) = 1 / (a + b d + c d^2); ignored when w = 0
  LightFrame frame = LightFrame::Camera;
  std::optional<Spot> spot;
};

// Why `position` cannot be a Light's, or nullptr: only the lecture's two
// cases, a point (w = 1) or a direction towards the light (w = 0, xyz not
// all zero), with finite components. The one statement of the rule:
// prepareLighting refuses such a light (naming its index), the scene
// parser the field (naming the file). Defined in lighting.cpp.
const char* lightPositionProblem(const glm::vec4& position);

// OpenGL's glMaterial defaults.
struct Material {
  glm::vec4 ambient{0.2f, 0.2f, 0.2f, 1.0f};
  glm::vec4 diffuse{0.8f, 0.8f, 0.8f, 1.0f};
  glm::vec4 specular{0.0f, 0.0f, 0.0f, 1.0f};
  glm::vec4 emission{0.0f, 0.0f, 0.0f, 1.0f};
  float shininess = 0.0f;  // the lecture's alpha, >= 0
};

// Phong: max(r.v, 0)^alpha with r = 2(l.n)n - l. Blinn (the lecture's
// "modified Phong"): max(n.h, 0)^alpha with h = (l + v) / |l + v|.
enum class SpecularModel { Phong, Blinn };

// Converts a shininess tuned for one specular model to the other. The
// lecture: the half-angle psi between n and h is half the angle phi between
// r and v, so (n.h)^a' ~ (r.v)^a needs a' ~ 4a (cos^a(2psi) ~ cos^(4a)(psi)
// for small psi). Implemented in shading/lighting.cpp (declared here so scene
// code can convert without including the lighting equation).
float convertShininess(float shininess, SpecularModel from, SpecularModel to);

struct LightingEnvironment {
  glm::vec4 globalAmbient{0.2f, 0.2f, 0.2f, 1.0f};  // OpenGL's GL_LIGHT_MODEL_AMBIENT default
  std::vector<Light> lights;
  SpecularModel specularModel = SpecularModel::Blinn;
};

// Where the lighting equation is evaluated (the lecture's three places).
enum class ShadingPath {
  Flat,          // application side, face normal, one colour per vertex of the face, interpolated
  FlatConstant,  // application side, face normal, one colour per face
  Gouraud,       // per vertex in the vertex shader, colour interpolated
  Phong,         // per fragment: eye-space position and normal interpolated
};

// The scene file's names: "flat", "flat_constant", "gouraud", "phong"; and
// "phong" (r.v), "blinn" (n.h). Defined in lighting.cpp.
const char* shadingPathName(ShadingPath path);
const char* specularModelName(SpecularModel model);
// The inverses: the value whose name is `name`, none for another string.
std::optional<ShadingPath> shadingPathNamed(std::string_view name);
std::optional<SpecularModel> specularModelNamed(std::string_view name);

}  // namespace tessera::shading
