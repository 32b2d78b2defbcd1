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

}  // namespace tessera::raster
