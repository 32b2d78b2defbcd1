// lit_draw.h — draws a mesh lit by the lecture's model along one of its
// three shading paths. Picks the shader instantiation for the draw and hands
// it to the raster pipeline. Matrices are named destination-from-source.
#pragma once

#include <cstdint>

#include <glm/mat4x4.hpp>

#include "raster/framebuffer.h"
#include "raster/raster_state.h"
#include "raster/renderer.h"
#include "shading/draw_inputs.h"
#include "shading/light.h"

namespace tessera::shading {

// Throws std::invalid_argument on a mesh whose normals do not match its
// positions, on index errors, or on MathTier::Fast with Precision::Double. Prepares the mesh for this call only (a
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
