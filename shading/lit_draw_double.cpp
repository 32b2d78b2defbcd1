// lit_draw_double.cpp — drawLitMeshDouble: drawLitMesh with
// Precision::Double. The same choice of path x lighting features x
// two-sided as lit_draw.cpp, with the double shaders of double_shaders.h and
// tables from prepareLighting<double>; clip positions from the same float
// matrices as the float path, so coverage is identical.
#include <numeric>
#include <span>
#include <type_traits>
#include <vector>

#include "raster/draw.h"
#include "raster/index_validation.h"
#include "shading/double_shaders.h"
#include "shading/flat_constant_shader.h"
#include "shading/lit_draw.h"
#include "shading/normals.h"

namespace tessera::shading {

void drawLitMeshDouble(raster::Renderer& renderer, raster::Framebuffer& fb, const raster::RasterState& state,
                       const Mesh& mesh, const glm::mat4& worldFromModel, const Camera& camera,
                       const LightingEnvironment& lighting, const Surface& surface, std::uint32_t firstPrimitiveId) {
  // The checks PreparedMesh makes, in its order (normal count, indices),
  // before the flat builders index positions on the CPU.
  checkNormalCount(mesh);
  const raster::ValidatedIndices indices(mesh.indices, mesh.positions.size());
  // Float matrices for the clip position, exactly as drawLitMesh forms them.
  const DrawTransforms transforms = drawTransformsFor(worldFromModel, camera);
  DoubleDrawTransforms doubles;
  doubles.eyeFromModel = glm::dmat4(camera.eyeFromWorld) * glm::dmat4(worldFromModel);
  doubles.normalMatrix = normalMatrixDouble(doubles.eyeFromModel);
  const PreparedLightingDouble prepared =
      prepareLighting<double>(lighting, glm::dmat4(camera.eyeFromWorld), surface.front, surface.back);
  const std::span<const glm::vec3> positions(mesh.positions);

  dispatchLightingFeatures(prepared.features, [&]<LightingFeatures kF>(LightingFeaturesTag<kF>) {
    auto draw = [&]<bool kTwoSided>(std::bool_constant<kTwoSided>) {
      switch (surface.path) {
        case ShadingPath::Flat: {
          const auto vertices = buildFlatVerticesDouble<kF, kTwoSided>(positions, indices.indices(), doubles, prepared);
          std::vector<std::uint32_t> sequential(vertices.size());
          std::iota(sequential.begin(), sequential.end(), 0u);
          renderer.draw(fb, state, std::span<const FlatVertexFor<kTwoSided>>(vertices),
                        std::span<const std::uint32_t>(sequential), FlatVertexShader<kTwoSided>{&transforms},
                        ColorFragmentShader<kTwoSided>{}, firstPrimitiveId);
          break;
        }
        case ShadingPath::FlatConstant: {
          const std::vector<glm::vec4> front =
              buildFaceColorsDouble<kF>(positions, indices.indices(), doubles, prepared, prepared.front, false);
          const std::vector<glm::vec4> back =
              kTwoSided ? buildFaceColorsDouble<kF>(positions, indices.indices(), doubles, prepared, *prepared.back, true)
                        : std::vector<glm::vec4>{};
          renderer.draw(fb, state, positions, indices, FlatConstantVertexShader{&transforms},
                        FlatConstantFragmentShader<kTwoSided>{front.data(), back.data(), firstPrimitiveId},
                        firstPrimitiveId);
          break;
        }
        case ShadingPath::Gouraud: {
          const std::vector<LitVertex> vertices = litVertices(mesh);
          renderer.draw(fb, state, std::span<const LitVertex>(vertices), indices,
                        GouraudVertexShaderDouble<kF, kTwoSided>{&transforms, &doubles, &prepared},
                        ColorFragmentShader<kTwoSided>{}, firstPrimitiveId);
          break;
        }
        case ShadingPath::Phong: {
          const std::vector<LitVertex> vertices = litVertices(mesh);
          renderer.draw(fb, state, std::span<const LitVertex>(vertices), indices,
                        PhongVertexShaderDouble{&transforms, &doubles},
                        PhongFragmentShaderDouble<kF, kTwoSided>{&prepared}, firstPrimitiveId);
          break;
        }
      }
    };
    if (prepared.back) {
      draw(std::true_type{});
    } else {
      draw(std::false_type{});
    }
  });
}

}  // namespace tessera::shading
