// raster_harness.h — small helpers that feed test triangles through
// raster::Renderer and read coverage back.
//
// Window-space or clip-space triangles -> AttrVertex arrays, a non-indexed
// draw, and per-pixel coverage / primitive-ID masks.
// Does not: decide what is correct (reference_raster.h and the tests do).
#pragma once

#include <cstdint>
#include <numeric>
#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "raster/framebuffer.h"
#include "raster/draw.h"
#include "raster/raster_state.h"
#include "tests/support/reference_raster.h"
#include "tests/support/test_shaders.h"

namespace tessera::testing {

// Everything passes, nothing culled: pure coverage.
inline raster::RasterState coverageState() {
  raster::RasterState state;
  state.cull = raster::CullMode::None;
  state.depth.test = false;
  state.depth.write = false;
  return state;
}

// A float clip position (w = 1) whose NDC is the given window position.
inline glm::vec4 clipFromWindow(glm::dvec2 posWindow, int width, int height, float zNdc = 0.0f) {
  const glm::dvec2 ndc = ndcFromWindow(posWindow, width, height);
  return {float(ndc.x), float(ndc.y), zNdc, 1.0f};
}

inline std::vector<std::uint32_t> sequentialIndices(std::size_t count) {
  std::vector<std::uint32_t> indices(count);
  std::iota(indices.begin(), indices.end(), 0u);
  return indices;
}

// Draws vertices as a triangle list (vertex 3i..3i+2 = triangle i).
template <int N, class FS>
void drawList(raster::Renderer& renderer, raster::Framebuffer& fb, const raster::RasterState& state,
              std::span<const AttrVertex<N>> vertices, const FS& fs, std::uint32_t firstPrimitiveId = 0) {
  const std::vector<std::uint32_t> indices = sequentialIndices(vertices.size());
  renderer.draw(fb, state, vertices, std::span<const std::uint32_t>(indices), PassThroughVS<N>{}, fs,
                firstPrimitiveId);
}

// 1 where the primitive-ID buffer holds `id`.
inline std::vector<std::uint8_t> maskOfId(const raster::Framebuffer& fb, std::uint32_t id) {
  std::vector<std::uint8_t> mask(fb.primitiveIds().size());
  for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = fb.primitiveIds()[i] == id ? 1 : 0;
  return mask;
}

// 1 where any primitive was written.
inline std::vector<std::uint8_t> maskOfAny(const raster::Framebuffer& fb) {
  std::vector<std::uint8_t> mask(fb.primitiveIds().size());
  for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = fb.primitiveIds()[i] != raster::kNoPrimitive ? 1 : 0;
  return mask;
}

// 1 where an ID buffer holds any primitive.
inline std::vector<std::uint8_t> maskOfAnyIds(const std::vector<std::uint32_t>& ids) {
  std::vector<std::uint8_t> mask(ids.size());
  for (std::size_t i = 0; i < mask.size(); ++i) mask[i] = ids[i] != raster::kNoPrimitive ? 1 : 0;
  return mask;
}

// Count of pixels where the two masks differ.
inline int countDifferences(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  int n = 0;
  for (std::size_t i = 0; i < a.size() && i < b.size(); ++i) n += (a[i] != 0) != (b[i] != 0) ? 1 : 0;
  return n;
}

}  // namespace tessera::testing
