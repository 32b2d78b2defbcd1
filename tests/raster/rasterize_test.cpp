// The per-pixel back end: perspective-correct varyings and screen-linear
// depth on a slanted quad checked against ray-plane intersection in double,
// and the framebuffer write (clamping, NaN never stored).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>
#include <gtest/gtest.h>

#include "raster/bin.h"
#include "raster/cover_pass.h"
#include "raster/depth_bounds.h"
#include "raster/draw.h"
#include "raster/immediate.h"
#include "raster/isa.h"
#include "raster/setup.h"
#include "raster/shade_pass.h"
#include "raster/tile_kernels.h"
#include "tests/support/raster_harness.h"
#include "tests/support/reference_interpolation.h"
#include "tests/support/reference_raster.h"
#include "tests/support/test_shaders.h"

namespace tessera::testing {
namespace {

using raster::Framebuffer;
using raster::Renderer;

// A quad in eye space, slanted about the y axis (z from -2.5 at its left to
// -5.5 at its right), seen through an OpenGL perspective projection.
struct SlantedQuad {
  static constexpr int kWidth = 128, kHeight = 96;
  static constexpr double kFovy = 0.9, kNear = 0.5, kFar = 20.0;
  static constexpr double kAspect = double(kWidth) / kHeight;
  glm::dvec3 corner[4] = {{-1.2, -0.9, -2.5}, {1.2, -0.9, -5.5}, {1.2, 0.9, -5.5}, {-1.2, 0.9, -2.5}};
  glm::dvec2 uv[4] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};  // u along the slant, v up

  glm::dvec4 clip(const glm::dvec3& p) const {
    const double f = 1.0 / std::tan(kFovy / 2);
    return {f / kAspect * p.x, f * p.y, (kFar + kNear) / (kNear - kFar) * p.z + 2 * kFar * kNear / (kNear - kFar),
            -p.z};
  }

  // Ray from the eye through the centre of pixel (px, py) intersected with the
  // quad's plane Q0 + s (Q1 - Q0) + t (Q3 - Q0): returns (s, t, window depth).
  glm::dvec3 analytic(double px, double py) const {
    const glm::dvec2 ndc = ndcFromWindow({px + 0.5, py + 0.5}, kWidth, kHeight);
    const double tanHalf = std::tan(kFovy / 2);
    const glm::dvec3 dir{ndc.x * tanHalf * kAspect, ndc.y * tanHalf, -1.0};
    const glm::dvec3 e1 = corner[1] - corner[0], e2 = corner[3] - corner[0];
    // lambda dir - s e1 - t e2 = Q0
    const glm::dmat3 m(dir, -e1, -e2);
    const glm::dvec3 sol = glm::inverse(m) * corner[0];
    const double zEye = -sol.x;  // dir.z == -1
    const double zNdc = ((kFar + kNear) / (kNear - kFar) * zEye + 2 * kFar * kNear / (kNear - kFar)) / -zEye;
    return {sol.y, sol.z, zNdc * 0.5 + 0.5};
  }

  std::vector<AttrVertex<2>> vertices() const {
    std::vector<AttrVertex<2>> out;
    for (int k : {0, 1, 2, 0, 2, 3}) out.push_back({glm::vec4(clip(corner[k])), {float(uv[k].x), float(uv[k].y)}});
    return out;
  }
};

// What screen-space (affine) interpolation of u would give: used only to show
// that the tolerance below can tell perspective-correct from affine.
double affineU(const SlantedQuad& quad, int px, int py) {
  const glm::dvec2 s{px + 0.5, py + 0.5};
  const int tris[2][3] = {{0, 1, 2}, {0, 2, 3}};
  for (const auto& tri : tris) {
    glm::dvec2 p[3];
    for (int k = 0; k < 3; ++k) p[k] = windowOfClip(quad.clip(quad.corner[tri[k]]), SlantedQuad::kWidth, SlantedQuad::kHeight);
    const double area = (p[1].x - p[0].x) * (p[2].y - p[0].y) - (p[1].y - p[0].y) * (p[2].x - p[0].x);
    const double l0 = ((p[1].x - s.x) * (p[2].y - s.y) - (p[1].y - s.y) * (p[2].x - s.x)) / area;
    const double l1 = ((p[2].x - s.x) * (p[0].y - s.y) - (p[2].y - s.y) * (p[0].x - s.x)) / area;
    const double l2 = 1 - l0 - l1;
    if (l0 >= 0 && l1 >= 0 && l2 >= 0) return l0 * quad.uv[tri[0]].x + l1 * quad.uv[tri[1]].x + l2 * quad.uv[tri[2]].x;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

TEST(PerspectiveInterpolation, SlantedQuadMatchesRayPlaneIntersection) {
  const SlantedQuad quad;
  const int w = SlantedQuad::kWidth, h = SlantedQuad::kHeight;
  const std::vector<AttrVertex<2>> vertices = quad.vertices();
  Renderer renderer({.threads = 2, .tileSize = 16});
  Framebuffer fb(w, h);
  raster::RasterState state = coverageState();
  state.depth = {.test = true, .func = raster::DepthFunc::Less, .write = true};
  drawList<2>(renderer, fb, state, vertices, IdColourFS<2>{});

  // Coverage equals the reference on the projected, snapped quad.
  std::vector<std::uint8_t> ref(std::size_t(w) * std::size_t(h), 0);
  for (int t = 0; t < 2; ++t) {
    FixedPoint p[3];
    for (int k = 0; k < 3; ++k) p[k] = fixedFromClip(vertices[3 * t + k].posClip, w, h);
    const std::vector<std::uint8_t> cov = referenceCoverage(p[0], p[1], p[2], w, h);
    for (std::size_t i = 0; i < cov.size(); ++i) ref[i] |= cov[i];
  }
  EXPECT_EQ(countDifferences(maskOfAny(fb), ref), 0);

  int checked = 0, bad = 0;
  double worstU = 0, worstDepth = 0, maxAffineError = 0, maxTolerance = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (fb.primitiveId(x, y) == raster::kNoPrimitive) continue;
      ++checked;
      const glm::dvec3 a = quad.analytic(x, y);
      const glm::dvec3 ax = quad.analytic(x + 1, y) - a, ay = quad.analytic(x, y + 1) - a;
      // Tolerances: 1e-5 for float rounding of values in [0, 1] over about ten
      // operations (a few ulps of 2^-24 each), depth 1e-6 (values near 0.9
      // have ulp 6e-8; three products and two sums). Plus snapping: vertices
      // move by at most 1/512 px per axis, which moves an interpolated value
      // by at most (|d/dx| + |d/dy|) / 256.
      const double tolU = 1e-5 + (std::abs(ax.x) + std::abs(ay.x)) / 256;
      const double tolV = 1e-5 + (std::abs(ax.y) + std::abs(ay.y)) / 256;
      const double tolZ = 1e-6 + (std::abs(ax.z) + std::abs(ay.z)) / 256;
      maxTolerance = std::max(maxTolerance, tolU);
      const glm::vec4 c = fb.color(x, y);
      worstU = std::max(worstU, std::abs(c.b - a.x));
      worstDepth = std::max(worstDepth, std::abs(fb.depth(x, y) - a.z));
      const double affine = affineU(quad, x, y);
      if (!std::isnan(affine)) maxAffineError = std::max(maxAffineError, std::abs(affine - a.x));
      if ((std::abs(c.b - a.x) > tolU || std::abs(c.a - a.y) > tolV || std::abs(fb.depth(x, y) - a.z) > tolZ) &&
          bad++ < 5) {
        ADD_FAILURE() << "pixel " << x << "," << y << ": u " << c.b << " v " << c.a << " depth " << fb.depth(x, y)
                      << ", analytic " << a.x << " " << a.y << " " << a.z;
      }
    }
  }
  EXPECT_EQ(bad, 0) << "worst |du| " << worstU << ", worst |ddepth| " << worstDepth;
  EXPECT_GT(checked, 2000);
  // The check discriminates: affine interpolation misses by far more than the tolerance.
  EXPECT_GT(maxAffineError, 50 * maxTolerance);
}

// A constant-depth triangle stores that depth (to float rounding of the
// three weighted terms, whose weights sum to 1 within a few ulps).
TEST(DepthInterpolation, ConstantDepthStaysConstant) {
  const int w = 40, h = 30;
  Renderer renderer({.threads = 1});
  Framebuffer fb(w, h);
  const float zNdc = 0.5f;  // window depth 0.75
  const std::vector<AttrVertex<2>> vertices = {{{-0.9f, -0.8f, zNdc, 1}, {0, 0}},
                                               {{0.95f, -0.3f, zNdc, 1}, {0, 0}},
                                               {{-0.2f, 0.85f, zNdc, 1}, {0, 0}}};
  raster::RasterState state = coverageState();
  state.depth = {.test = true, .func = raster::DepthFunc::Less, .write = true};
  drawList<2>(renderer, fb, state, vertices, IdColourFS<2>{});
  int covered = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (fb.primitiveId(x, y) == raster::kNoPrimitive) {
        EXPECT_EQ(fb.depth(x, y), 1.0f);
        continue;
      }
      ++covered;
      EXPECT_NEAR(fb.depth(x, y), 0.75, std::ldexp(1.0, -22)) << x << "," << y;  // 4 ulps of 0.75
    }
  }
  EXPECT_GT(covered, 300);
}

// Colours outside [0, 1] are clamped; NaN is written as 0, never stored.
struct WildFS {
  template <class F>
  using Varyings = typename AttrVaryingsOf<1>::template Type<F>;
  raster::LaneVec4<raster::FloatLanes> shadeFragments(const Varyings<raster::FloatLanes>&,
                                                      const raster::FragmentContext&) const {
    return {raster::FloatLanes(std::numeric_limits<float>::quiet_NaN()), raster::FloatLanes(-3.0f),
            raster::FloatLanes(7.0f), raster::FloatLanes(std::numeric_limits<float>::infinity())};
  }
};

TEST(FramebufferWrite, ColourIsClampedAndNanBecomesZero) {
  const int w = 16, h = 16;
  Renderer renderer({.threads = 1});
  Framebuffer fb(w, h);
  fb.clear(glm::vec4(0.25f));
  const std::vector<AttrVertex<1>> vertices = {{{-1, -1, 0, 1}, {0}}, {{3, -1, 0, 1}, {0}}, {{-1, 3, 0, 1}, {0}}};
  const std::vector<std::uint32_t> indices = {0, 1, 2};
  renderer.draw(fb, coverageState(), std::span<const AttrVertex<1>>(vertices), std::span<const std::uint32_t>(indices),
                PassThroughVS<1>{}, WildFS{});
  for (const glm::vec4& c : fb.colors()) {
    EXPECT_EQ(c.r, 0.0f);
    EXPECT_EQ(c.g, 0.0f);
    EXPECT_EQ(c.b, 1.0f);
    EXPECT_EQ(c.a, 1.0f);
  }
}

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

// Colour from the two varyings and the facing only, so the deferred pass 2
// may shade several small triangles in one packet when kMix
// (shader_api.h kPacketsMayMixTriangles). Counts the packets it shades.
template <bool kMix>
struct AttrFacingFS {
  template <class F>
  using Varyings = AttrVaryingsOf<2>::Type<F>;
  static constexpr bool kPacketsMayMixTriangles = kMix;
  std::uint64_t* packets = nullptr;

  template <int N>
  raster::LaneVec4<raster::BasicFloatLanes<N>> shadeFragments(const Varyings<raster::BasicFloatLanes<N>>& in,
                                                              const raster::BasicFragmentContext<N>& ctx) const {
    using L = raster::BasicFloatLanes<N>;
    ++*packets;
    return {in.attr[0], in.attr[1], L(ctx.frontFacing ? 1.0f : 0.5f), in.attr[0] * in.attr[1]};
  }
};

// The colour plane (float or RGBA8), depth and primitive-ID bytes of two
// framebuffers are the same.
void expectSameBytes(const Framebuffer& a, const Framebuffer& b, const std::string& label) {
  if (a.colorPlane() == raster::ColorPlane::Float) {
    EXPECT_EQ(std::memcmp(a.colors().data(), b.colors().data(), a.colors().size() * sizeof(glm::vec4)), 0) << label;
  } else {
    EXPECT_EQ(a.rgba8Pixels(), b.rgba8Pixels()) << label;
  }
  EXPECT_EQ(std::memcmp(a.depths().data(), b.depths().data(), a.depths().size() * sizeof(float)), 0) << label;
  EXPECT_EQ(a.primitiveIds(), b.primitiveIds()) << label;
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
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f), depth01(0.0f, 1.0f), size(0.01f, 0.06f), w(0.5f, 2.0f);
  std::uint32_t id = 0;
  for (int i = 0; i < 6000; ++i) {
    const float cx = unit(rng), cy = unit(rng), s = i % 1000 == 0 ? 1.2f : size(rng);
    float v[3][6];
    for (int k = 0; k < 3; ++k) {
      const float wk = w(rng), x = cx + s * unit(rng), y = cy + s * unit(rng);
      const float values[6] = {x * wk, y * wk, depth01(rng) * wk, wk, depth01(rng), depth01(rng)};
      std::memcpy(v[k], values, sizeof values);
    }
    raster::setupTriangle(v[0], v[1], v[2], 2, viewport, raster::CullMode::None, id++, chunk);
  }
  raster::binChunk(grid, chunk);
  int front = 0, back = 0;
  for (const raster::SetupTriangle& t : chunk.triangles) (t.frontFacing ? front : back) += 1;
  ASSERT_GT(front, 100);
  ASSERT_GT(back, 100);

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

// Pass 1's run-per-row path for triangles whose box in the tile is at most
// 8 pixels wide (cover_pass.h coverSmallTriangleOwners) against the block walk
// for every triangle: the same owner array and depth after pass 1, and the
// same colour, depth and ID bytes after pass 2, for every depth function,
// with and without depth writes and with the test off. The framebuffer's
// last column of tiles is 5 pixels wide (too narrow for a run of 8: the
// block walk there) and the triangles are 1 to ~30 pixels across, so both
// kinds share tiles.
TEST(DeferredShading, SmallTrianglePathGivesTheBytesOfTheBlockWalk) {
  constexpr int kW = 197, kH = 121, kTile = 32;
  const raster::Viewport viewport{kW, kH};
  const raster::TileGrid grid(kW, kH, kTile);
  raster::SetupChunk chunk;
  chunk.reset(2);
  std::mt19937 rng(23);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f), depth01(0.0f, 1.0f), size(0.005f, 0.15f), w(0.5f, 2.0f);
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
  // Large triangles whose tip lies 4 pixels into a tile column (pointing
  // right) or 4 pixels before its end (pointing left): the tile holding the
  // tip gets a box 4 pixels wide and 32 tall whose edge values go far beyond
  // int32 (~2 * area * 2^16 far from the opposite edge, and ~2^28 per row
  // along the two long edges, which are ~4000 pixels wide and flat), which
  // the run-per-row path must leave to the block walk.
  for (int k = 1; k < kW / kTile; ++k) {
    const float z = depth01(rng), tipY = 0.5f * unit(rng);
    const float right = (float(k * kTile + 4) + 0.25f) * 2.0f / kW - 1.0f;
    const float left = (float(k * kTile - 5) + 0.75f) * 2.0f / kW - 1.0f;
    const float far = k % 2 == 0 ? -40.0f : 40.0f, tip = k % 2 == 0 ? right : left;
    const float a[6] = {far, -2.0f, z, 1.0f, depth01(rng), depth01(rng)};
    const float b[6] = {far, 2.0f, z, 1.0f, depth01(rng), depth01(rng)};
    const float c[6] = {tip, tipY, z, 1.0f, depth01(rng), depth01(rng)};
    raster::setupTriangle(a, b, c, 2, viewport, raster::CullMode::None, id++, chunk);
  }
  raster::binChunk(grid, chunk);
  // Triangles whose whole box is at most 8 wide (the path also takes parts
  // of wider ones that a tile cuts down to 8 columns), among them many taller
  // than one block, and many wider ones: many of each kind.
  int narrow = 0, narrowTall = 0;
  for (const raster::SetupTriangle& t : chunk.triangles) {
    narrow += t.maxX - t.minX < 8;
    narrowTall += t.maxX - t.minX < 8 && t.maxY - t.minY >= 8;
  }
  ASSERT_GT(narrow, 1000);
  ASSERT_GT(narrowTall, 200);
  ASSERT_LT(narrow, int(chunk.triangles.size()) - 500);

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
      fragments[0] += raster::shadeDeferredBody<AttrFacingFS<false>, raster::kLanes>(job, small, fs, fbSmall);
      fragments[1] += raster::shadeDeferredBody<AttrFacingFS<false>, raster::kLanes>(job, walk, fs, fbWalk);
    }
    EXPECT_EQ(fragments[0], fragments[1]) << label;
    EXPECT_GT(fragments[0], 100u) << label;
    expectSameBytes(fbSmall, fbWalk, label);
  }
}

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
