// draw_transforms.h — the per-draw matrices every shading path needs, and
// the vertex of the paths that light with per-vertex normals.
// Inputs: worldFromModel and the camera, once per draw (drawTransformsFor).
#pragma once

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "shading/draw_inputs.h"

namespace tessera::shading {

struct DrawTransforms {
  glm::mat4 eyeFromModel{1.0f};   // model-view: lighting happens in eye space
  glm::mat4 clipFromModel{1.0f};  // projection * model-view: gl_Position only
  glm::mat3 normalMatrix{1.0f};   // shading::normalMatrix(eyeFromModel), for normals
};

// The matrices of a draw, formed one way for every path (float and double
// draws, windowDepthInterval) so that their clip positions agree bit for bit.
DrawTransforms drawTransformsFor(const glm::mat4& worldFromModel, const Camera& camera);

// A model-frame vertex with its normal (Gouraud and Phong paths).
struct LitVertex {
  glm::vec3 position;
  glm::vec3 normal;
};

}  // namespace tessera::shading
