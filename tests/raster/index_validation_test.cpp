// Index validation at the API boundary (raster/index_validation.h): each
// chunk's vertex range, the first offending index named, and a draw with bad
// indices refused with the framebuffer untouched.
#include <algorithm>
#include <cstdint>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "raster/draw.h"
#include "raster/index_validation.h"
#include "tests/support/raster_harness.h"
#include "tests/support/test_shaders.h"

namespace tessera::testing {
namespace {

using raster::Framebuffer;
using raster::Renderer;

TEST(IndexValidation, ChunkRangesHoldEveryIndexOfTheirChunk) {
  std::mt19937 rng(3);
  const std::size_t vertexCount = 50000;
  std::uniform_int_distribution<std::uint32_t> pick(0, vertexCount - 1);
  std::vector<std::uint32_t> indices(3 * (2 * raster::kTrianglesPerChunk + 5));
  for (std::size_t i = 0; i < indices.size(); ++i) {
    // Chunk c draws from [c * 10000, c * 10000 + 20000): overlapping ranges.
    const std::size_t chunk = i / (3 * raster::kTrianglesPerChunk);
    indices[i] = std::uint32_t(chunk * 10000 + pick(rng) % 20000);
  }
  std::vector<raster::IndexRange> ranges;
  raster::validateTriangleIndices(indices, vertexCount, ranges);
  ASSERT_EQ(ranges.size(), 3u);
  for (std::size_t c = 0; c < 3; ++c) {
    std::uint32_t lowest = 0xFFFFFFFFu, highest = 0;
    for (std::size_t i = c * 3 * raster::kTrianglesPerChunk;
         i < std::min(indices.size(), (c + 1) * 3 * raster::kTrianglesPerChunk); ++i) {
      lowest = std::min(lowest, indices[i]);
      highest = std::max(highest, indices[i]);
    }
    EXPECT_EQ(ranges[c].begin, lowest) << c;
    EXPECT_EQ(ranges[c].end, std::size_t(highest) + 1) << c;
    EXPECT_GE(ranges[c].begin, c * 10000) << c;  // the ranges are not just [0, vertexCount)
    EXPECT_LT(ranges[c].end, c * 10000 + 20001) << c;
  }
  // The first offending index is named, whichever chunk it is in.
  indices[3 * raster::kTrianglesPerChunk + 7] = std::uint32_t(vertexCount);
  indices[3 * raster::kTrianglesPerChunk + 9] = std::uint32_t(vertexCount + 5);
  try {
    raster::validateTriangleIndices(indices, vertexCount, ranges);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "index " + std::to_string(3 * raster::kTrianglesPerChunk + 7) + " = 50000 out of range (50000 vertices)");
  }
  std::vector<std::uint32_t> empty;
  raster::validateTriangleIndices(empty, 0, ranges);
  EXPECT_TRUE(ranges.empty());
}

TEST(Renderer, RejectsBadIndicesWithInvalidArgument) {
  const std::vector<AttrVertex<1>> vertices = {{{-1, -1, 0, 1}, {0}}, {{1, -1, 0, 1}, {0}}, {{0, 1, 0, 1}, {0}}};
  Renderer renderer({.threads = 1});
  Framebuffer fb(8, 8);
  auto drawIndices = [&](const std::vector<std::uint32_t>& indices) {
    renderer.draw(fb, coverageState(), std::span<const AttrVertex<1>>(vertices),
                  std::span<const std::uint32_t>(indices), PassThroughVS<1>{}, IdColourFS<1>{});
  };
  EXPECT_THROW(drawIndices({0, 1, 3}), std::invalid_argument);           // index == vertex count
  EXPECT_THROW(drawIndices({0, 1, 2, 0, 0xFFFFFFFFu, 1}), std::invalid_argument);
  EXPECT_THROW(drawIndices({0, 1}), std::invalid_argument);              // not a multiple of 3
  EXPECT_THROW(drawIndices({0, 1, 2, 0}), std::invalid_argument);
  // A rejected draw leaves the framebuffer untouched.
  for (std::uint32_t id : fb.primitiveIds()) EXPECT_EQ(id, raster::kNoPrimitive);
  EXPECT_NO_THROW(drawIndices({}));
  EXPECT_NO_THROW(drawIndices({2, 1, 0}));
}

}  // namespace
}  // namespace tessera::testing
