// The deferred order's pass 1 (raster/cover_pass.h): the run-per-row path
// for narrow triangles gives the owners, depths and bytes of the block walk.
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "raster/bin.h"
#include "raster/cover_pass.h"
#include "raster/setup.h"
#include "raster/shade_pass.h"
#include "tests/raster/back_end_support.h"

namespace tessera::testing {
namespace {

using raster::Framebuffer;

// Pass 1's run-per-row path for triangles whose box in the tile is at most
// 32 pixels wide (cover_pass.h coverSmallTriangleOwners: one to four runs of
// 8 per row) against the block walk for every triangle: the same owner
// array and depth after pass 1, and the same colour, depth and ID bytes
// after pass 2, for every depth function, with and without depth writes and
// with the test off. The triangles are 1 to ~60 pixels across, so every
// number of runs occurs and all kinds share tiles. The framebuffer's last
// column of tiles is 5 pixels wide (too narrow for one run: the block walk
// there) or 21 (wide enough for one or two runs, not for three or four).
void expectRunsPerRowGiveTheBytesOfTheBlockWalk(int kW) {
  constexpr int kH = 121, kTile = 32;
  const raster::Viewport viewport{kW, kH};
  const raster::TileGrid grid(kW, kH, kTile);
  raster::SetupChunk chunk;
  chunk.reset(2);
  std::mt19937 rng(23);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f), depth01(0.0f, 1.0f), size(0.005f, 0.3f), w(0.5f, 2.0f);
  std::uint32_t id = 0;
  for (int i = 0; i < 5000; ++i) {
    const float cx = unit(rng), cy = unit(rng), s = size(rng);
    float v[3][6];
    for (int k = 0; k < 3; ++k) {
      const float wk = w(rng), x = cx + s * unit(rng), y = cy + s * unit(rng);
      // Depths from a few values, so that equal depths (Equal, LEqual) occur.
      const float z = float(int(depth01(rng) * 4.0f)) / 4.0f;
      const float values[6] = {x * wk, y * wk, z * wk, wk, depth01(rng), depth01(rng)};
      std::memcpy(v[k], values, sizeof values);
    }
    raster::setupTriangle(v[0], v[1], v[2], 2, viewport, raster::CullMode::None, id++, chunk);
  }
  // Large triangles whose tip lies 4 or 20 pixels into a tile column
  // (pointing right) or before its end (pointing left): the tile holding the
  // tip gets a box 4 or 20 pixels wide (one run or three) and 32 tall whose
  // edge values go far beyond int32 (~2 * area * 2^16 far from the opposite
  // edge, and ~2^28 per row along the two long edges, which are ~4000 pixels
  // wide and flat), which the run-per-row path must leave to the block walk.
  for (int k = 1; k < kW / kTile; ++k) {
    for (int into : {4, 20}) {
      const float z = depth01(rng), tipY = 0.5f * unit(rng);
      const float right = (float(k * kTile + into) + 0.25f) * 2.0f / kW - 1.0f;
      const float left = (float(k * kTile - into - 1) + 0.75f) * 2.0f / kW - 1.0f;
      const float far = k % 2 == 0 ? -40.0f : 40.0f, tip = k % 2 == 0 ? right : left;
      const float a[6] = {far, -2.0f, z, 1.0f, depth01(rng), depth01(rng)};
      const float b[6] = {far, 2.0f, z, 1.0f, depth01(rng), depth01(rng)};
      const float c[6] = {tip, tipY, z, 1.0f, depth01(rng), depth01(rng)};
      raster::setupTriangle(a, b, c, 2, viewport, raster::CullMode::None, id++, chunk);
    }
  }
  raster::binChunk(grid, chunk);
  // Triangles whose whole box takes each number of runs (the path also
  // takes parts of wider ones that a tile cuts down), among the one-run ones
  // many taller than one block: many of each kind.
  int runs[4] = {0, 0, 0, 0}, narrowTall = 0;
  for (const raster::SetupTriangle& t : chunk.triangles) {
    const int width = t.maxX - t.minX + 1;
    if (width <= 32) ++runs[(width - 1) / 8];
    narrowTall += width <= 8 && t.maxY - t.minY >= 8;
  }
  ASSERT_GT(runs[0], 800) << runs[0] << " " << runs[1] << " " << runs[2] << " " << runs[3];
  for (int r = 1; r < 4; ++r) ASSERT_GT(runs[r], 300) << r + 1 << " runs";
  ASSERT_GT(narrowTall, 200);

  struct Case {
    bool test, write;
    raster::DepthFunc func;
  };
  const Case cases[] = {{true, true, raster::DepthFunc::Less},     {true, true, raster::DepthFunc::LEqual},
                        {true, true, raster::DepthFunc::Greater},  {true, true, raster::DepthFunc::Equal},
                        {true, true, raster::DepthFunc::NotEqual}, {true, true, raster::DepthFunc::Always},
                        {true, false, raster::DepthFunc::Less},    {false, false, raster::DepthFunc::Less}};
  for (const Case& c : cases) {
    raster::DepthState depth;
    depth.test = c.test;
    depth.func = c.func;
    depth.write = c.write;
    const std::string label = "depth test " + std::to_string(c.test) + " write " + std::to_string(c.write) +
                              " func " + std::to_string(int(c.func));
    std::uint64_t packets = 0;
    const AttrFacingFS<false> fs{&packets};
    Framebuffer fbSmall(kW, kH, raster::PrimitiveIdPlane::Yes), fbWalk(kW, kH, raster::PrimitiveIdPlane::Yes);
    for (Framebuffer* fb : {&fbSmall, &fbWalk}) fb->clear(glm::vec4(0.0f), 0.5f);
    raster::TileScratch small, walk;
    std::uint64_t fragments[2] = {0, 0};
    for (std::size_t tile = 0; tile < grid.tileCount(); ++tile) {
      raster::TileJob job{grid.tileRect(tile), tile, {&chunk, 1}, depth, true};
      raster::coverDeferredBody(job, fbSmall, small, raster::TilePaths{.fuseSingleTriangle = false});
      raster::coverDeferredBody(job, fbWalk, walk,
                                raster::TilePaths{.fuseSingleTriangle = false, .smallTriangles = false});
      ASSERT_EQ(small.owner, walk.owner) << label << ", tile " << tile;
      ASSERT_EQ(std::memcmp(fbSmall.depthRow(0, 0), fbWalk.depthRow(0, 0), sizeof(float) * kW * kH), 0)
          << label << ", tile " << tile;
      fragments[0] += raster::shadeDeferredBody<AttrFacingFS<false>, raster::kLanes>(job, small, fs, fbSmall);
      fragments[1] += raster::shadeDeferredBody<AttrFacingFS<false>, raster::kLanes>(job, walk, fs, fbWalk);
    }
    EXPECT_EQ(fragments[0], fragments[1]) << label;
    EXPECT_GT(fragments[0], 100u) << label;
    expectSameBytes(fbSmall, fbWalk, label);
  }
}

TEST(DeferredShading, RunsPerRowGiveTheBytesOfTheBlockWalk) { expectRunsPerRowGiveTheBytesOfTheBlockWalk(197); }
TEST(DeferredShading, RunsPerRowGiveTheBytesOfTheBlockWalkBesideANarrowTileColumn) {
  expectRunsPerRowGiveTheBytesOfTheBlockWalk(213);
}

}  // namespace
}  // namespace tessera::testing
