// prepared_mesh.h — what drawing a mesh needs that depends only on the mesh:
// built once when a scene is loaded, drawn in every frame (prepare once,
// draw many). Mesh -> the indices validated once, the interleaved
// position + normal array of the Gouraud and Phong paths, the flat paths'
// model-frame face normals; plus the per-frame outputs of the flat paths
// (lit vertices, face colours), kept here so that they are reused across
// frames rather than allocated per draw.
// Does not: own the mesh's positions or indices (it refers to them: the
// Mesh must outlive it and keep its vectors unchanged; matches() tells), or
// depend on matrices or lights (drawLitMesh computes those per frame).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include <glm/vec3.hpp>

#include "raster/index_validation.h"
#include "shading/draw_transforms.h"
#include "shading/lit_draw.h"

namespace tessera::shading {

struct FlatFrameOutputs;  // flat_shader.h types, defined in lit_draw.cpp

class PreparedMesh {
 public:
  // Validates the mesh once (normals match the positions, indices in range)
  // and builds the arrays. Throws std::invalid_argument as drawLitMesh does.
  explicit PreparedMesh(const Mesh& mesh);
  ~PreparedMesh();
  PreparedMesh(const PreparedMesh&) = delete;
  PreparedMesh& operator=(const PreparedMesh&) = delete;

  // Whether this was prepared from `mesh` as it is now: the same position
  // and index storage and sizes (a copied or resized mesh does not match).
  bool matches(const Mesh& mesh) const;

  std::span<const glm::vec3> positions() const { return positions_; }
  const raster::ValidatedIndices& indices() const { return indices_; }
  std::size_t triangleCount() const { return indices_.indices().size() / 3; }
  // Position and normal (the mesh's, or angle-weighted smooth normals when it has none).
  std::span<const LitVertex> litVertices() const { return litVertices_; }
  // faceNormal() of each triangle in the model frame, for the flat paths:
  // built on their first draw (a mesh never drawn flat does not hold them).
  std::span<const glm::vec3> faceNormals() const;

  // Per-frame outputs of the flat paths, reused across frames. A
  // PreparedMesh is drawn by one thread at a time.
  FlatFrameOutputs& flatOutputs() const { return *flat_; }

 private:
  std::span<const glm::vec3> positions_;
  const std::vector<glm::vec3>* normalsSource_;
  raster::ValidatedIndices indices_;
  std::vector<LitVertex> litVertices_;
  mutable std::vector<glm::vec3> faceNormals_;  // empty until first needed (or for a mesh of no triangles)
  std::unique_ptr<FlatFrameOutputs> flat_;
};

// The window depths the rasterizer gives the vertices of `mesh` drawn
// with these matrices into `fb` (raster::snapVertex of the clip position
// every vertex shader computes, clipFromEye * eyeFromWorld * worldFromModel
// times the position, in float), when every vertex is finite and inside the
// guard band and between the near and far planes (raster::TrivialAccept):
// then the draw clips nothing, and every fragment it writes has a depth in
// [lowest (1 - 2^-20), highest (1 + 2^-20)] (raster/depth_bounds.h,
// depthBoundsInRect). std::nullopt otherwise, or for an empty mesh. Runs
// on the renderer's threads; vertices no triangle uses count too.
struct DepthInterval {
  float lowest, highest;
};
std::optional<DepthInterval> windowDepthInterval(raster::Renderer& renderer, const raster::Framebuffer& fb,
                                                 const raster::RasterState& state, const PreparedMesh& mesh,
                                                 const glm::mat4& worldFromModel, const Camera& camera);

// Draws a prepared mesh (drawLitMesh's contract): per frame only the
// matrices, the eye-space lighting, the flat paths' per-face lighting (in
// parallel on the renderer's threads, timed as the renderer's msApplication)
// and the draw.
void drawLitMesh(raster::Renderer& renderer, raster::Framebuffer& fb, const raster::RasterState& state,
                 const PreparedMesh& mesh, const glm::mat4& worldFromModel, const Camera& camera,
                 const LightingEnvironment& lighting, const Surface& surface, std::uint32_t firstPrimitiveId);

}  // namespace tessera::shading
