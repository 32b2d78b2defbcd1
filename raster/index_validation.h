// index_validation.h — the API-boundary check of a triangle index list:
// three indices per triangle, each below the vertex count. Shared by the
// pipeline and by every caller that indexes vertices before it (CPU-side
// shading paths, normal generation), so the rule and its message exist once.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace tessera::raster {

// Triangles per front-end chunk (front_end.h): also the unit of the index
// ranges below. Fixed, never derived from the thread count.
inline constexpr std::size_t kTrianglesPerChunk = 4096;

// The vertices a run of triangles indexes: every index i of the run has
// begin <= i < end (begin == end for a run of no triangles). A draw shades
// only the vertices of the batch of chunks it is setting up (front_end.h).
struct IndexRange {
  std::size_t begin = 0, end = 0;
};

// Throws std::invalid_argument naming the first offending index.
void validateTriangleIndices(std::span<const std::uint32_t> indices, std::size_t vertexCount);

// The same check, and in the same pass the index range of every chunk of
// kTrianglesPerChunk triangles into `chunkRanges` (resized to the chunk count).
void validateTriangleIndices(std::span<const std::uint32_t> indices, std::size_t vertexCount,
                             std::vector<IndexRange>& chunkRanges);

// An index list checked once, for meshes drawn many times (prepare once,
// draw many): holds the span (not the data) and the vertex count it was
// checked against. Throws as validateTriangleIndices.
class ValidatedIndices {
 public:
  ValidatedIndices() = default;
  ValidatedIndices(std::span<const std::uint32_t> indices, std::size_t vertexCount)
      : indices_(indices), vertexCount_(vertexCount) {
    validateTriangleIndices(indices, vertexCount, chunkRanges_);
  }
  std::span<const std::uint32_t> indices() const { return indices_; }
  std::size_t vertexCount() const { return vertexCount_; }
  // Per chunk of kTrianglesPerChunk triangles, the vertices it indexes.
  std::span<const IndexRange> chunkRanges() const { return chunkRanges_; }
  // Throws std::invalid_argument when fewer vertices are drawn than checked against.
  void checkVertexCount(std::size_t vertices) const;

 private:
  std::span<const std::uint32_t> indices_;
  std::size_t vertexCount_ = 0;
  std::vector<IndexRange> chunkRanges_;
};

}  // namespace tessera::raster
