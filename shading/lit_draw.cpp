// lit_draw.cpp — drawLitMesh: per-draw matrices, the prepared lighting, the
// choice of shader instantiation (path x lighting features x two-sided),
// and the renderer.draw call; PreparedMesh, the per-mesh work done once.
// Does not: rebuild per-mesh data per draw (PreparedMesh holds it; only the
// Mesh overload of drawLitMesh prepares one per call).
#include "shading/lit_draw.h"

#include <algorithm>
#include <limits>
#include <numeric>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "raster/draw.h"
#include "raster/index_validation.h"
#include "raster/stage_timer.h"
#include "shading/color_varyings.h"
#include "shading/draw_transforms.h"
#include "shading/flat_constant_shader.h"
#include "shading/flat_shader.h"
#include "shading/gouraud_shader.h"
#include "shading/lighting.h"
#include "shading/normals.h"
#include "shading/phong_shader.h"
#include "shading/prepared_mesh.h"

namespace tessera::shading {

// The flat paths' per-frame outputs, reused across frames (grown, never shrunk).
struct FlatFrameOutputs {
  std::vector<ColorVaryings<float>> cornerColors;                  // flat, one-sided: per corner
  std::vector<TwoSidedColorVaryings<float>> twoSidedCornerColors;  // flat, two-sided: per corner
  std::vector<glm::vec4> frontColors, backColors;                  // flat_constant: per triangle
};

namespace {

template <class Fn>
void dispatchTwoSided(bool twoSided, Fn&& fn) {
  if (twoSided) {
    fn(std::true_type{});
  } else {
    fn(std::false_type{});
  }
}

}  // namespace

PreparedMesh::PreparedMesh(const Mesh& mesh)
    : positions_(mesh.positions),
      normalsSource_(&mesh.normals),
      // Checks the normal count, and the indices first where smooth normals
      // are computed from them.
      litVertices_(shading::litVertices(mesh)),
      flat_(std::make_unique<FlatFrameOutputs>()) {
  // The index check the draws rely on: the flat paths index positions on
  // the CPU, and the draws take the validated list.
  indices_ = raster::ValidatedIndices(mesh.indices, mesh.positions.size());
}

std::span<const glm::vec3> PreparedMesh::faceNormals() const {
  if (faceNormals_.size() != triangleCount()) {
    const std::span<const std::uint32_t> indices = indices_.indices();
    faceNormals_.resize(triangleCount());
    for (std::size_t t = 0; t < faceNormals_.size(); ++t) {
      faceNormals_[t] = faceNormal(positions_[indices[3 * t]], positions_[indices[3 * t + 1]],
                                   positions_[indices[3 * t + 2]]);
    }
  }
  return faceNormals_;
}

PreparedMesh::~PreparedMesh() = default;

bool PreparedMesh::matches(const Mesh& mesh) const {
  return positions_.data() == mesh.positions.data() && positions_.size() == mesh.positions.size() &&
         indices_.indices().data() == mesh.indices.data() && indices_.indices().size() == mesh.indices.size() &&
         normalsSource_ == &mesh.normals;
}

void drawLitMesh(raster::Renderer& renderer, raster::Framebuffer& fb, const raster::RasterState& state,
                 const Mesh& mesh, const glm::mat4& worldFromModel, const Camera& camera,
                 const LightingEnvironment& lighting, const Surface& surface, std::uint32_t firstPrimitiveId) {
  if (surface.precision == Precision::Double && surface.math == MathTier::Fast) {
    throw std::invalid_argument("the fast math tier applies to float precision only (the double path has no fast tier)");
  }
  if (surface.precision == Precision::Double) {
    // The double-precision reference path builds its own inputs per draw
    // (lit_draw_double.cpp) and validates the mesh there.
    drawLitMeshDouble(renderer, fb, state, mesh, worldFromModel, camera, lighting, surface, firstPrimitiveId);
    return;
  }
  raster::StageTimer timer;
  const PreparedMesh prepared(mesh);
  renderer.addApplicationMs(timer.lapMs());
  drawLitMesh(renderer, fb, state, prepared, worldFromModel, camera, lighting, surface, firstPrimitiveId);
}

void drawLitMesh(raster::Renderer& renderer, raster::Framebuffer& fb, const raster::RasterState& state,
                 const PreparedMesh& mesh, const glm::mat4& worldFromModel, const Camera& camera,
                 const LightingEnvironment& lighting, const Surface& surface, std::uint32_t firstPrimitiveId) {
  if (surface.precision == Precision::Double) {
    throw std::invalid_argument("double precision draws take the Mesh (not a PreparedMesh)");
  }
  raster::StageTimer timer;
  const DrawTransforms transforms = drawTransformsFor(worldFromModel, camera);
  const PreparedLighting prepared = prepareLighting(lighting, camera.eyeFromWorld, surface.front, surface.back);
  const std::span<const glm::vec3> positions = mesh.positions();
  const raster::ValidatedIndices& indices = mesh.indices();
  const bool flatPath = surface.path == ShadingPath::Flat || surface.path == ShadingPath::FlatConstant;
  const std::span<const glm::vec3> faceNormals = flatPath ? mesh.faceNormals() : std::span<const glm::vec3>{};
  const std::size_t triangles = mesh.triangleCount();
  FlatFrameOutputs& flat = mesh.flatOutputs();
  // The flat paths' application-side lighting, on the renderer's target.
  const LightPointsFn light = flatPath ? lightPointsKernel(prepared.features, renderer.isa()) : nullptr;

  // One instantiation per draw: the features the data uses, and one- or
  // two-sided lighting; below that, no per-vertex or per-fragment branching
  // on draw-wide settings other than per-light type.
  dispatchLightingFeatures(prepared.features, [&]<LightingFeatures kF>(LightingFeaturesTag<kF>) {
    dispatchTwoSided(prepared.back.has_value(), [&]<bool kTwoSided>(std::bool_constant<kTwoSided>) {
      switch (surface.path) {
        case ShadingPath::Flat: {
          auto& corners = [&]() -> std::vector<ColorVaryingsFor<kTwoSided, float>>& {
            if constexpr (kTwoSided) {
              return flat.twoSidedCornerColors;
            } else {
              return flat.cornerColors;
            }
          }();
          // Lit on demand, from the draw's setup tasks: only the triangles
          // that reach setup (Renderer::TriangleFill). The others' corners
          // keep whatever they held and are never read.
          corners.resize(3 * triangles);
          renderer.addApplicationMs(timer.lapMs());
          const raster::Renderer::TriangleFill fill = [&](std::span<const std::uint32_t> reaching) {
            buildFlatCornerColors<kTwoSided>(positions, indices.indices(), faceNormals, transforms, prepared, light,
                                             reaching, corners.data());
          };
          using Corner = ColorVaryingsFor<kTwoSided, float>;
          static_assert(sizeof(Corner) == sizeof(float) * raster::kVaryingFloats<Corner>);
          renderer.drawWithCornerVaryings(
              fb, state, positions, indices,
              std::span<const float>(reinterpret_cast<const float*>(corners.data()),
                                     corners.size() * std::size_t(raster::kVaryingFloats<Corner>)),
              fill, FlatConstantVertexShader{&transforms}, ColorFragmentShader<kTwoSided>{}, firstPrimitiveId);
          break;
        }
        case ShadingPath::FlatConstant: {
          // Lit on demand, as the flat path's corners.
          flat.frontColors.resize(triangles);
          if (kTwoSided) flat.backColors.resize(triangles);
          renderer.addApplicationMs(timer.lapMs());
          const raster::Renderer::TriangleFill fill = [&](std::span<const std::uint32_t> reaching) {
            buildFaceColors(positions, indices.indices(), faceNormals, transforms, prepared, light, prepared.front,
                            false, reaching, flat.frontColors.data());
            if constexpr (kTwoSided) {
              buildFaceColors(positions, indices.indices(), faceNormals, transforms, prepared, light, *prepared.back,
                              true, reaching, flat.backColors.data());
            }
          };
          renderer.draw(fb, state, positions, indices, fill, FlatConstantVertexShader{&transforms},
                        FlatConstantFragmentShader<kTwoSided>{flat.frontColors.data(),
                                                              kTwoSided ? flat.backColors.data() : nullptr,
                                                              firstPrimitiveId},
                        firstPrimitiveId);
          break;
        }
        case ShadingPath::Gouraud: {
          renderer.addApplicationMs(timer.lapMs());
          renderer.draw(fb, state, mesh.litVertices(), indices, GouraudVertexShader<kF, kTwoSided>{&transforms, &prepared, lightPointsKernel(kF, renderer.isa())},
                        ColorFragmentShader<kTwoSided>{}, firstPrimitiveId);
          break;
        }
        case ShadingPath::Phong: {
          renderer.addApplicationMs(timer.lapMs());
          // The math tier matters only here: the per-fragment lighting
          // (shading/math_tier.h); the other paths light in exact float.
          if (surface.math == MathTier::Fast) {
            renderer.draw(fb, state, mesh.litVertices(), indices, PhongVertexShader{&transforms},
                          PhongFragmentShader<kF, kTwoSided, MathTier::Fast>{&prepared}, firstPrimitiveId);
          } else {
            renderer.draw(fb, state, mesh.litVertices(), indices, PhongVertexShader{&transforms},
                          PhongFragmentShader<kF, kTwoSided>{&prepared}, firstPrimitiveId);
          }
          break;
        }
      }
    });
  });
}

std::optional<DepthInterval> windowDepthInterval(raster::Renderer& renderer, const raster::Framebuffer& fb,
                                                 const raster::RasterState& state, const PreparedMesh& mesh,
                                                 const glm::mat4& worldFromModel, const Camera& camera) {
  const glm::mat4 clipFromModel = drawTransformsFor(worldFromModel, camera).clipFromModel;
  const raster::Viewport viewport{fb.width(), fb.height(), state.clipDepth};
  const raster::TrivialAccept inside(viewport);
  const std::span<const glm::vec3> positions = mesh.positions();
  if (positions.empty()) return std::nullopt;
  // Per range of vertices: its interval, or none (a vertex outside).
  constexpr std::size_t kVerticesPerRange = 1 << 14;
  struct Partial {
    bool inside = true;
    float lowest = std::numeric_limits<float>::infinity(), highest = -std::numeric_limits<float>::infinity();
  };
  std::vector<Partial> partial((positions.size() + kVerticesPerRange - 1) / kVerticesPerRange);
  renderer.parallelFor(partial.size(), 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t r = begin; r < end; ++r) {
      Partial& p = partial[r];
      const std::size_t last = std::min(positions.size(), (r + 1) * kVerticesPerRange);
      for (std::size_t i = r * kVerticesPerRange; i < last && p.inside; ++i) {
        const glm::vec4 clip = clipFromModel * glm::vec4(positions[i], 1.0f);  // the vertex shaders' expression
        const float v[4] = {clip.x, clip.y, clip.z, clip.w};
        if (!inside.inside(v)) {
          p.inside = false;
          break;
        }
        const float z = raster::snapVertex(v, viewport).zWindow;
        p.lowest = std::min(p.lowest, z);
        p.highest = std::max(p.highest, z);
      }
    }
  });
  DepthInterval interval{std::numeric_limits<float>::infinity(), -std::numeric_limits<float>::infinity()};
  for (const Partial& p : partial) {
    if (!p.inside) return std::nullopt;
    interval.lowest = std::min(interval.lowest, p.lowest);
    interval.highest = std::max(interval.highest, p.highest);
  }
  return interval;
}

}  // namespace tessera::shading
