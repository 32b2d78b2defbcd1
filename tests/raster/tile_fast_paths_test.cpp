// The one-triangle tiles' fast paths (raster/tile_fast_paths.h): a tile of
// one triangle in one pass, and a tile it covers in rows of packets, give the
// bytes of the two deferred passes (and of the immediate order).
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "raster/bin.h"
#include "raster/cover_pass.h"
#include "raster/depth_bounds.h"
#include "raster/immediate.h"
#include "raster/isa.h"
#include "raster/setup.h"
#include "raster/shade_pass.h"
#include "raster/tile_kernels.h"
#include "tests/raster/back_end_support.h"
#include "tests/support/test_shaders.h"

namespace tessera::testing {
namespace {

using raster::Framebuffer;

// A tile binned one triangle is rasterized and shaded in one pass
// (tile_fast_paths.h shadeSingleTriangle); every other tile, and every tile with
// TilePaths::fuseSingleTriangle off, takes the two deferred passes. Both must give the
// same colour, depth and primitive-ID bytes on every instruction set, and
// the colour of the immediate order (every fragment shaded), which is the
// definition the deferred order reproduces.
TEST(DeferredShading, OneTrianglePassGivesTheSameBytesAsTwoPasses) {
  constexpr int kW = 203, kH = 121, kTile = 32;  // partial tiles at the right and bottom edges
  const raster::Viewport viewport{kW, kH};
  const raster::TileGrid grid(kW, kH, kTile);
  raster::SetupChunk chunk;
  chunk.reset(2);
  // x, y in NDC, z, w, then the two varyings (attr[0], attr[1]).
  auto vertex = [](float x, float y, float z, float w, float a, float b) {
    return std::vector<float>{x * w, y * w, z * w, w, a, b};
  };
  std::uint32_t id = 0;
  auto add = [&](const std::vector<float>& a, const std::vector<float>& b, const std::vector<float>& c) {
    raster::setupTriangle(a.data(), b.data(), c.data(), 2, viewport, raster::CullMode::None, id++, chunk);
  };
  // A large perspective triangle alone in most of its tiles, a second one
  // overlapping part of it in depth (in front in some pixels, behind in
  // others), and small ones that share tiles with both.
  add(vertex(-1.0f, -1.0f, 0.5f, 1.0f, 0.0f, 1.0f), vertex(1.0f, -1.0f, 0.2f, 3.0f, 1.0f, 0.0f),
      vertex(-1.0f, 1.0f, 0.8f, 1.5f, 0.5f, 0.5f));
  add(vertex(0.9f, 0.95f, 0.1f, 2.0f, 0.25f, 0.75f), vertex(-0.3f, 0.2f, 0.9f, 1.0f, 0.75f, 0.25f),
      vertex(0.95f, -0.6f, 0.6f, 1.2f, 0.1f, 0.9f));
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f), depth01(0.0f, 1.0f);
  for (int i = 0; i < 12; ++i) {
    const float cx = unit(rng), cy = unit(rng);
    add(vertex(cx, cy, depth01(rng), 1.0f, 0.3f, 0.6f), vertex(cx + 0.08f, cy + 0.02f, depth01(rng), 1.0f, 0.6f, 0.3f),
        vertex(cx + 0.03f, cy + 0.1f, depth01(rng), 1.0f, 0.9f, 0.1f));
  }
  raster::binChunk(grid, chunk);
  int single = 0, several = 0;
  for (std::size_t tile = 0; tile < grid.tileCount(); ++tile) {
    single += chunk.bin(tile).size() == 1;
    several += chunk.bin(tile).size() > 1;
  }
  ASSERT_GT(single, 3);
  ASSERT_GT(several, 3);

  raster::DepthState depth;
  depth.test = true;
  depth.func = raster::DepthFunc::Less;
  depth.write = true;
  const IdColourFS<2> deferred{};
  const IdColourFS<2, true> immediate{};
  for (raster::Isa isa : raster::kAllIsas) {
    if (!raster::cpuSupports(isa)) continue;
    Framebuffer fused(kW, kH, raster::PrimitiveIdPlane::Yes), split(kW, kH, raster::PrimitiveIdPlane::Yes),
        every(kW, kH, raster::PrimitiveIdPlane::Yes);
    for (Framebuffer* fb : {&fused, &split, &every}) fb->clear(glm::vec4(0.0f));
    raster::TileScratch scratch;
    const raster::CoverDeferredFn cover = raster::coverDeferredKernel(isa);
    const raster::ShadeDeferredFn shade = raster::shadeDeferredKernel<IdColourFS<2>>(isa);
    std::uint64_t fusedFragments = 0, splitFragments = 0;
    for (std::size_t tile = 0; tile < grid.tileCount(); ++tile) {
      for (bool fuse : {true, false}) {
        const raster::TileJob job{grid.tileRect(tile), tile, {&chunk, 1}, depth, true};
        Framebuffer& fb = fuse ? fused : split;
        cover(job, fb, scratch, raster::TilePaths{.fuseSingleTriangle = fuse});
        (fuse ? fusedFragments : splitFragments) += shade(job, scratch, &deferred, fb);
      }
      const raster::TileJob job{grid.tileRect(tile), tile, {&chunk, 1}, depth, true};
      raster::rasterizeImmediateBody(job, immediate, every);
    }
    const std::string name(raster::isaName(isa));
    EXPECT_EQ(fusedFragments, splitFragments) << name;
    EXPECT_GT(fusedFragments, std::uint64_t(kW * kH / 2)) << name;
    EXPECT_EQ(std::memcmp(fused.colors().data(), split.colors().data(), sizeof(glm::vec4) * kW * kH), 0) << name;
    EXPECT_EQ(std::memcmp(fused.depths().data(), split.depths().data(), sizeof(float) * kW * kH), 0) << name;
    EXPECT_EQ(fused.primitiveIds(), split.primitiveIds()) << name;
    EXPECT_EQ(std::memcmp(fused.colors().data(), every.colors().data(), sizeof(glm::vec4) * kW * kH), 0) << name;
    EXPECT_EQ(fused.primitiveIds(), every.primitiveIds()) << name;
  }
}

// A tile whose only triangle covers all of it is shaded in rows of packets
// (tile_fast_paths.h shadeCoveredTile) instead of the block walk: the same colour,
// depth and ID bytes and fragment counts for 8- and 16-lane packets, both
// colour planes and every depth function (with writes, without, test off).
// The stored depths are the triangle's own at two pixels in three (so Equal
// and LEqual pass there and Less does not), random elsewhere, NaN at a few;
// the framebuffer's last tile column is 11 pixels wide (not a multiple of
// the packet width: the block walk there).
TEST(DeferredShading, CoveredTilePathGivesTheBytesOfTheBlockWalk) {
  constexpr int kW = 203, kH = 121, kTile = 32;
  const raster::Viewport viewport{kW, kH};
  const raster::TileGrid grid(kW, kH, kTile);
  raster::SetupChunk chunk;
  chunk.reset(2);
  // One perspective triangle over the whole viewport: x, y in NDC, z, w,
  // then the two varyings.
  const float v[3][6] = {{-1.5f * 1.0f, -1.5f * 1.0f, 0.3f * 1.0f, 1.0f, 0.0f, 1.0f},
                         {3.5f * 2.5f, -1.5f * 2.5f, 0.9f * 2.5f, 2.5f, 1.0f, 0.25f},
                         {-1.5f * 0.7f, 3.5f * 0.7f, -0.2f * 0.7f, 0.7f, 0.5f, 0.0f}};
  raster::setupTriangle(v[0], v[1], v[2], 2, viewport, raster::CullMode::None, 0, chunk);
  ASSERT_EQ(chunk.triangles.size(), 1u);
  raster::binChunk(grid, chunk);
  int covered16 = 0;
  for (std::size_t tile = 0; tile < grid.tileCount(); ++tile) {
    const raster::TileRect rect = grid.tileRect(tile);
    ASSERT_TRUE(raster::triangleCoversRect(chunk.triangles[0], rect)) << "tile " << tile;
    covered16 += (rect.x1 - rect.x0) % raster::kWideLanes == 0;
  }
  ASSERT_GT(covered16, 10);
  ASSERT_LT(covered16, int(grid.tileCount()));

  struct Case {
    bool test, write;
    raster::DepthFunc func;
  };
  const Case cases[] = {{true, true, raster::DepthFunc::Less},     {true, true, raster::DepthFunc::LEqual},
                        {true, true, raster::DepthFunc::Greater},  {true, true, raster::DepthFunc::Equal},
                        {true, true, raster::DepthFunc::NotEqual}, {true, true, raster::DepthFunc::Always},
                        {true, false, raster::DepthFunc::GEqual},  {false, false, raster::DepthFunc::Less}};
  for (raster::ColorPlane plane : {raster::ColorPlane::Float, raster::ColorPlane::Unorm8}) {
    // The stored depths: the triangle's own (drawn with Always), then
    // replaced at random pixels.
    Framebuffer prefilled(kW, kH, raster::PrimitiveIdPlane::Yes, plane);
    prefilled.clear(glm::vec4(0.0f));
    {
      raster::DepthState always;
      always.test = true;
      always.func = raster::DepthFunc::Always;
      always.write = true;
      std::uint64_t packets = 0;
      const AttrFacingFS<false> fs{&packets};
      raster::TileScratch scratch;
      for (std::size_t tile = 0; tile < grid.tileCount(); ++tile) {
        const raster::TileJob job{grid.tileRect(tile), tile, {&chunk, 1}, always, true};
        const raster::TilePaths walkOnly{.coveredTile = false};
        raster::coverDeferredBody(job, prefilled, scratch, walkOnly);
        raster::shadeDeferredBody<AttrFacingFS<false>, raster::kLanes>(job, scratch, fs, prefilled, walkOnly);
      }
    }
    std::mt19937 rng(29);
    std::uniform_real_distribution<float> depth01(0.0f, 1.0f);
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) {
        const std::uint32_t draw = rng() % 64;
        if (draw == 0) {
          prefilled.depth(x, y) = std::numeric_limits<float>::quiet_NaN();
        } else if (draw < 22) {
          prefilled.depth(x, y) = depth01(rng);
        }
      }
    }
    // A second set of stored depths in front of the triangle (0.05, NaN at
    // a few pixels), but for one pixel at 1 in two tiles out of three: the
    // other tiles take the early exit for a tile the triangle is behind for
    // sure (depthFailsInRect), and a tile that took it wrongly would miss
    // its one visible pixel.
    Framebuffer inFront = prefilled;
    int tilesBehind = 0, visibleInFront = 0;
    for (int y = 0; y < kH; ++y) {
      for (int x = 0; x < kW; ++x) inFront.depth(x, y) = rng() % 64 == 0 ? std::numeric_limits<float>::quiet_NaN() : 0.05f;
    }
    for (std::size_t tile = 0; tile < grid.tileCount(); ++tile) {
      const raster::TileRect rect = grid.tileRect(tile);
      if (tile % 3 != 0) {
        inFront.depth(rect.x0 + int(rng() % unsigned(rect.x1 - rect.x0)), rect.y0 + int(rng() % unsigned(rect.y1 - rect.y0))) = 1.0f;
        ++visibleInFront;
      } else if ((rect.x1 - rect.x0) % raster::kWideLanes == 0) {
        ASSERT_TRUE(raster::depthFailsInRect(chunk.triangles[0], rect, raster::DepthFunc::Less,
                                             raster::storedDepthMax(inFront, rect)));
        ++tilesBehind;
      }
    }
    ASSERT_GT(tilesBehind, 5);
    for (int lanes : {raster::kLanes, raster::kWideLanes}) {
      for (const Case& c : cases) {
       for (const Framebuffer* start : {&prefilled, &inFront}) {
        raster::DepthState depth;
        depth.test = c.test;
        depth.func = c.func;
        depth.write = c.write;
        const std::string label = std::string(plane == raster::ColorPlane::Float ? "float" : "unorm8") + ", " +
                                  std::to_string(lanes) + " lanes, depth test " + std::to_string(c.test) +
                                  " write " + std::to_string(c.write) + " func " + std::to_string(int(c.func)) +
                                  (start == &inFront ? ", stored in front" : "");
        std::uint64_t packets = 0;
        const AttrFacingFS<false> fs{&packets};
        Framebuffer fbCovered = *start, fbWalk = *start;
        raster::TileScratch scratch;
        std::uint64_t fragments[2] = {0, 0};
        for (std::size_t tile = 0; tile < grid.tileCount(); ++tile) {
          const raster::TileJob job{grid.tileRect(tile), tile, {&chunk, 1}, depth, true};
          for (int walk = 0; walk < 2; ++walk) {
            const raster::TilePaths paths{.coveredTile = walk == 0};
            Framebuffer& fb = walk == 0 ? fbCovered : fbWalk;
            raster::coverDeferredBody(job, fb, scratch, paths);
            fragments[walk] +=
                lanes == raster::kLanes
                    ? raster::shadeDeferredBody<AttrFacingFS<false>, raster::kLanes>(job, scratch, fs, fb, paths)
                    : raster::shadeDeferredBody<AttrFacingFS<false>, raster::kWideLanes>(job, scratch, fs, fb, paths);
          }
        }
        EXPECT_EQ(fragments[0], fragments[1]) << label;
        if (start == &prefilled) {
          EXPECT_GT(fragments[0], 1000u) << label;
        } else if (c.test && c.func == raster::DepthFunc::Less) {
          EXPECT_EQ(fragments[0], std::uint64_t(visibleInFront)) << label;  // the pixels at 1
        }
        if (start == &prefilled && c.func != raster::DepthFunc::Always && c.test) {
          EXPECT_LT(fragments[0], std::uint64_t(kW * kH)) << label;
        }
        expectSameBytes(fbCovered, fbWalk, label);
       }
      }
    }
  }
}

}  // namespace
}  // namespace tessera::testing
