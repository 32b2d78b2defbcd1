// The deferred order's pass 2 (raster/shade_pass.h): each visible pixel
// shaded once with the immediate order's colour, the write of a packet's
// lanes (fragment_store.h storePacket), and packets mixing several small
// triangles (mixed_packets.h) giving the bytes of packets per triangle.
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "raster/bin.h"
#include "raster/cover_pass.h"
#include "raster/draw.h"
#include "raster/fragment_store.h"
#include "raster/setup.h"
#include "raster/shade_pass.h"
#include "tests/raster/back_end_support.h"
#include "tests/support/raster_harness.h"
#include "tests/support/test_shaders.h"

namespace tessera::testing {
namespace {

using raster::Framebuffer;
using raster::Renderer;

// Default (deferred) order: each visible pixel is shaded exactly once, and
// with the colour the immediate order leaves there.
TEST(ShadingOrder, DefaultOrderShadesEachVisiblePixelOnce) {
  const int w = 72, h = 56;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> pos(-1.1f, 1.1f), z(-0.9f, 0.9f), attr(0.0f, 1.0f);
  std::vector<AttrVertex<2>> vertices;
  for (int i = 0; i < 3 * 300; ++i) vertices.push_back({{pos(rng), pos(rng), z(rng), 1.0f}, {attr(rng), attr(rng)}});
  raster::RasterState state;
  state.cull = raster::CullMode::None;
  for (bool depthTest : {true, false}) {
    state.depth.test = depthTest;
    Renderer renderer({.threads = 2, .tileSize = 16});
    Framebuffer deferred(w, h), immediate(w, h);
    PixelCounts visibleCounts(w, h), allCounts(w, h);
    drawList<2>(renderer, deferred, state, vertices, visibleCounts.shader<2, false>());
    const std::uint64_t shadedDeferred = renderer.stats().fragmentsShaded;
    renderer.resetStats();
    drawList<2>(renderer, immediate, state, vertices, allCounts.shader<2, true>());
    std::uint64_t visible = 0, overdraw = 0;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const bool covered = deferred.primitiveId(x, y) != raster::kNoPrimitive;
        visible += covered ? 1 : 0;
        overdraw += allCounts.at(x, y) > 1 ? 1 : 0;
        EXPECT_EQ(visibleCounts.at(x, y), covered ? 1u : 0u) << x << "," << y;
      }
    }
    EXPECT_EQ(visibleCounts.outOfBounds(), 0u);
    EXPECT_EQ(shadedDeferred, visible);
    EXPECT_GE(renderer.stats().fragmentsShaded, visible);
    EXPECT_GT(overdraw, 100u) << "the scene must overlap for this test to mean anything";
    EXPECT_EQ(deferred.primitiveIds(), immediate.primitiveIds());
    EXPECT_EQ(std::memcmp(deferred.colors().data(), immediate.colors().data(), deferred.colors().size() * sizeof(glm::vec4)), 0);
  }
}

// storePacket writes each lane at its own pixel, also when 8 lanes of one
// row span 8 columns out of order (a packet of several triangles' pixels can
// hold a row so), which must not be taken for a contiguous run; and each
// lane's primitive ID where per-lane IDs are given.
TEST(DeferredShading, StorePacketWritesEveryLaneAtItsOwnPixel) {
  const int x[16] = {10, 11, 13, 14, 15, 16, 12, 17, 20, 21, 22, 23, 24, 25, 26, 27};
  for (raster::ColorPlane plane : {raster::ColorPlane::Float, raster::ColorPlane::Unorm8}) {
    Framebuffer fb(32, 4, raster::PrimitiveIdPlane::Yes, plane);
    fb.clear(glm::vec4(0.0f));
    raster::BasicFragmentContext<16> ctx;
    ctx.primitiveId = 0;
    ctx.frontFacing = true;
    ctx.mask = raster::kAllLanesOf<16>;
    raster::BasicFloatLanes<16> rgba[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    std::uint32_t ids[16];
    for (int l = 0; l < 16; ++l) {
      ctx.x[l] = x[l];
      ctx.y[l] = 2;
      rgba[0][l] = float(l + 1) / 255.0f;  // exact in both planes after quantization
      ids[l] = 100u + std::uint32_t(l);
    }
    raster::storePacket<16>(rgba, 0, ctx, fb, true, ids);
    for (int l = 0; l < 16; ++l) {
      const float red = plane == raster::ColorPlane::Float ? fb.color(x[l], 2).r : float(fb.rgba8(x[l], 2) & 0xFFu) / 255.0f;
      EXPECT_EQ(red, float(l + 1) / 255.0f) << "lane " << l;
      EXPECT_EQ(fb.primitiveId(x[l], 2), 100u + std::uint32_t(l)) << "lane " << l;
    }
  }
}

// Packets that mix the visible pixels of several small triangles (mixed_packets.h
// MixedPacketQueue) give the colour, depth and primitive-ID bytes of packets
// per triangle, for 8- and 16-lane packets and both colour planes, on a tile
// grid of many small triangles of both facings that hide parts of each other
// (so a triangle's visible pixels of a row can come in several pieces) and
// a few large ones (which keep packets of their own).
TEST(DeferredShading, MixedPacketsGiveTheBytesOfPacketsPerTriangle) {
  constexpr int kW = 203, kH = 121, kTile = 32;
  const raster::Viewport viewport{kW, kH};
  const raster::TileGrid grid(kW, kH, kTile);
  raster::SetupChunk chunk;
  chunk.reset(2);
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f), size(0.01f, 0.06f);
  for (std::uint32_t i = 0; i < 6000; ++i) {
    const float cx = unit(rng), cy = unit(rng), s = i % 1000 == 0 ? 1.2f : size(rng);
    addScatteredTriangle(rng, cx, cy, s, viewport, i, chunk);
  }
  raster::binChunk(grid, chunk);
  const FacingCounts facings = countFacings(chunk);
  ASSERT_GT(facings.front, 100);
  ASSERT_GT(facings.back, 100);

  raster::DepthState depth;
  depth.test = true;
  depth.func = raster::DepthFunc::Less;
  depth.write = true;
  for (raster::ColorPlane plane : {raster::ColorPlane::Float, raster::ColorPlane::Unorm8}) {
    for (int lanes : {raster::kLanes, raster::kWideLanes}) {
      std::uint64_t packets[2] = {0, 0}, fragments[2] = {0, 0};
      const AttrFacingFS<true> mixed{&packets[1]};
      const AttrFacingFS<false> separate{&packets[0]};
      Framebuffer fbMixed(kW, kH, raster::PrimitiveIdPlane::Yes, plane),
          fbSeparate(kW, kH, raster::PrimitiveIdPlane::Yes, plane);
      for (Framebuffer* fb : {&fbMixed, &fbSeparate}) fb->clear(glm::vec4(0.0f));
      raster::TileScratch scratch;
      for (std::size_t tile = 0; tile < grid.tileCount(); ++tile) {
        const raster::TileJob job{grid.tileRect(tile), tile, {&chunk, 1}, depth, true};
        raster::coverDeferredBody(job, fbSeparate, scratch);
        fragments[0] += lanes == raster::kLanes ? raster::shadeDeferredBody<AttrFacingFS<false>, raster::kLanes>(job, scratch, separate, fbSeparate)
                                                : raster::shadeDeferredBody<AttrFacingFS<false>, raster::kWideLanes>(job, scratch, separate, fbSeparate);
        raster::coverDeferredBody(job, fbMixed, scratch);
        fragments[1] += lanes == raster::kLanes ? raster::shadeDeferredBody<AttrFacingFS<true>, raster::kLanes>(job, scratch, mixed, fbMixed)
                                                : raster::shadeDeferredBody<AttrFacingFS<true>, raster::kWideLanes>(job, scratch, mixed, fbMixed);
      }
      const std::string label = std::string(plane == raster::ColorPlane::Float ? "float" : "unorm8") + ", " +
                                std::to_string(lanes) + " lanes";
      EXPECT_EQ(fragments[1], fragments[0]) << label;
      EXPECT_GT(fragments[0], 5000u) << label;
      // Fewer packets: the mixing took place.
      EXPECT_LT(packets[1] * 10, packets[0] * 9) << label << ": " << packets[1] << " vs " << packets[0];
      expectSameBytes(fbMixed, fbSeparate, label);
    }
  }
}

}  // namespace
}  // namespace tessera::testing
