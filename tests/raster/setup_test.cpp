// Sub-pixel snapping, zero-area triangles, the viewport mapping, facing and
// culling, and the rejection before setup, of the triangle setup stage
// (raster/setup.cpp), observed through Renderer::draw and checked against
// hand-derived pixel sets and the independent reference rasterizer
// (tests/support/reference_raster.h). Fill rule and watertightness: fill_rule_test.cpp.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "raster/renderer.h"
#include "tests/raster/window_triangles.h"
#include "tests/support/raster_harness.h"
#include "tests/support/reference_raster.h"
#include "tests/support/test_shaders.h"

namespace tessera::testing {
namespace {

using raster::Framebuffer;
using raster::Renderer;

// Sub-pixel snapping: a 64x64 framebuffer makes every coordinate below exact
// in float NDC, so the snapped positions are known exactly.
struct ShiftCase {
  double dx, dy;
  std::function<bool(int, int)> expected;
};

TEST(SubpixelPrecision, OneSubpixelShiftChangesCoverageAsTheRulePredicts) {
  const int w = 64, h = 64;
  const double u = 1.0 / 256.0;
  Renderer renderer({.threads = 1});
  // Left edge x = 10.5 (column 10 of centres on it), top edge y = 4.5 (row 4
  // on it), hypotenuse x + y = 35 (centres with px + py + 1 == 35 on it).
  const glm::dvec2 base[3] = {{10.5, 4.5}, {30.5, 4.5}, {10.5, 24.5}};
  const std::vector<ShiftCase> cases = {
      // Unshifted: left and top edges inclusive, hypotenuse (right edge) exclusive.
      {0, 0, [](int x, int y) { return x >= 10 && y >= 4 && x + y + 1 < 35; }},
      // +1/256 in x: column 10 falls just outside the left edge; centres on
      // the old hypotenuse are now strictly inside.
      {u, 0, [](int x, int y) { return x >= 11 && y >= 4 && x + y + 1 <= 35; }},
      // -1/256 in x: column 10 strictly inside, hypotenuse centres now just
      // outside: same set as unshifted.
      {-u, 0, [](int x, int y) { return x >= 10 && y >= 4 && x + y + 1 < 35; }},
      // +1/256 in y (down): row 4 falls outside the top edge; hypotenuse centres inside.
      {0, u, [](int x, int y) { return x >= 10 && y >= 5 && x + y + 1 <= 35; }},
      // -1/256 in y: row 4 strictly inside; hypotenuse centres outside.
      {0, -u, [](int x, int y) { return x >= 10 && y >= 4 && x + y + 1 < 35; }},
      // +1/512 is a rounding tie: setup snaps to nearest with ties away
      // from zero (raster::roundHalfAwayFromZero), so positive coordinates go up: same as +1/256.
      {u / 2, 0, [](int x, int y) { return x >= 11 && y >= 4 && x + y + 1 <= 35; }},
      // -1/512: the tie 2687.5 rounds to 2688, i.e. back onto the grid: as unshifted.
      {-u / 2, 0, [](int x, int y) { return x >= 10 && y >= 4 && x + y + 1 < 35; }},
      // Below half a unit rounds back to the grid: as unshifted.
      {u * 0.49, u * 0.49, [](int x, int y) { return x >= 10 && y >= 4 && x + y + 1 < 35; }},
  };
  for (const ShiftCase& c : cases) {
    const glm::dvec2 tri[3] = {base[0] + glm::dvec2(c.dx, c.dy), base[1] + glm::dvec2(c.dx, c.dy),
                               base[2] + glm::dvec2(c.dx, c.dy)};
    const auto expected = maskWhere(w, h, c.expected);
    EXPECT_EQ(countDifferences(renderAlone(renderer, w, h, tri), expected), 0)
        << "shift " << c.dx * 256 << "/256, " << c.dy * 256 << "/256";
    EXPECT_EQ(countDifferences(referenceAlone(w, h, tri), expected), 0)
        << "reference, shift " << c.dx * 256 << "/256, " << c.dy * 256 << "/256";
  }
}

TEST(SubpixelPrecision, RandomTrianglesMatchReferenceExactly) {
  const int w = 61, h = 47;  // not a power of two: NDC is inexact, snapping still agrees
  std::mt19937 rng(77);
  std::uniform_int_distribution<int> fx(-3 * 256, (w + 3) * 256), fy(-3 * 256, (h + 3) * 256);
  Renderer renderer({.threads = 2, .tileSize = 16});
  for (int trial = 0; trial < 300; ++trial) {
    glm::dvec2 tri[3];
    for (glm::dvec2& p : tri) {
      if (trial % 2 == 0) p = {(fx(rng) + kOffGrid[rng() % 4]) / 256.0, (fy(rng) + kOffGrid[rng() % 4]) / 256.0};
      else p = {std::floor(fx(rng) / 256.0) + 0.5, std::floor(fy(rng) / 256.0) + 0.5};  // on centres
    }
    EXPECT_EQ(countDifferences(renderAlone(renderer, w, h, tri), referenceAlone(w, h, tri)), 0) << "trial " << trial;
  }
}

TEST(Degenerate, ZeroAreaTrianglesDrawNothing) {
  const int w = 32, h = 32;
  Renderer renderer({.threads = 1});
  const std::vector<std::vector<glm::dvec2>> cases = {
      {{2.5, 2.5}, {20.5, 20.5}, {11.5, 11.5}},  // collinear through centres
      {{3, 4}, {3, 4}, {20, 9}},                 // repeated vertex
      {{5, 5}, {5, 5}, {5, 5}},                  // a point
      {{1.5, 7.5}, {30.5, 7.5}, {16.0, 7.5}},    // horizontal line on a row of centres
      // Zero area only after snapping: the apex is 1/1024 px off the base line.
      {{1.5, 7.5}, {30.5, 7.5}, {16.0, 7.5 + 1.0 / 1024}},
  };
  for (const auto& c : cases) {
    Framebuffer fb(w, h);
    std::vector<AttrVertex<1>> vertices;
    for (const glm::dvec2& p : c) vertices.push_back({clipFromWindow(p, w, h), {}});
    renderer.resetStats();
    drawList<1>(renderer, fb, coverageState(), vertices, IdColourFS<1>{});
    EXPECT_EQ(countDifferences(maskOfAny(fb), std::vector<std::uint8_t>(std::size_t(w * h), 0)), 0);
    EXPECT_EQ(renderer.stats().trianglesRasterized, 0u);
    EXPECT_EQ(renderer.stats().fragmentsShaded, 0u);
  }
}

TEST(Viewport, NdcUpIsRowZeroAndPixelCentresAtHalf) {
  const int w = 8, h = 8;
  Renderer renderer({.threads = 1});
  Framebuffer fb(w, h);
  // NDC x in [-1, -0.5], y in [0.5, 1]: the top-left 2x2 pixels of the image.
  const std::vector<AttrVertex<1>> vertices = {{{-1, 1, 0, 1}, {}}, {{-0.5, 1, 0, 1}, {}}, {{-1, 0.5, 0, 1}, {}},
                                               {{-0.5, 1, 0, 1}, {}}, {{-0.5, 0.5, 0, 1}, {}}, {{-1, 0.5, 0, 1}, {}}};
  drawList<1>(renderer, fb, coverageState(), vertices, IdColourFS<1>{});
  const auto expected = maskWhere(w, h, [](int x, int y) { return x < 2 && y < 2; });
  EXPECT_EQ(countDifferences(maskOfAny(fb), expected), 0);
}

// Facing: counter-clockwise in NDC (y up) is front, as in OpenGL.
TEST(Culling, BackFrontNoneWithCounterClockwiseFront) {
  const int w = 16, h = 16;
  const glm::vec4 a{-0.5f, -0.5f, 0, 1}, b{0.5f, -0.5f, 0, 1}, c{0.0f, 0.5f, 0, 1};  // CCW in NDC
  struct Case {
    raster::CullMode cull;
    bool ccw;
    bool drawn;
  };
  const Case cases[] = {{raster::CullMode::Back, true, true},   {raster::CullMode::Back, false, false},
                        {raster::CullMode::Front, true, false}, {raster::CullMode::Front, false, true},
                        {raster::CullMode::None, true, true},   {raster::CullMode::None, false, true}};
  Renderer renderer({.threads = 1});
  for (const Case& cs : cases) {
    Framebuffer fb(w, h);
    const std::vector<AttrVertex<1>> vertices =
        cs.ccw ? std::vector<AttrVertex<1>>{{a, {}}, {b, {}}, {c, {}}} : std::vector<AttrVertex<1>>{{a, {}}, {c, {}}, {b, {}}};
    raster::RasterState state = coverageState();
    state.cull = cs.cull;
    drawList<1>(renderer, fb, state, vertices, IdColourFS<1>{});
    int covered = 0, frontFlag = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (fb.primitiveId(x, y) == 0) {
          ++covered;
          frontFlag += fb.color(x, y).g == 1.0f ? 1 : 0;
        }
    if (cs.drawn) {
      // Triangle area 0.5 NDC^2 = 32 px^2 on 16x16; coverage is near it.
      EXPECT_GT(covered, 20) << "cull " << int(cs.cull) << " ccw " << cs.ccw;
      EXPECT_EQ(frontFlag, cs.ccw ? covered : 0) << "frontFacing flag";
    } else {
      EXPECT_EQ(covered, 0) << "cull " << int(cs.cull) << " ccw " << cs.ccw;
    }
  }
}

// The snapping rounding: nearest, ties away from zero, exactly std::llround
// over the range the guard band allows (|v| < 2^23 fixed-point units) and
// beyond, at the ties, next to them, and over random values.
TEST(Snapping, RoundHalfAwayFromZeroMatchesLlround) {
  using raster::roundHalfAwayFromZero;
  EXPECT_EQ(roundHalfAwayFromZero(0.5), 1);
  EXPECT_EQ(roundHalfAwayFromZero(-0.5), -1);
  EXPECT_EQ(roundHalfAwayFromZero(1.5), 2);
  EXPECT_EQ(roundHalfAwayFromZero(2.5), 3);  // not to even
  EXPECT_EQ(roundHalfAwayFromZero(-2.5), -3);
  EXPECT_EQ(roundHalfAwayFromZero(0.0), 0);
  EXPECT_EQ(roundHalfAwayFromZero(-0.0), 0);
  EXPECT_EQ(roundHalfAwayFromZero(std::nextafter(0.5, 0.0)), 0);  // where trunc(v + 0.5) gives 1
  EXPECT_EQ(roundHalfAwayFromZero(std::nextafter(-0.5, 0.0)), 0);
  std::vector<double> values;
  for (double base : {0.0, 1.0, 2687.0, 4194303.0, 8388607.0, double(1 << 22), 1e15}) {
    for (double frac : {0.0, 0.25, 0.5, 0.75}) {
      const double v = base + frac;
      for (double x : {v, std::nextafter(v, 0.0), std::nextafter(v, 1e300)}) {
        values.push_back(x);
        values.push_back(-x);
      }
    }
  }
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> wide(-double(1 << 23), double(1 << 23));
  std::uniform_int_distribution<std::int64_t> grid(-(std::int64_t(1) << 24), std::int64_t(1) << 24);
  for (int i = 0; i < 200000; ++i) {
    values.push_back(wide(rng));
    values.push_back(double(grid(rng)) * 0.5);  // every one a tie or an integer
  }
  for (double v : values) ASSERT_EQ(roundHalfAwayFromZero(v), std::llround(v)) << v;
}

// The pipeline's rejection before setup (snappedTriangleKept) and setup's
// own: random snapped corners (tiny ones near pixel centres, degenerate ones,
// ones off screen, large ones), every cull mode, against a brute force of
// the rule. snappedTriangleKept: non-zero area, facing, a pixel centre
// 256 px + 128 inside the corners' extent in both axes. Setup appends such a
// triangle unless its box holds at most 16 centres and none of them is
// covered, decided by the independent oracle (reference_raster.h).
TEST(SetupRejection, SetupAppendsKeptTrianglesThatCoverACentre) {
  const raster::Viewport viewport{40, 24};
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::int32_t> coarse(-20 * 256, 60 * 256), fine(-300, 300), pick(0, 3);
  int kept = 0, dropped = 0, droppedBetweenCentres = 0;
  for (int i = 0; i < 60000; ++i) {
    raster::SnappedVertex v[3];
    const std::int32_t cx = coarse(rng), cy = coarse(rng);
    const int kind = pick(rng);
    for (int k = 0; k < 3; ++k) {
      const std::int32_t spread = kind == 0 ? 1 : kind == 1 ? 8 : 64;  // sub-pixel, a pixel, large
      v[k] = {cx + fine(rng) * spread / 8, cy + fine(rng) * spread / 8, 1.0f, 0.5f, 0.0f, 0.0f};
    }
    if (kind == 3) v[2] = v[1];  // degenerate
    const std::int64_t area = (std::int64_t(v[1].x) - v[0].x) * (std::int64_t(v[2].y) - v[0].y) -
                              (std::int64_t(v[1].y) - v[0].y) * (std::int64_t(v[2].x) - v[0].x);
    // The pixels p of [0, size) whose centre 256 p + 128 lies in the corners' extent.
    const auto centresWithin = [](std::int32_t a, std::int32_t b, std::int32_t c, int size) {
      const std::int32_t lo = std::min({a, b, c}), hi = std::max({a, b, c});
      std::vector<int> pixels;
      for (int p = 0; p < size; ++p) {
        if (256 * p + 128 >= lo && 256 * p + 128 <= hi) pixels.push_back(p);
      }
      return pixels;
    };
    const std::vector<int> columns = centresWithin(v[0].x, v[1].x, v[2].x, viewport.width);
    const std::vector<int> rows = centresWithin(v[0].y, v[1].y, v[2].y, viewport.height);
    const bool someCentre = !columns.empty() && !rows.empty();
    bool coversACentre = columns.size() * rows.size() > 16;  // not tested at setup
    const FixedPoint a{v[0].x, v[0].y}, b{v[1].x, v[1].y}, c{v[2].x, v[2].y};
    for (const int py : rows) {
      for (const int px : columns) coversACentre = coversACentre || (area != 0 && coversPixelCentre(a, b, c, px, py));
    }
    for (raster::CullMode cull : {raster::CullMode::None, raster::CullMode::Back, raster::CullMode::Front}) {
      const bool facingKept = cull == raster::CullMode::None || (cull == raster::CullMode::Back) == (area < 0);
      const bool expectedKept = area != 0 && facingKept && someCentre;
      raster::SetupChunk chunk;
      chunk.reset(0);
      const float* const varyings[3] = {nullptr, nullptr, nullptr};
      raster::setupSnappedTriangle(v, varyings, 0, viewport, cull, 0, chunk);
      const bool appended = chunk.triangles.size() == 1;
      ASSERT_EQ(raster::snappedTriangleKept(v[0], v[1], v[2], viewport, cull), expectedKept) << i;
      ASSERT_EQ(appended, expectedKept && coversACentre) << i;
      (appended ? kept : dropped) += 1;
      if (expectedKept && !appended) ++droppedBetweenCentres;
    }
  }
  EXPECT_GT(kept, 5000);  // every outcome well exercised
  EXPECT_GT(dropped, 10000);
  EXPECT_GT(droppedBetweenCentres, 1000);
}

}  // namespace
}  // namespace tessera::testing
