#include "raster/index_validation.h"

#include <stdexcept>
#include <string>

namespace tessera::raster {

void validateTriangleIndices(std::span<const std::uint32_t> indices, std::size_t vertexCount) {
  if (indices.size() % 3 != 0) {
    throw std::invalid_argument("index count " + std::to_string(indices.size()) + " is not a multiple of 3");
  }
  for (std::size_t i = 0; i < indices.size(); ++i) {
    if (indices[i] >= vertexCount) {
      throw std::invalid_argument("index " + std::to_string(i) + " = " + std::to_string(indices[i]) +
                                  " out of range (" + std::to_string(vertexCount) + " vertices)");
    }
  }
}

void ValidatedIndices::checkVertexCount(std::size_t vertices) const {
  if (vertices < vertexCount_) {
    throw std::invalid_argument("indices were validated for " + std::to_string(vertexCount_) + " vertices, " +
                                std::to_string(vertices) + " given");
  }
}

}  // namespace tessera::raster
