// Renderer as a whole: bit-identical output for any thread count, tile size
// and batch size, tile depth bounds, corner varyings, primitive IDs and
// counters, and the renderer's options. The clears, the framebuffer, index
// validation and the shader API have files of their own.
#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <utility>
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

// Renders the scene with every thread count and tile size; returns the
// common output (after asserting that all runs agree byte for byte).
template <class FS>
Framebuffer expectIdenticalRenders(const std::vector<AttrVertex<2>>& vertices, int w, int h) {
  Framebuffer result(w, h);
  raster::RasterState state;
  state.cull = raster::CullMode::None;
  state.depth = {.test = true, .func = raster::DepthFunc::Less, .write = true};

  std::vector<glm::vec4> colour0;
  std::vector<float> depth0;
  std::vector<std::uint32_t> ids0;
  raster::FrameStats stats0;
  for (int threads : {1, 2, 7}) {
    for (int tile : {16, 64, 256}) {
      Renderer renderer({.threads = threads, .tileSize = tile});
      Framebuffer fb(w, h);
      fb.clear(glm::vec4(0.1f, 0.2f, 0.3f, 1.0f));
      drawList<2>(renderer, fb, state, vertices, FS{});
      if (colour0.empty()) {
        colour0 = fb.colors();
        depth0 = fb.depths();
        ids0 = fb.primitiveIds();
        stats0 = renderer.stats();
        continue;
      }
      const std::string label = "threads " + std::to_string(threads) + " tile " + std::to_string(tile);
      EXPECT_EQ(std::memcmp(fb.colors().data(), colour0.data(), colour0.size() * sizeof(glm::vec4)), 0) << label;
      EXPECT_EQ(std::memcmp(fb.depths().data(), depth0.data(), depth0.size() * sizeof(float)), 0) << label;
      EXPECT_EQ(fb.primitiveIds(), ids0) << label;
      EXPECT_EQ(renderer.stats().trianglesRasterized, stats0.trianglesRasterized) << label;
      EXPECT_EQ(renderer.stats().fragmentsShaded, stats0.fragmentsShaded) << label;
      if (threads == 7 && tile == 256) result = fb;
    }
  }
  return result;
}

TEST(Determinism, BitIdenticalAcrossThreadsAndTileSizes) {
  const int w = 203, h = 149;  // not multiples of any tile size
  const std::vector<AttrVertex<2>> vertices = randomScene(5000, 99);  // > kTrianglesPerChunk
  // Both shading orders; and the order itself is not observable in the output.
  const Framebuffer deferred = expectIdenticalRenders<IdColourFS<2, false>>(vertices, w, h);
  const Framebuffer immediate = expectIdenticalRenders<IdColourFS<2, true>>(vertices, w, h);
  EXPECT_EQ(std::memcmp(deferred.colors().data(), immediate.colors().data(), deferred.colors().size() * sizeof(glm::vec4)), 0);
  EXPECT_EQ(std::memcmp(deferred.depths().data(), immediate.depths().data(), deferred.depths().size() * sizeof(float)), 0);
  EXPECT_EQ(deferred.primitiveIds(), immediate.primitiveIds());
  // The scene is non-trivial: many visible triangles, overdraw rejected by depth.
  std::vector<bool> seen(5000, false);
  int distinct = 0;
  for (std::uint32_t id : deferred.primitiveIds()) {
    if (id != raster::kNoPrimitive && !seen[id]) {
      seen[id] = true;
      ++distinct;
    }
  }
  EXPECT_GT(distinct, 1000);
}

// A quad over the whole screen and beyond (two triangles) whose NDC depth
// runs from zLeft at x = -1.1 to zRight at x = 1.1, over x in [xFrom, xTo].
std::vector<AttrVertex<2>> layerQuad(float zLeft, float zRight, float a, float xFrom = -1.1f, float xTo = 1.1f) {
  const auto corner = [&](float x, float y) {
    AttrVertex<2> v;
    const float z = zLeft + (zRight - zLeft) * (x + 1.1f) / 2.2f;
    v.posClip = glm::vec4(x, y, z, 1.0f);
    v.attr = {a, 1.0f - a};
    return v;
  };
  return {corner(xFrom, -1.1f), corner(xTo, -1.1f), corner(xTo, 1.1f),
          corner(xFrom, -1.1f), corner(xTo, 1.1f),   corner(xFrom, 1.1f)};
}

// Tile depth bounds (Framebuffer::tileDepthBounds, Renderer::rasterizeChunks):
// a draw's tiles whose triangles all lie behind the tile's bound are left
// out. Layers front to back, with a tilted layer and random triangles among
// them, must give the bytes of drawing every tile, on both shading orders,
// any threads and tile size, and the layers behind must have been left out
// in every tile (an independent count: three constant layers behind the
// first, every tile each).
template <class FS>
void expectLayersBehindLeftOut() {
  const int w = 203, h = 149;
  raster::RasterState state;
  state.cull = raster::CullMode::None;
  state.depth = {.test = true, .func = raster::DepthFunc::Less, .write = true};
  // The second draw lies in the first one's plane but is cut into other
  // triangles: its computed depths may round an ulp below the first's, so
  // only the bound's margin keeps it from being left out under Less.
  std::vector<AttrVertex<2>> samePlane(3);
  const float tx[3] = {-1.1f, -1.1f, 1.5f}, ty[3] = {-5.5f, 5.5f, 0.0f};
  for (int k = 0; k < 3; ++k) {
    samePlane[k].posClip = glm::vec4(tx[k], ty[k], -0.6f, 1.0f);
    samePlane[k].attr = {0.7f, 0.3f};
  }
  const std::vector<std::vector<AttrVertex<2>>> draws = {
      layerQuad(-0.6f, -0.6f, 0.1f), samePlane,           layerQuad(-0.2f, -0.2f, 0.2f), layerQuad(-0.9f, 0.9f, 0.3f),
      layerQuad(0.2f, 0.2f, 0.4f),   randomScene(300, 17), layerQuad(0.6f, 0.6f, 0.5f)};
  for (raster::DepthFunc func : {raster::DepthFunc::Less, raster::DepthFunc::LEqual}) {
    state.depth.func = func;
    for (int threads : {1, 2}) {
      for (int tile : {16, 64}) {
        const std::string label = std::string(func == raster::DepthFunc::Less ? "less" : "lequal") + " threads " +
                                  std::to_string(threads) + " tile " + std::to_string(tile);
        Renderer withBounds({.threads = threads, .tileSize = tile});
        Renderer without({.threads = threads, .tileSize = tile, .tileDepthBounds = false});
        Framebuffer a(w, h), b(w, h);
        withBounds.clear(a, glm::vec4(0.1f, 0.2f, 0.3f, 1.0f));
        without.clearAtNextDraw(b, glm::vec4(0.1f, 0.2f, 0.3f, 1.0f));
        std::uint32_t firstId = 0;
        for (const std::vector<AttrVertex<2>>& draw : draws) {
          drawList<2>(withBounds, a, state, std::span<const AttrVertex<2>>(draw), FS{}, firstId);
          drawList<2>(without, b, state, std::span<const AttrVertex<2>>(draw), FS{}, firstId);
          firstId += std::uint32_t(draw.size() / 3);
        }
        EXPECT_EQ(std::memcmp(a.colors().data(), b.colors().data(), a.colors().size() * sizeof(glm::vec4)), 0) << label;
        EXPECT_EQ(std::memcmp(a.depths().data(), b.depths().data(), a.depths().size() * sizeof(float)), 0) << label;
        EXPECT_EQ(a.primitiveIds(), b.primitiveIds()) << label;
        EXPECT_EQ(withBounds.stats().fragmentsShaded, without.stats().fragmentsShaded) << label;
        const std::uint64_t tiles = std::uint64_t((w + tile - 1) / tile) * std::uint64_t((h + tile - 1) / tile);
        EXPECT_EQ(withBounds.stats().tilesBehind, 3 * tiles) << label;
        EXPECT_EQ(without.stats().tilesBehind, 0u) << label;
        // The front layer (window depth 0.2) or what the tilted one and the
        // random triangles drew in front of it, everywhere.
        for (float d : a.depths()) ASSERT_LE(d, 0.2f * (1.0f + 0x1p-20f)) << label;  // the interpolation's margin
      }
    }
  }
}

TEST(TileDepthBounds, LayersBehindAreLeftOutWithTheBytesOfDrawingEveryTile) {
  expectLayersBehindLeftOut<IdColourFS<2, false>>();
  expectLayersBehindLeftOut<IdColourFS<2, true>>();
}

// A bound must never outlive the depths it bounds: a depth written through
// Framebuffer::depth(x, y), a Framebuffer::clear, or a renderer with another
// tile size (another grid) must not leave a tile out on a stale bound.
TEST(TileDepthBounds, WritesOutsideTheRendererAndOtherGridsMakeThemUnknown) {
  raster::RasterState state;
  state.cull = raster::CullMode::None;
  state.depth = {.test = true, .func = raster::DepthFunc::Less, .write = true};
  const glm::vec4 background(0.1f, 0.2f, 0.3f, 1.0f);
  const std::vector<AttrVertex<2>> nearLayer = layerQuad(-0.6f, -0.6f, 0.1f), farLayer = layerQuad(0.6f, 0.6f, 0.5f);
  const auto draw = [&](Renderer& r, Framebuffer& fb, const std::vector<AttrVertex<2>>& v, std::uint32_t firstId) {
    drawList<2>(r, fb, state, std::span<const AttrVertex<2>>(v), IdColourFS<2>{}, firstId);
  };
  {
    const int w = 64, h = 48, tiles = 4 * 3;
    Renderer renderer({.threads = 2, .tileSize = 16});
    Framebuffer fb(w, h);
    renderer.clear(fb, background, 1.0f);
    draw(renderer, fb, nearLayer, 0);
    draw(renderer, fb, farLayer, 2);  // behind everywhere: left out, bounds known
    ASSERT_EQ(renderer.stats().tilesBehind, std::uint64_t(tiles));
    fb.depth(5, 7) = 1.0f;  // the far layer is in front here now
    draw(renderer, fb, farLayer, 4);
    EXPECT_TRUE(fb.primitiveId(5, 7) == 4 || fb.primitiveId(5, 7) == 5) << fb.primitiveId(5, 7);
    EXPECT_EQ(fb.primitiveId(6, 7), fb.primitiveId(0, 0));  // still the near layer
    EXPECT_EQ(renderer.stats().tilesBehind, std::uint64_t(2 * tiles - 1));
    fb.clear(background, 1.0f);  // not the renderer's clear: bounds unknown
    draw(renderer, fb, farLayer, 6);
    for (std::uint32_t id : fb.primitiveIds()) ASSERT_TRUE(id == 6 || id == 7) << id;
  }
  {
    // 96 x 8 pixels: tiles of 48 and of 56 both make a 2 x 1 grid, with
    // the boundary at x = 48 and at x = 56.
    const int w = 96, h = 8;
    Renderer tiles48({.threads = 1, .tileSize = 48}), tiles56({.threads = 1, .tileSize = 56});
    Framebuffer fb(w, h);
    tiles48.clear(fb, background, 1.0f);
    draw(tiles48, fb, layerQuad(-0.6f, -0.6f, 0.1f, -1.1f, 0.0f), 0);  // x < 48: window depth 0.2
    draw(tiles48, fb, farLayer, 2);                                       // x >= 48 only: 0.8
    // Farther still (0.85; at the far layer's own depth the bound's margin
    // could not tell): left out in both tiles, on bounds 0.2 (x < 48) and
    // 0.8 (x >= 48).
    draw(tiles48, fb, layerQuad(0.7f, 0.7f, 0.5f), 4);
    ASSERT_EQ(tiles48.stats().tilesBehind, 1u + 2u);
    // A middle layer (0.5): behind the near one at x < 48, in front of the
    // far one at x >= 48. The 56-pixel grid's tile 0 holds x 48..55 too:
    // the other grid's bound of its tile 0 (0.2) would leave them out.
    draw(tiles56, fb, layerQuad(0.0f, 0.0f, 0.3f), 6);
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const std::uint32_t id = fb.primitiveId(x, y);
        if (x < 48) {
          ASSERT_TRUE(id == 0 || id == 1) << x << "," << y << ": " << id;
        } else {
          ASSERT_TRUE(id == 6 || id == 7) << x << "," << y << ": " << id;
        }
      }
    }
  }
  {
    // A bound the kernel learned while drawing a tile its only triangle
    // covers (shadeCoveredTile) must count the depths the draw kept where
    // it failed. One 64 x 16 tile; window depths by pixel column px:
    // A, a quad over px >= 48 at 0.572; then B, one triangle over the whole
    // tile at 0.1 + 0.00984 px (NDC x = px / 32 - 1), 0.5674 at the centre
    // of px 47 and 0.5772 at px 48, so it is drawn at px < 48 and kept out
    // (whole 16-pixel packets) at px >= 48, where the largest depth, A's
    // 0.572, stays. C at 0.5697, over px >= 48, is in front of it there.
    const auto ndc = [](float window) { return 2.0f * window - 1.0f; };
    const auto zOfX = [&](float x) { return ndc(0.1f + 0.00984f * 32.0f * (x + 1.0f)); };
    std::vector<AttrVertex<2>> b(3);
    const float bx[3] = {-1.1f, -1.1f, 1.5f}, by[3] = {-5.5f, 5.5f, 0.0f};
    for (int k = 0; k < 3; ++k) b[k].posClip = glm::vec4(bx[k], by[k], zOfX(bx[k]), 1.0f);
    Renderer renderer({.threads = 1, .tileSize = 64});
    Framebuffer fb(64, 16);
    renderer.clear(fb, background, 1.0f);
    draw(renderer, fb, layerQuad(ndc(0.572f), ndc(0.572f), 0.1f, 0.5f, 1.1f), 0);
    draw(renderer, fb, b, 2);
    ASSERT_EQ(fb.primitiveId(47, 8), 2u);
    ASSERT_NE(fb.primitiveId(48, 8), 2u);
    draw(renderer, fb, layerQuad(ndc(0.5697f), ndc(0.5697f), 0.3f, 0.5f, 1.1f), 3);
    for (int y = 0; y < 16; ++y) {
      for (int x = 48; x < 64; ++x) {
        ASSERT_TRUE(fb.primitiveId(x, y) == 3 || fb.primitiveId(x, y) == 4) << x << "," << y;
      }
    }
  }

}

// Renderer::drawWithCornerVaryings (the flat path's draw: shared positions,
// varyings per corner) gives the bytes of draw() over unshared vertices that
// carry the same values, including triangles the clipper cuts (corners
// assembled from the shared position and the corner's own varyings) and
// vertices shared by triangles with different values at them. So does its
// on-demand form (a TriangleFill) from corners that start as NaN, so that a
// triangle setup reads without its fill having written it changes the
// image; with back faces culled it is not asked for them, and no triangle is
// asked for twice.
TEST(CornerVaryings, GiveTheBytesOfUnsharedVerticesWithTheSameValues) {
  const int w = 203, h = 149;
  const std::vector<AttrVertex<2>> scene = randomScene(400, 23);  // some cross the near plane or the screen edge
  std::vector<AttrVertex<0>> shared;
  for (const AttrVertex<2>& v : scene) shared.push_back({v.posClip, {}});
  std::vector<std::uint32_t> indices;
  for (std::uint32_t t = 0; t < 400; ++t) indices.insert(indices.end(), {3 * t, 3 * t + 1, 3 * t + 2});
  for (std::uint32_t t = 0; t + 1 < 400; t += 2) indices.insert(indices.end(), {3 * t, 3 * t + 2, 3 * t + 3});
  const std::size_t triangles = indices.size() / 3;
  std::mt19937 rng(29);
  std::uniform_real_distribution<float> attr(0.0f, 1.0f);
  std::vector<float> corners;
  std::vector<AttrVertex<2>> expanded;
  for (std::uint32_t index : indices) {
    const float a = attr(rng), b = attr(rng);
    corners.insert(corners.end(), {a, b});
    expanded.push_back({shared[index].posClip, {a, b}});
  }
  const raster::ValidatedIndices checked(indices, shared.size());
  for (raster::CullMode cull : {raster::CullMode::None, raster::CullMode::Back}) {
    raster::RasterState state;
    state.cull = cull;
    state.depth = {.test = true, .func = raster::DepthFunc::Less, .write = true};
    for (int threads : {1, 2}) {
      SCOPED_TRACE(std::string(cull == raster::CullMode::None ? "no culling, " : "back faces culled, ") +
                   std::to_string(threads) + " thread(s)");
      Renderer renderer({.threads = threads, .tileSize = 32});
      Framebuffer byCorner(w, h), byVertex(w, h), onDemand(w, h);
      for (Framebuffer* fb : {&byCorner, &byVertex, &onDemand}) renderer.clear(*fb, glm::vec4(0.0f));
      renderer.resetStats();
      renderer.drawWithCornerVaryings(byCorner, state, std::span<const AttrVertex<0>>(shared), checked, corners,
                                      PassThroughVS<0>{}, IdColourFS<2>{}, 7);
      const raster::FrameStats cornerStats = renderer.stats();
      renderer.resetStats();
      drawList<2>(renderer, byVertex, state, expanded, IdColourFS<2>{}, 7);
      EXPECT_EQ(std::memcmp(byCorner.colors().data(), byVertex.colors().data(), sizeof(glm::vec4) * w * h), 0);
      EXPECT_EQ(std::memcmp(byCorner.depths().data(), byVertex.depths().data(), sizeof(float) * w * h), 0);
      EXPECT_EQ(byCorner.primitiveIds(), byVertex.primitiveIds());
      EXPECT_EQ(cornerStats.trianglesRasterized, renderer.stats().trianglesRasterized);
      // The clipper ran: clipping made more triangles than went in, or dropped some.
      EXPECT_NE(cornerStats.trianglesRasterized, cornerStats.trianglesIn);
      EXPECT_GT(cornerStats.fragmentsShaded, std::uint64_t(w * h / (cull == raster::CullMode::None ? 4 : 8)));

      std::vector<float> filled(corners.size(), std::numeric_limits<float>::quiet_NaN());
      std::vector<std::uint8_t> timesAsked(triangles, 0);  // disjoint per call: no two calls share a triangle
      std::atomic<bool> ascending = true;
      const Renderer::TriangleFill fill = [&](std::span<const std::uint32_t> listed) {
        for (std::size_t i = 0; i < listed.size(); ++i) {
          if (i > 0 && listed[i] <= listed[i - 1]) ascending = false;
          ++timesAsked[listed[i]];
          const std::ptrdiff_t first = 6 * std::ptrdiff_t(listed[i]);  // 3 corners of 2 floats
          std::copy_n(corners.begin() + first, 6, filled.begin() + first);
        }
      };
      renderer.drawWithCornerVaryings(onDemand, state, std::span<const AttrVertex<0>>(shared), checked, filled, fill,
                                      PassThroughVS<0>{}, IdColourFS<2>{}, 7);
      EXPECT_EQ(std::memcmp(onDemand.colors().data(), byCorner.colors().data(), sizeof(glm::vec4) * w * h), 0);
      EXPECT_EQ(std::memcmp(onDemand.depths().data(), byCorner.depths().data(), sizeof(float) * w * h), 0);
      EXPECT_EQ(onDemand.primitiveIds(), byCorner.primitiveIds());
      EXPECT_TRUE(ascending);
      std::size_t asked = 0;
      for (std::uint8_t n : timesAsked) {
        EXPECT_LE(n, 1);
        asked += n;
      }
      if (cull == raster::CullMode::Back) {
        // About half are back faces; some of the rest are clipped away or off screen.
        EXPECT_GT(asked, triangles / 4);
        EXPECT_LT(asked, triangles * 3 / 4);
      }
    }
  }
  Renderer renderer({.threads = 1});
  Framebuffer fb(8, 8);
  corners.pop_back();
  EXPECT_THROW(renderer.drawWithCornerVaryings(fb, raster::RasterState{}, std::span<const AttrVertex<0>>(shared),
                                               checked, corners, PassThroughVS<0>{}, IdColourFS<2>{}),
               std::invalid_argument);
}

// A fragment shader that colours a triangle from a per-triangle table read
// by primitive ID (as the flat-constant path's face colours).
struct TableColourFS {
  template <class F>
  using Varyings = typename AttrVaryingsOf<0>::template Type<F>;
  const float* table = nullptr;
  std::uint32_t firstPrimitiveId = 0;
  raster::LaneVec4<raster::FloatLanes> shadeFragments(const Varyings<raster::FloatLanes>&,
                                                      const raster::FragmentContext& ctx) const {
    const float value = table[ctx.primitiveId - firstPrimitiveId];
    return {raster::FloatLanes(value), raster::FloatLanes(0.5f), raster::FloatLanes(0.0f), raster::FloatLanes(1.0f)};
  }
};

// draw() with a fill: the bytes of the draw whose table is filled up front,
// from a table that holds NaN except where the fill wrote.
TEST(TriangleFill, FillsWhatTheFragmentShaderReadsBeforeItIsRead) {
  const int w = 203, h = 149;
  const std::vector<AttrVertex<2>> scene = randomScene(400, 37);
  std::vector<AttrVertex<0>> shared;
  for (const AttrVertex<2>& v : scene) shared.push_back({v.posClip, {}});
  std::vector<std::uint32_t> indices(scene.size());
  for (std::uint32_t i = 0; i < indices.size(); ++i) indices[i] = i;
  const std::size_t triangles = indices.size() / 3;
  std::vector<float> eager(triangles);
  for (std::size_t t = 0; t < triangles; ++t) eager[t] = float(t + 1) / float(triangles);
  raster::RasterState state;
  state.cull = raster::CullMode::Back;
  const raster::ValidatedIndices checked(indices, shared.size());
  for (int threads : {1, 2}) {
    Renderer renderer({.threads = threads, .tileSize = 32});
    Framebuffer eagerFb(w, h), onDemandFb(w, h);
    for (Framebuffer* fb : {&eagerFb, &onDemandFb}) renderer.clear(*fb, glm::vec4(0.0f));
    renderer.draw(eagerFb, state, std::span<const AttrVertex<0>>(shared), checked, PassThroughVS<0>{},
                  TableColourFS{eager.data(), 5}, 5);
    std::vector<float> table(triangles, std::numeric_limits<float>::quiet_NaN());
    std::atomic<std::size_t> asked = 0;
    const Renderer::TriangleFill fill = [&](std::span<const std::uint32_t> listed) {
      for (std::uint32_t t : listed) table[t] = eager[t];
      asked += listed.size();
    };
    renderer.draw(onDemandFb, state, std::span<const AttrVertex<0>>(shared), checked, fill, PassThroughVS<0>{},
                  TableColourFS{table.data(), 5}, 5);
    EXPECT_EQ(std::memcmp(onDemandFb.colors().data(), eagerFb.colors().data(), sizeof(glm::vec4) * w * h), 0);
    EXPECT_EQ(onDemandFb.primitiveIds(), eagerFb.primitiveIds());
    EXPECT_LT(asked.load(), triangles * 3 / 4);  // the back faces were not asked for
    EXPECT_GT(asked.load(), triangles / 4);
  }
}

// An indexed mesh of randomScene's triangles in which consecutive triangles
// share a vertex (triangle t > 0 uses t - 1's last vertex instead of its
// own first), so the index ranges of consecutive chunks overlap by one
// vertex, as a real mesh's do; `shuffled` permutes the vertex array, so
// every chunk's range spans nearly all vertices.
struct IndexedScene {
  std::vector<AttrVertex<2>> vertices;
  std::vector<std::uint32_t> indices;
};
IndexedScene indexedScene(std::size_t triangles, unsigned seed, bool shuffled) {
  IndexedScene scene;
  scene.vertices = randomScene(triangles, seed);
  for (std::uint32_t t = 0; t < triangles; ++t) {
    scene.indices.insert(scene.indices.end(), {t > 0 ? 3 * t - 1 : 0, 3 * t + 1, 3 * t + 2});
  }
  if (shuffled) {
    std::vector<std::uint32_t> where(scene.vertices.size());
    for (std::uint32_t i = 0; i < where.size(); ++i) where[i] = i;
    std::shuffle(where.begin(), where.end(), std::mt19937(seed + 1));
    std::vector<AttrVertex<2>> permuted(scene.vertices.size());
    for (std::size_t i = 0; i < where.size(); ++i) permuted[where[i]] = scene.vertices[i];
    scene.vertices = permuted;
    for (std::uint32_t& index : scene.indices) index = where[index];
  }
  return scene;
}

// A draw in batches of chunks (RenderOptions::chunksPerBatch) gives the bytes
// of one batch: the same colour, depth, IDs and rasterized triangles for any
// batch size, both shading orders and a deferred clear; the vertex stage runs
// per chunk over its vertex range when the ranges are compact, and once over
// all vertices when they are not (shuffled vertices).
TEST(Batches, GiveTheBytesOfOneBatchForAnyBatchSize) {
  const int w = 203, h = 149;
  const std::size_t triangles = 5 * raster::kTrianglesPerChunk + 700;  // 6 chunks, the last partial
  raster::RasterState state;
  state.cull = raster::CullMode::None;
  state.depth = {.test = true, .func = raster::DepthFunc::LEqual, .write = true};
  for (bool shuffled : {false, true}) {
    const IndexedScene scene = indexedScene(triangles, shuffled ? 41 : 43, shuffled);
    const raster::ValidatedIndices checked(scene.indices, scene.vertices.size());
    auto render = [&](int chunksPerBatch, int threads, bool immediate, raster::FrameStats& stats) {
      Renderer renderer({.threads = threads, .tileSize = 32, .chunksPerBatch = chunksPerBatch});
      Framebuffer fb(w, h);
      fb.clear(glm::vec4(0.7f), 0.25f);  // overwritten by the deferred clear
      renderer.clearAtNextDraw(fb, glm::vec4(0.1f, 0.2f, 0.3f, 1.0f));
      const std::span<const AttrVertex<2>> vertices(scene.vertices);
      if (immediate) {
        renderer.draw(fb, state, vertices, checked, PassThroughVS<2>{}, IdColourFS<2, true>{}, 5);
      } else {
        renderer.draw(fb, state, vertices, checked, PassThroughVS<2>{}, IdColourFS<2, false>{}, 5);
      }
      stats = renderer.stats();
      return fb;
    };
    for (bool immediate : {false, true}) {
      raster::FrameStats oneStats;
      const Framebuffer one = render(raster::kMaxChunksPerBatch, 1, immediate, oneStats);
      std::size_t covered = 0;
      for (std::uint32_t id : one.primitiveIds()) covered += id != raster::kNoPrimitive;
      EXPECT_GT(covered, std::size_t(w * h / 2));
      for (int chunksPerBatch : {1, 2, 4}) {
        for (int threads : {1, 2}) {
          raster::FrameStats stats;
          const Framebuffer fb = render(chunksPerBatch, threads, immediate, stats);
          const std::string label = std::string(shuffled ? "shuffled" : "in order") + (immediate ? " immediate" : " deferred") +
                                    ", chunks per batch " + std::to_string(chunksPerBatch) + ", threads " +
                                    std::to_string(threads);
          EXPECT_EQ(std::memcmp(fb.colors().data(), one.colors().data(), sizeof(glm::vec4) * w * h), 0) << label;
          EXPECT_EQ(std::memcmp(fb.depths().data(), one.depths().data(), sizeof(float) * w * h), 0) << label;
          EXPECT_EQ(fb.primitiveIds(), one.primitiveIds()) << label;
          EXPECT_EQ(stats.trianglesRasterized, oneStats.trianglesRasterized) << label;
          // Shuffled: every chunk's range spans nearly all vertices, so the
          // vertex stage runs once over all of them. In order: per chunk,
          // each of the 5 chunk boundaries shading its one shared vertex twice.
          EXPECT_EQ(stats.verticesShaded, shuffled ? scene.vertices.size() : scene.vertices.size() + 5) << label;
        }
      }
    }
  }
}

// A grid mesh whose rows are one chunk long (a sphere's rings): chunk c's
// triangles join row c to row c + 1, so consecutive chunks' ranges overlap
// by half and the vertex stage runs per batch where the batches' ranges
// overlap little enough (at most 1.25 vertex runs per vertex in all), else
// once over all vertices; the bytes are the same for every batch size.
TEST(Batches, VertexStagePerBatchForRowsAChunkLong) {
  constexpr std::uint32_t kRow = std::uint32_t(raster::kTrianglesPerChunk), kChunks = 6;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f), attr(0.0f, 1.0f);
  std::vector<AttrVertex<2>> vertices;
  for (std::uint32_t row = 0; row <= kChunks; ++row) {
    for (std::uint32_t col = 0; col < kRow; ++col) {
      const float w = 1.0f + attr(rng);
      vertices.push_back({glm::vec4(unit(rng) * w, unit(rng) * w, 0.5f * unit(rng) * w, w), {attr(rng), attr(rng)}});
    }
  }
  std::vector<std::uint32_t> indices;
  for (std::uint32_t c = 0; c < kChunks; ++c) {
    for (std::uint32_t i = 0; i < kRow; ++i) {
      indices.insert(indices.end(), {c * kRow + i, (c + 1) * kRow + i, c * kRow + (i + 1) % kRow});
    }
  }
  const raster::ValidatedIndices checked(indices, vertices.size());
  raster::RasterState state;
  state.cull = raster::CullMode::None;
  state.depth = {.test = true, .func = raster::DepthFunc::Less, .write = true};
  const int w = 24, h = 16;  // small: the triangles span the screen
  std::vector<glm::vec4> colour0;
  std::vector<std::uint32_t> ids0;
  // chunks per batch -> vertex runs: batches [0, 4) and [4, 6) index rows
  // [0, 5) and [4, 7), 8 rows for 7 (per batch); 1 or 2 chunks per batch
  // would take 12 or 9 rows (every vertex once instead), one batch 7.
  for (const auto& [chunksPerBatch, rows] : {std::pair{1, 7u}, std::pair{2, 7u}, std::pair{4, 8u}, std::pair{6, 7u}}) {
    Renderer renderer({.threads = 2, .tileSize = 8, .chunksPerBatch = chunksPerBatch});
    Framebuffer fb(w, h);
    renderer.clear(fb, glm::vec4(0.0f));
    renderer.resetStats();
    renderer.draw(fb, state, std::span<const AttrVertex<2>>(vertices), checked, PassThroughVS<2>{}, IdColourFS<2>{});
    EXPECT_EQ(renderer.stats().verticesShaded, std::uint64_t(rows) * kRow) << chunksPerBatch;
    if (colour0.empty()) {
      colour0 = fb.colors();
      ids0 = fb.primitiveIds();
      std::size_t covered = 0;
      for (std::uint32_t id : ids0) covered += id != raster::kNoPrimitive;
      EXPECT_EQ(covered, std::size_t(w * h));
      continue;
    }
    EXPECT_EQ(std::memcmp(fb.colors().data(), colour0.data(), sizeof(glm::vec4) * w * h), 0) << chunksPerBatch;
    EXPECT_EQ(fb.primitiveIds(), ids0) << chunksPerBatch;
  }
}

TEST(Renderer, PrimitiveIdsCountFromFirstPrimitiveIdThroughIndices) {
  const int w = 32, h = 32;
  // A quad of two triangles sharing vertices through an index buffer; the
  // left half (x < 16) belongs to triangle 0, the right to triangle 1.
  const std::vector<AttrVertex<1>> vertices = {{{-1, -1, 0, 1}, {0}}, {{0, -1, 0, 1}, {0}}, {{0, 1, 0, 1}, {0}},
                                               {{-1, 1, 0, 1}, {0}}, {{1, -1, 0, 1}, {0}}, {{1, 1, 0, 1}, {0}}};
  const std::vector<std::uint32_t> indices = {0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 2};
  Renderer renderer({.threads = 2, .tileSize = 8});
  Framebuffer fb(w, h);
  renderer.draw(fb, coverageState(), std::span<const AttrVertex<1>>(vertices), std::span<const std::uint32_t>(indices),
                PassThroughVS<1>{}, IdColourFS<1>{}, 1000);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::uint32_t id = fb.primitiveId(x, y);
      // Left half: triangles 0, 1 (ids 1000, 1001); right half: 1002, 1003.
      if (x < 16) {
        EXPECT_TRUE(id == 1000 || id == 1001) << x << "," << y << " " << id;
      } else {
        EXPECT_TRUE(id == 1002 || id == 1003) << x << "," << y << " " << id;
      }
      EXPECT_EQ(fb.color(x, y).r, float(id) * kIdScale);  // the shader saw the same ID
    }
  }
  EXPECT_EQ(renderer.stats().trianglesIn, 4u);
  EXPECT_EQ(renderer.stats().trianglesRasterized, 4u);
  EXPECT_EQ(renderer.stats().fragmentsShaded, std::uint64_t(w * h));
}

TEST(Renderer, RejectsBadOptions) {
  EXPECT_THROW(Renderer({.threads = -1}), std::invalid_argument);
  EXPECT_THROW(Renderer({.threads = 1, .tileSize = 0}), std::invalid_argument);
  EXPECT_THROW(Renderer({.threads = 1, .tileSize = 12}), std::invalid_argument);  // not a multiple of 8
  EXPECT_THROW(Renderer({.threads = 1, .tileSize = 2048}), std::invalid_argument);
  EXPECT_NO_THROW(Renderer({.threads = 1, .tileSize = 8}));
  EXPECT_THROW(Renderer({.threads = 1, .chunksPerBatch = 0}), std::invalid_argument);
  EXPECT_THROW(Renderer({.threads = 1, .chunksPerBatch = raster::kMaxChunksPerBatch + 1}), std::invalid_argument);
  EXPECT_EQ(Renderer({.threads = 1, .chunksPerBatch = 3}).chunksPerBatch(), 3);
  EXPECT_GE(Renderer({.threads = 0}).threads(), 1);
}

}  // namespace
}  // namespace tessera::testing
