// Deferred pass 2 in row order (raster/row_order_pass.h) gives the bytes of
// the per-triangle order (shade_pass.h), for tiles of few, large triangles
// whose runs mix several triangles and both facings.
#include <cstdint>
#include <random>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "raster/bin.h"
#include "raster/cover_pass.h"
#include "raster/setup.h"
#include "raster/shade_pass.h"
#include "tests/raster/back_end_support.h"

namespace tessera::testing {
namespace {

using raster::Framebuffer;

// Perspective triangles 10 to 80 pixels across, of both facings, hiding
// parts of each other, on a frame whose last tile column and row are partial
// (at tile 32 a column 5 pixels wide, whose scratch row is narrower than a
// 16-lane run: triangle order; at 40, scratch rows of 64 with 24 columns past
// the tile). For every tile size, both colour planes and both packet widths, the row order and the per-triangle order must write
// the same colour, depth and primitive-ID bytes and count the same fragments.
// The test also asserts that the row order ran where it is meant to be
// tested: in many tiles, with runs of two or more triangles and runs of both
// facings, since a run of one triangle cannot tell a wrong lane selection
// from a right one, and that both ways of filling a run's varying constants
// ran: the slot tables' permutation (16-lane runs in tiles of at most 16
// slots) and the per-triangle selects (8-lane runs, and more slots).
TEST(DeferredShading, RowOrderGivesTheBytesOfTheTriangleOrder) {
  constexpr int kW = 421, kH = 261;
  const raster::Viewport viewport{kW, kH};
  raster::SetupChunk chunk;
  chunk.reset(2);
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f), size(0.05f, 0.3f);
  for (std::uint32_t i = 0; i < 120; ++i) {
    const float cx = unit(rng), cy = unit(rng), s = size(rng);
    addScatteredTriangle(rng, cx, cy, s, viewport, i, chunk);
  }
  const FacingCounts facings = countFacings(chunk);
  ASSERT_GT(facings.front, 20);
  ASSERT_GT(facings.back, 20);

  raster::DepthState depth;
  depth.test = true;
  depth.func = raster::DepthFunc::Less;
  depth.write = true;
  int permutedTiles = 0, selectedTiles = 0;  // row-order tiles that take the permutation, the selects
  for (int tileSize : {32, 40, 64}) {
    const raster::TileGrid grid(kW, kH, tileSize);
    raster::binChunk(grid, chunk);
    for (raster::ColorPlane plane : {raster::ColorPlane::Float, raster::ColorPlane::Unorm8}) {
      for (int lanes : {raster::kLanes, raster::kWideLanes}) {
        const std::string label = "tile " + std::to_string(tileSize) + ", " +
                                  (plane == raster::ColorPlane::Float ? "float" : "unorm8") + ", " +
                                  std::to_string(lanes) + " lanes";
        std::uint64_t packets = 0, fragments[2] = {0, 0};
        const AttrFacingFS<true> fs{&packets};
        Framebuffer fbRows(kW, kH, raster::PrimitiveIdPlane::Yes, plane),
            fbTriangles(kW, kH, raster::PrimitiveIdPlane::Yes, plane);
        for (Framebuffer* fb : {&fbRows, &fbTriangles}) fb->clear(glm::vec4(0.0f));
        raster::TileScratch scratch;
        int rowOrderTiles = 0, mixedRuns = 0, bothFacingRuns = 0;
        for (std::size_t tile = 0; tile < grid.tileCount(); ++tile) {
          const raster::TileJob job{grid.tileRect(tile), tile, {&chunk, 1}, depth, true};
          for (int rows = 0; rows < 2; ++rows) {
            Framebuffer& fb = rows == 1 ? fbRows : fbTriangles;
            const raster::TilePaths paths{.rowOrder = rows == 1};
            raster::coverDeferredBody(job, fb, scratch, paths);
            if (rows == 1 && !scratch.singleTriangle && raster::prefersRowOrder(scratch, job.rect, lanes)) {
              ++rowOrderTiles;
              (lanes == raster::kWideLanes && scratch.slots.size() <= std::size_t(lanes) ? permutedTiles : selectedTiles) += 1;
              // Runs of `lanes` pixels from the tile's left edge, as the pass reads them.
              const int stride = 1 << raster::scratchStrideShift(job.rect);
              for (int y = 0; y < job.rect.y1 - job.rect.y0; ++y) {
                for (int x0 = 0; x0 < stride; x0 += lanes) {
                  std::set<std::uint32_t> slots;
                  std::set<bool> facings;
                  for (int l = 0; l < lanes; ++l) {
                    const std::uint32_t s = scratch.owner[std::size_t(y * stride + x0 + l)];
                    if (s == raster::TileScratch::kNone) continue;
                    slots.insert(s);
                    facings.insert(chunk.triangles[scratch.slots[s].triangle].frontFacing);
                  }
                  mixedRuns += slots.size() >= 2;
                  bothFacingRuns += facings.size() == 2;
                }
              }
            }
            fragments[rows] += lanes == raster::kLanes
                                   ? raster::shadeDeferredBody<AttrFacingFS<true>, raster::kLanes>(job, scratch, fs, fb, paths)
                                   : raster::shadeDeferredBody<AttrFacingFS<true>, raster::kWideLanes>(job, scratch, fs, fb, paths);
          }
        }
        EXPECT_GT(rowOrderTiles, 20) << label;
        EXPECT_GT(mixedRuns, 100) << label;
        EXPECT_GT(bothFacingRuns, 40) << label;
        EXPECT_EQ(fragments[1], fragments[0]) << label;
        EXPECT_GT(fragments[0], 5000u) << label;
        expectSameBytes(fbRows, fbTriangles, label);
      }
    }
  }
  EXPECT_GT(permutedTiles, 100);
  EXPECT_GT(selectedTiles, 100);
}

}  // namespace
}  // namespace tessera::testing
