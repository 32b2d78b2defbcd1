// lit_draw.cpp — drawLitMesh: per-draw matrices, the prepared lighting, the
// choice of shader instantiation (path x lighting features x two-sided),
// and the renderer.draw call.
// Does not: cache anything between draws (flat vertices, smooth normals and
// face colours are rebuilt per call).
#include "shading/lit_draw.h"

#include <numeric>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "raster/index_validation.h"
#include "shading/color_varyings.h"
#include "shading/draw_transforms.h"
#include "shading/flat_constant_shader.h"
#include "shading/flat_shader.h"
#include "shading/gouraud_shader.h"
#include "shading/lighting.h"
#include "shading/normals.h"
#include "shading/phong_shader.h"

namespace tessera::shading {

namespace {

void validate(const Mesh& mesh) {
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size()) {
    throw std::invalid_argument("mesh has " + std::to_string(mesh.normals.size()) + " normals for " +
                                std::to_string(mesh.positions.size()) + " positions");
  }
  // The flat paths index positions on the CPU before the pipeline checks.
  raster::validateTriangleIndices(mesh.indices, mesh.positions.size());
}

// Interleaves positions with the mesh's normals, or with angle-weighted
// smooth normals when it has none.
std::vector<LitVertex> litVertices(const Mesh& mesh) {
  const std::vector<glm::vec3> computed = mesh.normals.empty() ? smoothNormals(mesh.positions, mesh.indices)
                                                               : std::vector<glm::vec3>{};
  const std::vector<glm::vec3>& normals = mesh.normals.empty() ? computed : mesh.normals;
  std::vector<LitVertex> vertices(mesh.positions.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) vertices[i] = {mesh.positions[i], normals[i]};
  return vertices;
}

template <class Fn>
void dispatchTwoSided(bool twoSided, Fn&& fn) {
  if (twoSided) {
    fn(std::true_type{});
  } else {
    fn(std::false_type{});
  }
}

}  // namespace

void drawLitMesh(raster::Renderer& renderer, raster::Framebuffer& fb, const raster::RasterState& state,
                 const Mesh& mesh, const glm::mat4& worldFromModel, const Camera& camera,
                 const LightingEnvironment& lighting, const Surface& surface, std::uint32_t firstPrimitiveId) {
  validate(mesh);
  if (surface.precision == Precision::Double) {
    drawLitMeshDouble(renderer, fb, state, mesh, worldFromModel, camera, lighting, surface, firstPrimitiveId);
    return;
  }
  DrawTransforms transforms;
  transforms.eyeFromModel = camera.eyeFromWorld * worldFromModel;
  transforms.clipFromModel = camera.clipFromEye * transforms.eyeFromModel;
  transforms.normalMatrix = normalMatrix(transforms.eyeFromModel);
  const PreparedLighting prepared = prepareLighting(lighting, camera.eyeFromWorld, surface.front, surface.back);
  const std::span<const glm::vec3> positions(mesh.positions);
  const std::span<const std::uint32_t> indices(mesh.indices);

  // One instantiation per draw: the features the data uses, and one- or
  // two-sided lighting; below that, no per-vertex or per-fragment branching
  // on draw-wide settings other than per-light type.
  dispatchLightingFeatures(prepared.features, [&]<LightingFeatures kF>(LightingFeaturesTag<kF>) {
    dispatchTwoSided(prepared.back.has_value(), [&]<bool kTwoSided>(std::bool_constant<kTwoSided>) {
      switch (surface.path) {
        case ShadingPath::Flat: {
          const auto vertices = buildFlatVertices<kF, kTwoSided>(positions, indices, transforms, prepared);
          std::vector<std::uint32_t> sequential(vertices.size());
          std::iota(sequential.begin(), sequential.end(), 0u);
          renderer.draw(fb, state, std::span<const FlatVertexFor<kTwoSided>>(vertices),
                        std::span<const std::uint32_t>(sequential), FlatVertexShader<kTwoSided>{&transforms},
                        ColorFragmentShader<kTwoSided>{}, firstPrimitiveId);
          break;
        }
        case ShadingPath::FlatConstant: {
          const std::vector<glm::vec4> front =
              buildFaceColors<kF>(positions, indices, transforms, prepared, prepared.front, false);
          const std::vector<glm::vec4> back =
              kTwoSided ? buildFaceColors<kF>(positions, indices, transforms, prepared, *prepared.back, true)
                        : std::vector<glm::vec4>{};
          renderer.draw(fb, state, positions, indices, FlatConstantVertexShader{&transforms},
                        FlatConstantFragmentShader<kTwoSided>{front.data(), back.data(), firstPrimitiveId},
                        firstPrimitiveId);
          break;
        }
        case ShadingPath::Gouraud: {
          const std::vector<LitVertex> vertices = litVertices(mesh);
          renderer.draw(fb, state, std::span<const LitVertex>(vertices), indices,
                        GouraudVertexShader<kF, kTwoSided>{&transforms, &prepared}, ColorFragmentShader<kTwoSided>{},
                        firstPrimitiveId);
          break;
        }
        case ShadingPath::Phong: {
          const std::vector<LitVertex> vertices = litVertices(mesh);
          renderer.draw(fb, state, std::span<const LitVertex>(vertices), indices, PhongVertexShader{&transforms},
                        PhongFragmentShader<kF, kTwoSided>{&prepared}, firstPrimitiveId);
          break;
        }
      }
    });
  });
}

}  // namespace tessera::shading
