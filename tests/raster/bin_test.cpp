// Binning (raster/bin.cpp binChunk) against a per-pixel check of its
// contract: every tile in which a triangle covers some pixel centre holds
// the triangle, no tile outside the triangle's pixel box does, and each bin
// lists its triangles in submission order, once.
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "raster/bin.h"
#include "raster/setup.h"

namespace tessera::testing {
namespace {

// Whether the triangle covers the centre of pixel (x, y): the rasterizer's
// rule (raster/coverage.h), E > threshold for all three edges, evaluated
// directly at the pixel's fixed-point centre.
bool coversCentre(const raster::SetupTriangle& t, int x, int y) {
  const std::int64_t px = std::int64_t(x) * raster::kSubpixelOne + raster::kSubpixelHalf;
  const std::int64_t py = std::int64_t(y) * raster::kSubpixelOne + raster::kSubpixelHalf;
  for (const raster::EdgeFunction& e : t.edge) {
    if (e.at(px, py) <= e.threshold()) return false;
  }
  return true;
}

// Tile sizes that are powers of two (binned with shifts) and that are not
// (48, 56, 24: divisions), on a framebuffer that none of them divides, with
// triangles from under a pixel to a third of the screen.
TEST(Binning, EveryTileWithACoveredCentreHoldsTheTriangleAndNoTileOutsideItsBox) {
  constexpr int kW = 203, kH = 131;
  const raster::Viewport viewport{kW, kH};
  raster::SetupChunk chunk;
  chunk.reset(0);
  std::mt19937 rng(41);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f), size(0.003f, 0.35f);
  std::uint32_t id = 0;
  for (int i = 0; i < 1500; ++i) {
    const float cx = unit(rng), cy = unit(rng), s = size(rng);
    float v[3][4];
    for (int k = 0; k < 3; ++k) {
      const float values[4] = {cx + s * unit(rng), cy + s * unit(rng), 0.5f, 1.0f};
      std::memcpy(v[k], values, sizeof values);
    }
    raster::setupTriangle(v[0], v[1], v[2], 0, viewport, raster::CullMode::None, id++, chunk);
  }
  ASSERT_GT(chunk.triangles.size(), 1000u);
  for (int tileSize : {8, 16, 24, 48, 56, 64}) {
    const raster::TileGrid grid(kW, kH, tileSize);
    raster::binChunk(grid, chunk);
    // Expected membership, from the pixels.
    std::vector<std::vector<char>> covered(grid.tileCount(), std::vector<char>(chunk.triangles.size(), 0));
    std::size_t singleTile = 0, severalTiles = 0;
    for (std::size_t i = 0; i < chunk.triangles.size(); ++i) {
      const raster::SetupTriangle& t = chunk.triangles[i];
      (t.minX / tileSize == t.maxX / tileSize && t.minY / tileSize == t.maxY / tileSize ? singleTile : severalTiles) += 1;
      for (int y = t.minY; y <= t.maxY; ++y) {
        for (int x = t.minX; x <= t.maxX; ++x) {
          if (coversCentre(t, x, y)) {
            covered[std::size_t(y / tileSize) * std::size_t(grid.tilesX()) + std::size_t(x / tileSize)][i] = 1;
          }
        }
      }
    }
    ASSERT_GT(singleTile, 50u) << tileSize;
    ASSERT_GT(severalTiles, 100u) << tileSize;
    for (std::size_t tile = 0; tile < grid.tileCount(); ++tile) {
      const raster::TileRect rect = grid.tileRect(tile);
      const std::string label = "tile size " + std::to_string(tileSize) + ", tile " + std::to_string(tile);
      std::vector<char> binned(chunk.triangles.size(), 0);
      std::int64_t previous = -1;
      for (const std::uint32_t i : chunk.bin(tile)) {
        ASSERT_LT(i, chunk.triangles.size()) << label;
        ASSERT_GT(std::int64_t(i), previous) << label << ": out of submission order or twice";
        previous = i;
        binned[i] = 1;
        const raster::SetupTriangle& t = chunk.triangles[i];
        EXPECT_TRUE(t.minX < rect.x1 && t.maxX >= rect.x0 && t.minY < rect.y1 && t.maxY >= rect.y0)
            << label << ": triangle " << i << " binned outside its box";
      }
      for (std::size_t i = 0; i < chunk.triangles.size(); ++i) {
        if (covered[tile][i]) {
          EXPECT_TRUE(binned[i]) << label << ": triangle " << i << " covers a centre here";
        }
      }
    }
  }
}

}  // namespace
}  // namespace tessera::testing
