// The renderer's clears (raster/clear.cpp): a deferred clear (clearAtNextDraw)
// gives the bytes of an eager one, tiles drawn whole skip it, dirty boxes
// clear only what the frames before drew, and an empty draw or
// applyPendingClear applies a pending clear.
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "raster/draw.h"
#include "tests/raster/random_scene.h"
#include "tests/support/raster_harness.h"
#include "tests/support/test_shaders.h"

namespace tessera::testing {
namespace {

using raster::Framebuffer;
using raster::Renderer;

// Renderer::clearAtNextDraw: the first draw clears each tile (empty tiles in
// a pass of their own, drawn ones just before drawing them). Two draws after
// it must give the bytes of clear() followed by the same draws, whatever the
// threads, tile size and planes; the framebuffers start with other values so
// that a tile left uncleared, or cleared again by the second draw, shows.
TEST(DeferredClear, GivesTheBytesOfAnEagerClear) {
  const int w = 203, h = 149;  // partial tiles; rows not a multiple of 4 floats (streaming stores' ends)
  std::vector<AttrVertex<2>> vertices = randomScene(400, 5);
  for (AttrVertex<2>& v : vertices) {  // squeezed into the upper left: whole and partial empty tile rows
    v.posClip.x = 0.3f * v.posClip.x - 0.55f * v.posClip.w;
    v.posClip.y = 0.3f * v.posClip.y + 0.5f * v.posClip.w;
  }
  const std::span<const AttrVertex<2>> all(vertices), first = all.first(600), second = all.subspan(600);
  raster::RasterState state;
  state.cull = raster::CullMode::None;
  state.depth = {.test = true, .func = raster::DepthFunc::Less, .write = true};
  const glm::vec4 background(0.1f, 0.2f, 0.3f, 1.0f);
  const float clearDepth = 0.75f;
  for (raster::PrimitiveIdPlane ids : {raster::PrimitiveIdPlane::Yes, raster::PrimitiveIdPlane::No}) {
    for (int threads : {1, 2}) {
      for (int tile : {16, 64}) {
        const std::string label = "threads " + std::to_string(threads) + " tile " + std::to_string(tile) +
                                  (ids == raster::PrimitiveIdPlane::Yes ? " ids" : " no ids");
        Renderer renderer({.threads = threads, .tileSize = tile});
        Framebuffer eager(w, h, ids), deferred(w, h, ids);
        eager.clear(glm::vec4(7.0f), 0.25f);
        deferred.clear(glm::vec4(9.0f), 0.5f);
        renderer.clear(eager, background, clearDepth);
        renderer.clearAtNextDraw(deferred, background, clearDepth);
        EXPECT_THROW((void)deferred.colors(), std::logic_error) << label;
        for (Framebuffer* fb : {&eager, &deferred}) {
          drawList<2>(renderer, *fb, state, first, IdColourFS<2>{});
          drawList<2>(renderer, *fb, state, second, IdColourFS<2>{}, 600 / 3);
        }
        ASSERT_FALSE(deferred.pendingClear()) << label;
        EXPECT_EQ(std::memcmp(eager.colors().data(), deferred.colors().data(), sizeof(glm::vec4) * w * h), 0) << label;
        EXPECT_EQ(std::memcmp(eager.depths().data(), deferred.depths().data(), sizeof(float) * w * h), 0) << label;
        EXPECT_EQ(eager.primitiveIds(), deferred.primitiveIds()) << label;
        // Independently of the eager path: a pixel is the clear values or
        // was drawn (depth below the cleared 0.75 and a shaded ID colour),
        // and both kinds are plentiful.
        int cleared = 0;
        for (int y = 0; y < h; ++y) {
          for (int x = 0; x < w; ++x) {
            if (deferred.depth(x, y) == clearDepth) {
              ++cleared;
              EXPECT_EQ(deferred.color(x, y), background) << label << " at " << x << "," << y;
              if (ids == raster::PrimitiveIdPlane::Yes) {
                EXPECT_EQ(deferred.primitiveId(x, y), raster::kNoPrimitive);
              }
            } else {
              EXPECT_LT(deferred.depth(x, y), clearDepth) << label << " at " << x << "," << y;
              EXPECT_LT(deferred.color(x, y).r, 1.0f) << label << " at " << x << "," << y;  // not the stale 9
            }
          }
        }
        EXPECT_GT(cleared, w * h / 3) << label;
        EXPECT_LT(cleared, w * h * 9 / 10) << label;
      }
    }
  }
}

// A tile whose only triangle covers it and passes the depth test against the
// clear value for sure is not cleared (depth_bounds.h tileWrittenWhole): the
// draw writes its planes whole. The bytes must be those of an eager clear
// followed by the same draws, for both colour planes, threads, tile sizes
// and two widths (one whose last tile column is not a multiple of 16 wide:
// cleared and drawn as before). The planes start
// stale (colour 9, NaN depth: a tile left uncleared and not written whole,
// or whose stale depth was read, shows). The first draw is a quad over the
// whole viewport, tilted in depth from 0.25 (left) to 0.9 (right) against a
// clear depth of 0.75, so tiles on the left take the path and those on the
// right are cleared and drawn as before; the second draw is a triangle in
// front of part of it.
TEST(DeferredClear, TilesDrawnWholeSkipTheClearWithTheBytesOfAnEagerClear) {
  const auto corner = [](float x, float y, float zNdc, float a) {
    AttrVertex<2> v;
    v.posClip = glm::vec4(x, y, zNdc, 1.0f);
    v.attr = {a, 1.0f - a};
    return v;
  };
  const std::vector<AttrVertex<2>> quad = {corner(-1.1f, -1.1f, -0.5f, 0.0f), corner(1.1f, -1.1f, 0.8f, 1.0f),
                                           corner(1.1f, 1.1f, 0.8f, 0.5f),    corner(-1.1f, -1.1f, -0.5f, 0.0f),
                                           corner(1.1f, 1.1f, 0.8f, 0.5f),    corner(-1.1f, 1.1f, -0.5f, 0.25f)};
  const std::vector<AttrVertex<2>> front = {corner(-0.6f, -0.7f, -0.9f, 0.75f), corner(0.7f, -0.2f, -0.9f, 0.5f),
                                            corner(-0.2f, 0.8f, -0.9f, 1.0f)};
  raster::RasterState state;
  state.cull = raster::CullMode::None;
  state.depth = {.test = true, .func = raster::DepthFunc::Less, .write = true};
  const glm::vec4 background(0.1f, 0.2f, 0.3f, 1.0f);
  const float clearDepth = 0.75f;
  for (raster::ColorPlane plane : {raster::ColorPlane::Float, raster::ColorPlane::Unorm8}) {
    for (int w : {256, 203}) {
      for (int threads : {1, 2}) {
        for (int tile : {32, 64}) {
          const int h = 149;
          const std::string label = std::string(plane == raster::ColorPlane::Float ? "float" : "unorm8") +
                                    " width " + std::to_string(w) + " threads " + std::to_string(threads) +
                                    " tile " + std::to_string(tile);
          Renderer renderer({.threads = threads, .tileSize = tile});
          Framebuffer eager(w, h, raster::PrimitiveIdPlane::Yes, plane),
              deferred(w, h, raster::PrimitiveIdPlane::Yes, plane);
          for (Framebuffer* fb : {&eager, &deferred}) fb->clear(glm::vec4(9.0f), std::numeric_limits<float>::quiet_NaN());
          renderer.clear(eager, background, clearDepth);
          renderer.clearAtNextDraw(deferred, background, clearDepth);
          for (Framebuffer* fb : {&eager, &deferred}) {
            drawList<2>(renderer, *fb, state, std::span<const AttrVertex<2>>(quad), IdColourFS<2>{});
            drawList<2>(renderer, *fb, state, std::span<const AttrVertex<2>>(front), IdColourFS<2>{}, 2);
          }
          if (plane == raster::ColorPlane::Float) {
            EXPECT_EQ(std::memcmp(eager.colors().data(), deferred.colors().data(), sizeof(glm::vec4) * w * h), 0)
                << label;
          } else {
            EXPECT_EQ(eager.rgba8Pixels(), deferred.rgba8Pixels()) << label;
          }
          EXPECT_EQ(std::memcmp(eager.depths().data(), deferred.depths().data(), sizeof(float) * w * h), 0) << label;
          EXPECT_EQ(eager.primitiveIds(), deferred.primitiveIds()) << label;
          // Independently of the eager path: no stale or NaN depth is left,
          // the left half is drawn (the quad's IDs 0 and 1, or the front
          // triangle's 2), and the right edge, behind the clear depth, is
          // the clear values.
          for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
              const float d = deferred.depth(x, y);
              ASSERT_TRUE(d >= 0.0f && d <= clearDepth) << label << " at " << x << "," << y;
              if (x < w / 2) {
                ASSERT_LT(deferred.primitiveId(x, y), 3u) << label << " at " << x << "," << y;
                ASSERT_LT(d, clearDepth) << label << " at " << x << "," << y;
              }
              if (x == w - 1) {
                ASSERT_EQ(deferred.primitiveId(x, y), raster::kNoPrimitive) << label << " at " << x << "," << y;
              }
            }
          }
        }
      }
    }
  }
}

// A quad (two triangles) over the pixels [x0, x1) x [y0, y1) of a w x h
// framebuffer (row 0 at NDC y = +1), at NDC depth z.
std::vector<AttrVertex<2>> pixelQuad(int w, int h, int x0, int y0, int x1, int y1, float z, float a) {
  const auto corner = [&](int x, int y) {
    AttrVertex<2> v;
    v.posClip = glm::vec4(2.0f * float(x) / float(w) - 1.0f, 1.0f - 2.0f * float(y) / float(h), z, 1.0f);
    v.attr = {a, 1.0f - a};
    return v;
  };
  return {corner(x0, y0), corner(x1, y0), corner(x1, y1), corner(x0, y0), corner(x1, y1), corner(x0, y1)};
}

// Dirty boxes (Framebuffer::dirtyBoxesForClear): a deferred clear rewrites
// only what the frames since the last clear with the same values may have
// written. Frame by frame against a renderer that clears every pixel (same
// bytes, every plane), with the count of tiles left unwritten worked out by
// hand, and the pixels an object left behind checked against the clear
// values: an object that moves, a change of clear colour, writes outside
// the renderer, a renderer with another tile size, Renderer::clear, a
// many-batch draw.
template <class FS>
void expectDirtyBoxesClearWhatFramesDrew(raster::ColorPlane plane) {
  const int w = 64, h = 48;  // 16-pixel tiles: 4 x 3
  raster::RasterState state;
  state.cull = raster::CullMode::None;
  state.depth = {.test = true, .func = raster::DepthFunc::Less, .write = true};
  const glm::vec4 background0(0.1f, 0.2f, 0.3f, 1.0f), background1(0.7f, 0.6f, 0.5f, 1.0f);
  // A over pixels [20, 40) x [4, 12): tiles (1, 0) and (2, 0); B over
  // [4, 12) x [36, 44): tile (0, 2).
  const std::vector<AttrVertex<2>> quadA = pixelQuad(w, h, 20, 4, 40, 12, 0.1f, 0.25f);
  const std::vector<AttrVertex<2>> quadB = pixelQuad(w, h, 4, 36, 12, 44, 0.2f, 0.75f);
  const std::vector<AttrVertex<2>> many = randomScene(9000, 5);  // 3 chunks: 3 batches of 1 below
  Renderer tracked({.threads = 2, .tileSize = 16}), reference({.threads = 2, .tileSize = 16, .clearOnlyDirtyBoxes = false});
  Renderer otherGrid({.threads = 2, .tileSize = 32});
  Renderer batches({.threads = 2, .tileSize = 16, .chunksPerBatch = 1});
  Framebuffer fb(w, h, raster::PrimitiveIdPlane::Yes, plane), expected(w, h, raster::PrimitiveIdPlane::Yes, plane);
  const Framebuffer& view = fb;  // reads through const accessors (the others mark the boxes unknown)
  int frame = 0;
  const auto render = [&](Renderer& r, const glm::vec4& background, const std::vector<std::vector<AttrVertex<2>>>& draws) {
    r.resetStats();
    r.clearAtNextDraw(fb, background, 1.0f);
    reference.clearAtNextDraw(expected, background, 1.0f);
    std::uint32_t firstId = 0;
    for (const std::vector<AttrVertex<2>>& d : draws) {
      drawList<2>(r, fb, state, std::span<const AttrVertex<2>>(d), FS{}, firstId);
      drawList<2>(reference, expected, state, std::span<const AttrVertex<2>>(d), FS{}, firstId);
      firstId += std::uint32_t(d.size() / 3);
    }
    const std::string label = "frame " + std::to_string(frame++);
    if (plane == raster::ColorPlane::Float) {
      EXPECT_EQ(std::memcmp(view.colors().data(), expected.colors().data(), view.colors().size() * sizeof(glm::vec4)), 0) << label;
    } else {
      EXPECT_EQ(view.rgba8Pixels(), expected.rgba8Pixels()) << label;
    }
    EXPECT_EQ(std::memcmp(view.depths().data(), expected.depths().data(), view.depths().size() * sizeof(float)), 0) << label;
    EXPECT_EQ(view.primitiveIds(), expected.primitiveIds()) << label;
    return r.stats().tilesClean;
  };
  // What a pixel no draw of the frame covered must hold.
  const auto expectCleared = [&](int x, int y, const glm::vec4& background) {
    if (plane == raster::ColorPlane::Float) {
      EXPECT_EQ(view.color(x, y), background) << x << "," << y;
    } else {
      EXPECT_EQ(view.rgba8(x, y), raster::packUnorm8(background)) << x << "," << y;
    }
    EXPECT_EQ(view.depth(x, y), 1.0f) << x << "," << y;
    EXPECT_EQ(view.primitiveId(x, y), raster::kNoPrimitive) << x << "," << y;
  };

  EXPECT_EQ(render(tracked, background0, {quadA}), 0u);  // the first clear writes everything
  ASSERT_TRUE(view.primitiveId(30, 8) == 0 || view.primitiveId(30, 8) == 1);  // A where expected
  EXPECT_EQ(render(tracked, background0, {quadB}), 12u - 2u);  // only A's two tiles rewritten
  expectCleared(30, 8, background0);
  ASSERT_TRUE(view.primitiveId(8, 40) == 0 || view.primitiveId(8, 40) == 1);
  EXPECT_EQ(render(tracked, background0, {quadB}), 12u - 1u);
  EXPECT_EQ(render(tracked, background1, {quadB}), 0u);  // other clear values: everything
  EXPECT_EQ(render(tracked, background1, {quadB}), 12u - 1u);
  // One write outside the renderer (tile (3, 1)) per plane, the same into
  // the reference: the next clear writes everything, and the frame after it
  // only B's tile again.
  for (int kind = 0; kind < 3; ++kind) {
    if (kind == 0 && plane == raster::ColorPlane::Float) {
      fb.color(50, 30) = glm::vec4(1.0f);
      expected.color(50, 30) = glm::vec4(1.0f);
    } else if (kind == 0) {
      fb.rgba8(50, 30) = 0xFFFFFFFFu;
      expected.rgba8(50, 30) = 0xFFFFFFFFu;
    } else if (kind == 1) {
      fb.depth(50, 30) = 0.5f;
      expected.depth(50, 30) = 0.5f;
    } else {
      fb.primitiveId(50, 30) = 9;
      expected.primitiveId(50, 30) = 9;
    }
    EXPECT_EQ(render(tracked, background1, {quadB}), 0u) << kind;
    expectCleared(50, 30, background1);
    EXPECT_EQ(render(tracked, background1, {quadB}), 12u - 1u) << kind;
  }
  fb.clear(glm::vec4(0.9f), 0.5f);  // Framebuffer::clear is outside the renderer too
  expected.clear(glm::vec4(0.9f), 0.5f);
  EXPECT_EQ(render(tracked, background1, {quadB}), 0u);
  expectCleared(50, 30, background1);
  EXPECT_EQ(render(otherGrid, background1, {quadA}), 0u);  // another grid: everything
  EXPECT_EQ(render(tracked, background1, {quadB}), 0u);    // and back: everything
  expectCleared(30, 8, background1);
  // Renderer::clear takes the boxes too (B's tile only here), and after a
  // write outside the renderer every pixel; after it only what is drawn is dirty.
  tracked.resetStats();
  tracked.clear(fb, background1, 1.0f);
  reference.clear(expected, background1, 1.0f);
  EXPECT_EQ(tracked.stats().tilesClean, 12u - 1u);
  expectCleared(8, 40, background1);
  fb.depth(50, 30) = 0.5f;
  tracked.resetStats();
  tracked.clear(fb, background1, 1.0f);
  EXPECT_EQ(tracked.stats().tilesClean, 0u);
  expectCleared(50, 30, background1);
  drawList<2>(tracked, fb, state, std::span<const AttrVertex<2>>(quadA), FS{});
  drawList<2>(reference, expected, state, std::span<const AttrVertex<2>>(quadA), FS{});
  EXPECT_EQ(render(tracked, background1, {quadB}), 12u - 2u);
  expectCleared(30, 8, background1);
  // A draw in three batches (the later ones widen the boxes without a clear),
  // then a frame of A alone: every tile the random triangles reached is rewritten.
  render(batches, background1, {many, quadB});
  render(batches, background1, {quadA});
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (x >= 20 && x < 40 && y >= 4 && y < 12) continue;
      expectCleared(x, y, background1);
    }
  }
}

TEST(DirtyBoxes, FramesClearOnlyWhatTheFramesBeforeDrewWithTheBytesOfClearingEverything) {
  expectDirtyBoxesClearWhatFramesDrew<IdColourFS<2, false>>(raster::ColorPlane::Float);
  expectDirtyBoxesClearWhatFramesDrew<IdColourFS<2, true>>(raster::ColorPlane::Float);
  expectDirtyBoxesClearWhatFramesDrew<IdColourFS<2, false>>(raster::ColorPlane::Unorm8);
}

// A deferred clear with no draw to carry it: an empty draw applies it, so
// does applyPendingClear (and then nothing is pending); until then the bulk
// readers refuse to show the stale planes.
TEST(DeferredClear, EmptyDrawOrApplyPendingClearApplyIt) {
  const glm::vec4 background(0.5f, 0.25f, 0.125f, 1.0f);
  Renderer renderer({.threads = 2, .tileSize = 16});
  for (bool emptyDraw : {true, false}) {
    Framebuffer fb(37, 19);
    fb.clear(glm::vec4(3.0f), 0.5f);
    renderer.clearAtNextDraw(fb, background, 1.0f);
    EXPECT_THROW((void)fb.colors(), std::logic_error);
    EXPECT_THROW((void)fb.depths(), std::logic_error);
    EXPECT_THROW((void)fb.primitiveIds(), std::logic_error);
    if (emptyDraw) {
      drawList<2>(renderer, fb, coverageState(), std::span<const AttrVertex<2>>(), IdColourFS<2>{});
    } else {
      renderer.applyPendingClear(fb);
    }
    EXPECT_FALSE(fb.pendingClear());
    for (const glm::vec4& c : fb.colors()) ASSERT_EQ(c, background);
    for (float d : fb.depths()) ASSERT_EQ(d, 1.0f);
    for (std::uint32_t id : fb.primitiveIds()) ASSERT_EQ(id, raster::kNoPrimitive);
    renderer.applyPendingClear(fb);  // nothing pending: leaves the planes alone
    fb.color(3, 4) = glm::vec4(2.0f);
    renderer.applyPendingClear(fb);
    EXPECT_EQ(fb.color(3, 4), glm::vec4(2.0f));
  }
}

}  // namespace
}  // namespace tessera::testing
