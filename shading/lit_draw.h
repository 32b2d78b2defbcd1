// lit_draw.h — draws a mesh lit by the lecture's model along one of its
// three shading paths. Picks the shader instantiation for the draw and hands
// it to the raster pipeline. Matrices are named destination-from-source.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "raster/framebuffer.h"
#include "raster/pipeline.h"
#include "raster/raster_state.h"
#include "shading/light.h"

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
};

// Throws std::invalid_argument on a mesh whose normals do not match its
// positions, or on index errors. Prepares the mesh for this call only (a
// PreparedMesh, timed as the renderer's msApplication); a mesh drawn in many
// frames is prepared once instead (shading/prepared_mesh.h).
void drawLitMesh(raster::Renderer& renderer, raster::Framebuffer& fb, const raster::RasterState& state,
                 const Mesh& mesh, const glm::mat4& worldFromModel, const Camera& camera,
                 const LightingEnvironment& lighting, const Surface& surface, std::uint32_t firstPrimitiveId);

// The Precision::Double body of drawLitMesh (lit_draw_double.cpp); `mesh` already validated.
void drawLitMeshDouble(raster::Renderer& renderer, raster::Framebuffer& fb, const raster::RasterState& state,
                       const Mesh& mesh, const glm::mat4& worldFromModel, const Camera& camera,
                       const LightingEnvironment& lighting, const Surface& surface, std::uint32_t firstPrimitiveId);

}  // namespace tessera::shading
