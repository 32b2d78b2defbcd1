// The depth bounds of a covered tile (raster/depth_bounds.h):
// depthPassesInRect and depthFailsInRect hold at every pixel of the tile, and
// tileWrittenWhole takes only the tiles it may.
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "raster/bin.h"
#include "raster/cover_pass.h"
#include "raster/depth_bounds.h"
#include "raster/setup.h"
#include "raster/shade_pass.h"
#include "tests/raster/back_end_support.h"

namespace tessera::testing {
namespace {

using raster::Framebuffer;

// depthPassesInRect's and depthFailsInRect's bounds (depth_bounds.h): wherever
// they answer that every fragment of a covered tile passes (fails) Less or
// LEqual against a stored depth, every depth the rasterizer computes there
// (drawn here with Always) does; and they are not so loose that they refuse
// a stored depth 2^-18 above the tile's largest (below its smallest).
// tileWrittenWhole takes such tiles only with depth writes on, and only
// where the triangle is the tile's only one.
TEST(DeferredShading, DepthPassesAndFailsInRectHoldAtEveryPixelOfTheTile) {
  constexpr int kW = 203, kH = 121, kTile = 16;
  const raster::Viewport viewport{kW, kH};
  const raster::TileGrid grid(kW, kH, kTile);
  std::mt19937 rng(31);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f), depth01(0.0f, 1.0f), w(0.5f, 2.0f);
  int checkedTiles = 0, acceptedTiles = 0;
  for (int trial = 0; trial < 40; ++trial) {
    raster::SetupChunk chunk;
    chunk.reset(2);
    float v[3][6];
    for (int k = 0; k < 3; ++k) {
      const float wk = w(rng), x = 2.5f * unit(rng), y = 2.5f * unit(rng), z = depth01(rng);
      const float values[6] = {x * wk, y * wk, (2.0f * z - 1.0f) * wk, wk, 0.5f, 0.25f};
      std::memcpy(v[k], values, sizeof values);
    }
    raster::setupTriangle(v[0], v[1], v[2], 2, viewport, raster::CullMode::None, 0, chunk);
    if (chunk.triangles.empty()) continue;
    raster::binChunk(grid, chunk);
    const raster::SetupTriangle& t = chunk.triangles[0];
    Framebuffer fb(kW, kH, raster::PrimitiveIdPlane::No);
    fb.clear(glm::vec4(0.0f));
    raster::DepthState always;
    always.test = true;
    always.func = raster::DepthFunc::Always;
    always.write = true;
    std::uint64_t packets = 0;
    const AttrFacingFS<false> fs{&packets};
    raster::TileScratch scratch;
    for (std::size_t tile = 0; tile < grid.tileCount(); ++tile) {
      const raster::TileJob job{grid.tileRect(tile), tile, {&chunk, 1}, always, false};
      const raster::TilePaths walkOnly{.coveredTile = false};
      raster::coverDeferredBody(job, fb, scratch, walkOnly);
      raster::shadeDeferredBody<AttrFacingFS<false>, raster::kLanes>(job, scratch, fs, fb, walkOnly);
    }
    for (std::size_t tile = 0; tile < grid.tileCount(); ++tile) {
      const raster::TileRect rect = grid.tileRect(tile);
      if (!raster::triangleCoversRect(t, rect)) continue;
      ++checkedTiles;
      float highest = 0.0f;
      for (int y = rect.y0; y < rect.y1; ++y) {
        for (int x = rect.x0; x < rect.x1; ++x) highest = std::max(highest, fb.depth(x, y));
      }
      EXPECT_TRUE(raster::depthPassesInRect(t, rect, raster::DepthFunc::Less, highest * (1.0f + 0x1p-18f)))
          << "trial " << trial << " tile " << tile;
      EXPECT_FALSE(raster::depthPassesInRect(t, rect, raster::DepthFunc::Greater, 2.0f));
      float lowest = 2.0f;
      for (int y = rect.y0; y < rect.y1; ++y) {
        for (int x = rect.x0; x < rect.x1; ++x) lowest = std::min(lowest, fb.depth(x, y));
      }
      EXPECT_TRUE(raster::depthFailsInRect(t, rect, raster::DepthFunc::Less, lowest * (1.0f - 0x1p-18f)))
          << "trial " << trial << " tile " << tile;
      EXPECT_FALSE(raster::depthFailsInRect(t, rect, raster::DepthFunc::Greater, -1.0f));
      for (int step = -4; step <= 64; ++step) {
        const float stored = lowest * (1.0f - float(step) * 0x1p-24f);
        for (raster::DepthFunc func : {raster::DepthFunc::Less, raster::DepthFunc::LEqual}) {
          if (!raster::depthFailsInRect(t, rect, func, stored)) continue;
          ++acceptedTiles;
          for (int y = rect.y0; y < rect.y1; ++y) {
            for (int x = rect.x0; x < rect.x1; ++x) {
              ASSERT_FALSE(raster::depthPasses(func, fb.depth(x, y), stored))
                  << "trial " << trial << " tile " << tile << " at " << x << "," << y << ": " << fb.depth(x, y)
                  << " against " << stored;
            }
          }
        }
      }
      for (int step = -4; step <= 64; ++step) {
        const float stored = highest * (1.0f + float(step) * 0x1p-23f);
        for (raster::DepthFunc func : {raster::DepthFunc::Less, raster::DepthFunc::LEqual}) {
          if (!raster::depthPassesInRect(t, rect, func, stored)) continue;
          ++acceptedTiles;
          for (int y = rect.y0; y < rect.y1; ++y) {
            for (int x = rect.x0; x < rect.x1; ++x) {
              ASSERT_TRUE(raster::depthPasses(func, fb.depth(x, y), stored))
                  << "trial " << trial << " tile " << tile << " at " << x << "," << y << ": " << fb.depth(x, y)
                  << " against " << stored;
            }
          }
        }
      }
      // Only the tile's triangle, with depth writes, and a width of a multiple of 16.
      raster::DepthState less;
      less.test = true;
      less.func = raster::DepthFunc::Less;
      less.write = true;
      const raster::ClearValues clear{glm::vec4(0.0f), 1.5f};
      const raster::TileJob job{rect, tile, {&chunk, 1}, less, false};
      EXPECT_EQ(raster::tileWrittenWhole(job, clear), (rect.x1 - rect.x0) % raster::kWideLanes == 0);
      less.write = false;
      EXPECT_FALSE(raster::tileWrittenWhole(raster::TileJob{rect, tile, {&chunk, 1}, less, false}, clear));
    }
  }
  EXPECT_GT(checkedTiles, 200);
  EXPECT_GT(acceptedTiles, checkedTiles);
}

}  // namespace
}  // namespace tessera::testing
