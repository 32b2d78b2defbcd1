// draw_inputs.h — what a lit draw takes besides the renderer and the
// lights: the mesh, the camera and the surface (materials, shading path,
// precision, math tier). Kept apart from lit_draw.h so that what only describes a
// scene (scenes/shapes.h, the mesh loader) does not pull in the rasterizer.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "shading/light.h"
#include "shading/math_tier.h"

namespace tessera::shading {

// An indexed triangle mesh in its model frame. `normals` is empty or has one
// unit normal per position (smooth or analytic); flat paths ignore it and use
// face normals.
struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<glm::vec3> normals;
  std::vector<std::uint32_t> indices;  // three per triangle, counter-clockwise = front
};

struct Camera {
  glm::mat4 eyeFromWorld{1.0f};  // view matrix
  glm::mat4 clipFromEye{1.0f};   // projection matrix (OpenGL clip conventions)
};

// The arithmetic of the shading (`tessera render --precision`). Double: the
// vertex and fragment lighting of every path in double (shading/double_shaders.h),
// with the same coverage; interpolation of varyings stays float.
enum class Precision { Float, Double };

struct Surface {
  Material front;
  std::optional<Material> back;  // set: two-sided lighting with this back material
  ShadingPath path = ShadingPath::Phong;
  Precision precision = Precision::Float;
  MathTier math = MathTier::Exact;  // Precision::Float only (`--math`); drawLitMesh refuses Fast with Double
};

}  // namespace tessera::shading
