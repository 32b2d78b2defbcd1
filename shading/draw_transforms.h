// draw_transforms.h — the per-draw matrices every shading path needs, and
// the vertex of the paths that light with per-vertex normals.
// Inputs: computed once per draw by drawLitMesh from worldFromModel and the
// camera. Does not: compute anything itself (plain data).
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

namespace tessera::shading {

struct DrawTransforms {
  glm::mat4 eyeFromModel{1.0f};   // model-view: lighting happens in eye space
  glm::mat4 clipFromModel{1.0f};  // projection * model-view: gl_Position only
  glm::mat3 normalMatrix{1.0f};   // shading::normalMatrix(eyeFromModel), for normals
};

// A model-frame vertex with its normal (Gouraud and Phong paths).
struct LitVertex {
  glm::vec3 position;
  glm::vec3 normal;
};

}  // namespace tessera::shading
