#include "raster/index_validation.h"

#include <stdexcept>
#include <string>

namespace tessera::raster {

namespace {

[[noreturn]] void throwFirstOutOfRange(std::span<const std::uint32_t> indices, std::size_t vertexCount) {
  for (std::size_t i = 0; i < indices.size(); ++i) {
    if (indices[i] >= vertexCount) {
      throw std::invalid_argument("index " + std::to_string(i) + " = " + std::to_string(indices[i]) +
                                  " out of range (" + std::to_string(vertexCount) + " vertices)");
    }
  }
  throw std::logic_error("throwFirstOutOfRange: every index is in range");
}

void checkMultipleOfThree(std::span<const std::uint32_t> indices) {
  if (indices.size() % 3 != 0) {
    throw std::invalid_argument("index count " + std::to_string(indices.size()) + " is not a multiple of 3");
  }
}

}  // namespace

void validateTriangleIndices(std::span<const std::uint32_t> indices, std::size_t vertexCount) {
  checkMultipleOfThree(indices);
  for (std::uint32_t index : indices) {
    if (index >= vertexCount) throwFirstOutOfRange(indices, vertexCount);
  }
}

void validateTriangleIndices(std::span<const std::uint32_t> indices, std::size_t vertexCount,
                             std::vector<IndexRange>& chunkRanges) {
  checkMultipleOfThree(indices);
  constexpr std::size_t kChunkIndices = 3 * kTrianglesPerChunk;
  chunkRanges.resize((indices.size() + kChunkIndices - 1) / kChunkIndices);
  for (std::size_t c = 0; c < chunkRanges.size(); ++c) {
    const std::size_t first = c * kChunkIndices;
    const std::size_t last = first + kChunkIndices < indices.size() ? first + kChunkIndices : indices.size();
    // A min / max reduction without branches (vectorized); the message for
    // an index out of range comes from a second, rare scan.
    std::uint32_t lowest = 0xFFFFFFFFu, highest = 0;
    for (std::size_t i = first; i < last; ++i) {
      lowest = indices[i] < lowest ? indices[i] : lowest;
      highest = indices[i] > highest ? indices[i] : highest;
    }
    if (highest >= vertexCount) throwFirstOutOfRange(indices, vertexCount);
    chunkRanges[c] = {lowest, std::size_t(highest) + 1};
  }
}

void ValidatedIndices::checkVertexCount(std::size_t vertices) const {
  if (vertices < vertexCount_) {
    throw std::invalid_argument("indices were validated for " + std::to_string(vertexCount_) + " vertices, " +
                                std::to_string(vertices) + " given");
  }
}

}  // namespace tessera::raster
