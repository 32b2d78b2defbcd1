// index_validation.h — the API-boundary check of a triangle index list:
// three indices per triangle, each below the vertex count. Shared by the
// pipeline and by every caller that indexes vertices before it (CPU-side
// shading paths, normal generation), so the rule and its message exist once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

namespace tessera::raster {

// Throws std::invalid_argument naming the first offending index.
void validateTriangleIndices(std::span<const std::uint32_t> indices, std::size_t vertexCount);

// An index list checked once, for meshes drawn many times (prepare once,
// draw many): holds the span (not the data) and the vertex count it was
// checked against. Throws as validateTriangleIndices.
class ValidatedIndices {
 public:
  ValidatedIndices() = default;
  ValidatedIndices(std::span<const std::uint32_t> indices, std::size_t vertexCount)
      : indices_(indices), vertexCount_(vertexCount) {
    validateTriangleIndices(indices, vertexCount);
  }
  std::span<const std::uint32_t> indices() const { return indices_; }
  std::size_t vertexCount() const { return vertexCount_; }
  // Throws std::invalid_argument when fewer vertices are drawn than checked against.
  void checkVertexCount(std::size_t vertices) const;

 private:
  std::span<const std::uint32_t> indices_;
  std::size_t vertexCount_ = 0;
};

}  // namespace tessera::raster
