// Fill rule, watertightness, sub-pixel snapping, facing and culling of the
// triangle setup stage, observed through Renderer::draw and checked against
// hand-derived pixel sets and the independent reference rasterizer
// (tests/support/reference_raster.h).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "raster/renderer.h"
#include "tests/support/raster_harness.h"
#include "tests/support/reference_raster.h"
#include "tests/support/test_shaders.h"

namespace tessera::testing {
namespace {

using raster::Framebuffer;
using raster::Renderer;

// Draws one window-space triangle alone and returns its coverage mask.
std::vector<std::uint8_t> renderAlone(Renderer& renderer, int width, int height, const glm::dvec2 (&win)[3]) {
  Framebuffer fb(width, height);
  const std::vector<AttrVertex<1>> vertices = {{clipFromWindow(win[0], width, height), {}},
                                               {clipFromWindow(win[1], width, height), {}},
                                               {clipFromWindow(win[2], width, height), {}}};
  drawList<1>(renderer, fb, coverageState(), vertices, IdColourFS<1>{});
  return maskOfId(fb, 0);
}

// Reference coverage of the same triangle, from the same float clip positions.
std::vector<std::uint8_t> referenceAlone(int width, int height, const glm::dvec2 (&win)[3]) {
  FixedPoint p[3];
  for (int k = 0; k < 3; ++k) p[k] = fixedFromClip(clipFromWindow(win[k], width, height), width, height);
  return referenceCoverage(p[0], p[1], p[2], width, height);
}

// Mask of the pixels (px, py) satisfying a hand-written predicate.
std::vector<std::uint8_t> maskWhere(int width, int height, const std::function<bool(int, int)>& inside) {
  std::vector<std::uint8_t> mask(std::size_t(width) * std::size_t(height), 0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) mask[std::size_t(y) * std::size_t(width) + std::size_t(x)] = inside(x, y) ? 1 : 0;
  return mask;
}

// Fractions of a 1/256 unit that keep positions off rounding ties.
const double kOffGrid[4] = {-0.75, -0.25, 0.25, 0.75};

// A grid of (cols+1) x (rows+1) window positions; the outer ring lies off
// screen so that the quads cover every pixel of the framebuffer.
std::vector<glm::dvec2> gridVertices(int width, int height, int cols, int rows, bool jitter, std::mt19937& rng) {
  std::vector<glm::dvec2> grid;
  std::uniform_int_distribution<int> jitterFixed(-60, 60);  // up to ~0.23 px of irregularity
  for (int j = 0; j <= rows; ++j) {
    for (int i = 0; i <= cols; ++i) {
      glm::dvec2 p;
      if (i == 0 || i == cols || j == 0 || j == rows) {
        p = {i == 0 ? -2.75 : (i == cols ? width + 3.25 : 0.0), j == 0 ? -1.5 : (j == rows ? height + 2.125 : 0.0)};
      }
      if (i != 0 && i != cols) p.x = std::floor(double(i) * width / cols) + 0.5;  // a pixel centre
      if (j != 0 && j != rows) p.y = std::floor(double(j) * height / rows) + 0.5;
      if (jitter) {
        // Irregular sub-pixel positions between grid points (a quarter or three
        // quarters of a unit off the 1/256 grid: rounding to nearest differs
        // from truncation, and the float NDC round trip never lands on a tie).
        p.x += (jitterFixed(rng) + kOffGrid[rng() % 4]) / 256.0;
        p.y += (jitterFixed(rng) + kOffGrid[rng() % 4]) / 256.0;
      }
      grid.push_back(p);
    }
  }
  return grid;
}

// Two triangles per quad, alternating the diagonal and the winding.
std::vector<AttrVertex<1>> gridTriangles(const std::vector<glm::dvec2>& grid, int cols, int rows, int width,
                                         int height) {
  std::vector<AttrVertex<1>> out;
  auto at = [&](int i, int j) { return grid[std::size_t(j) * std::size_t(cols + 1) + std::size_t(i)]; };
  auto push = [&](glm::dvec2 a, glm::dvec2 b, glm::dvec2 c) {
    for (const glm::dvec2& p : {a, b, c}) out.push_back({clipFromWindow(p, width, height), {}});
  };
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) {
      const glm::dvec2 p00 = at(i, j), p10 = at(i + 1, j), p01 = at(i, j + 1), p11 = at(i + 1, j + 1);
      if ((i + j) % 2 == 0) {
        push(p00, p10, p11);
        push(p00, p01, p11);  // opposite winding to its neighbour
      } else {
        push(p10, p01, p00);
        push(p10, p11, p01);
      }
    }
  }
  return out;
}

// Every framebuffer pixel covered exactly once by a mesh whose outer ring lies
// off screen, and the primitive owning each pixel equals the reference's.
void expectGridCoveredOnce(bool jitter, unsigned seed) {
  const int width = 61, height = 47, cols = 7, rows = 5;
  std::mt19937 rng(seed);
  const std::vector<glm::dvec2> grid = gridVertices(width, height, cols, rows, jitter, rng);
  const std::vector<AttrVertex<1>> vertices = gridTriangles(grid, cols, rows, width, height);
  const std::size_t triangles = vertices.size() / 3;

  // Reference: the owner of each pixel, and the count of triangles covering it.
  std::vector<int> refCount(std::size_t(width) * std::size_t(height), 0);
  std::vector<std::uint32_t> refOwner(refCount.size(), raster::kNoPrimitive);
  for (std::size_t t = 0; t < triangles; ++t) {
    FixedPoint p[3];
    for (int k = 0; k < 3; ++k) p[k] = fixedFromClip(vertices[3 * t + k].posClip, width, height);
    const std::vector<std::uint8_t> cov = referenceCoverage(p[0], p[1], p[2], width, height);
    for (std::size_t i = 0; i < cov.size(); ++i) {
      if (cov[i]) {
        ++refCount[i];
        refOwner[i] = std::uint32_t(t);
      }
    }
  }
  for (int c : refCount) ASSERT_EQ(c, 1) << "the reference itself is not watertight";

  for (int threads : {1, 2}) {
    Renderer renderer({.threads = threads, .tileSize = 16});
    Framebuffer fb(width, height);
    PixelCounts counts(width, height);
    drawList<1>(renderer, fb, coverageState(), vertices, counts.shader<1>());
    EXPECT_EQ(counts.outOfBounds(), 0u);
    int wrongCount = 0, wrongOwner = 0;
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const std::size_t i = std::size_t(y) * std::size_t(width) + std::size_t(x);
        if (counts.at(x, y) != 1 && wrongCount++ < 5) {
          ADD_FAILURE() << "pixel " << x << "," << y << " shaded " << counts.at(x, y) << " times";
        }
        if (fb.primitiveId(x, y) != refOwner[i] && wrongOwner++ < 5) {
          ADD_FAILURE() << "pixel " << x << "," << y << " owned by " << fb.primitiveId(x, y) << ", reference "
                        << refOwner[i];
        }
      }
    }
    EXPECT_EQ(wrongCount, 0);
    EXPECT_EQ(wrongOwner, 0);
    EXPECT_EQ(renderer.stats().fragmentsShaded, std::uint64_t(width) * std::uint64_t(height));
  }
}

TEST(Watertight, JitteredGridCoversEveryPixelExactlyOnce) {
  for (unsigned seed : {1u, 2u, 3u, 4u}) expectGridCoveredOnce(true, seed);
}

TEST(Watertight, GridWithVerticesOnPixelCentresCoversEveryPixelExactlyOnce) {
  // Vertical, horizontal and diagonal edges through rows and columns of centres.
  expectGridCoveredOnce(false, 0);
}

// Random star-shaped fans: each pixel strictly inside is covered exactly once,
// nothing outside is covered, and every triangle alone matches the reference.
TEST(Watertight, RandomFansCoverInteriorExactlyOnce) {
  const int width = 96, height = 80;
  std::mt19937 rng(20240611);
  Renderer renderer({.threads = 2, .tileSize = 32});
  for (int fan = 0; fan < 24; ++fan) {
    const bool onCentres = fan % 3 == 0;  // centre on a pixel centre, spokes through centres
    std::uniform_int_distribution<int> cx(20 * 256, 76 * 256), cy(16 * 256, 64 * 256);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    glm::dvec2 centre;
    std::vector<glm::dvec2> rim;
    int spokes = 0;
    for (bool valid = false; !valid;) {
      centre = {cx(rng) / 256.0, cy(rng) / 256.0};
      if (onCentres) centre = {std::floor(centre.x) + 0.5, std::floor(centre.y) + 0.5};
      spokes = 4 + int(rng() % 9);
      rim.clear();
      const double start = unit(rng) * 6.283185307179586;
      for (int i = 0; i < spokes; ++i) {
        // Angular gaps below 162 degrees keep the fan star-shaped.
        const double angle = start + 6.283185307179586 * (i + 0.8 * unit(rng)) / spokes;
        const double radius = 3.0 + 27.0 * unit(rng);
        glm::dvec2 p = centre + radius * glm::dvec2(std::cos(angle), std::sin(angle));
        if (onCentres) p = centre + glm::dvec2(std::round(p.x - centre.x), std::round(p.y - centre.y));
        else p = {(std::round(p.x * 256.0) + kOffGrid[rng() % 4]) / 256.0, (std::round(p.y * 256.0) + kOffGrid[rng() % 4]) / 256.0};
        rim.push_back(p);
      }
      // Rounding onto centres may fold a thin triangle over: require every
      // fan triangle to keep the same winding with a clear margin.
      valid = true;
      for (int i = 0; i < spokes; ++i) {
        const glm::dvec2 e1 = rim[i] - centre, e2 = rim[(i + 1) % spokes] - centre;
        if (e1.x * e2.y - e1.y * e2.x < 0.5) valid = false;
      }
    }
    std::vector<AttrVertex<1>> vertices;
    for (int i = 0; i < spokes; ++i) {
      for (const glm::dvec2& p : {centre, rim[i], rim[(i + 1) % spokes]}) {
        vertices.push_back({clipFromWindow(p, width, height), {}});
      }
    }

    // Reference counts and the exact interior of the fan's outline.
    std::vector<int> refCount(std::size_t(width) * std::size_t(height), 0);
    std::vector<FixedPoint> ring;
    for (int i = 0; i < spokes; ++i) {
      FixedPoint p[3];
      for (int k = 0; k < 3; ++k) p[k] = fixedFromClip(vertices[3 * i + k].posClip, width, height);
      ring.push_back(p[1]);
      const std::vector<std::uint8_t> cov = referenceCoverage(p[0], p[1], p[2], width, height);
      for (std::size_t j = 0; j < cov.size(); ++j) refCount[j] += cov[j];
      // Each triangle alone: pipeline coverage equals the reference's.
      Framebuffer alone(width, height);
      drawList<1>(renderer, alone, coverageState(), std::span(vertices).subspan(3 * std::size_t(i), 3),
                  IdColourFS<1>{});
      EXPECT_EQ(countDifferences(maskOfId(alone, 0), cov), 0) << "fan " << fan << " triangle " << i;
    }

    Framebuffer fb(width, height);
    PixelCounts counts(width, height);
    drawList<1>(renderer, fb, coverageState(), vertices, counts.shader<1>());
    int bad = 0;
    for (int y = 0; y < height; ++y) {
      for (int x = 0; x < width; ++x) {
        const int ref = refCount[std::size_t(y) * std::size_t(width) + std::size_t(x)];
        ASSERT_LE(ref, 1) << "reference overlap";
        if (windingNumberStrict(ring, x, y) != 0) {
          ASSERT_EQ(ref, 1) << "reference hole at " << x << "," << y;
        }
        if (int(counts.at(x, y)) != ref && bad++ < 5) {
          ADD_FAILURE() << "fan " << fan << " pixel " << x << "," << y << " shaded " << counts.at(x, y)
                        << " times, expected " << ref;
        }
      }
    }
    EXPECT_EQ(bad, 0);
  }
}

// Hand-derived cases: right triangles with vertices on pixel centres, so whole
// rows and columns of centres lie exactly on their edges.
TEST(TopLeftRule, TopEdgeOnRowOfCentresIsCovered) {
  const int w = 16, h = 16;
  Renderer renderer({.threads = 1});
  // Top edge y = 2.5 (triangle below it): row 2 covered. Left edge x = 2.5:
  // column 2 covered. Hypotenuse x + y = 11 is a right edge: centres on it
  // (px + py + 1 == 11) are not covered.
  const glm::dvec2 tri[3] = {{2.5, 2.5}, {8.5, 2.5}, {2.5, 8.5}};
  const auto expected = maskWhere(w, h, [](int x, int y) { return x >= 2 && y >= 2 && x + y + 1 < 11; });
  EXPECT_EQ(countDifferences(renderAlone(renderer, w, h, tri), expected), 0);
  EXPECT_EQ(countDifferences(referenceAlone(w, h, tri), expected), 0);
}

TEST(TopLeftRule, BottomEdgeOnRowOfCentresIsNotCovered) {
  const int w = 16, h = 16;
  Renderer renderer({.threads = 1});
  // Bottom edge y = 8.5 (triangle above it): row 8 not covered. Left edge
  // x = 2.5 covered. Hypotenuse y = x has the triangle on its left: a right
  // edge, so centres on it (px == py) are not covered.
  const glm::dvec2 tri[3] = {{2.5, 8.5}, {8.5, 8.5}, {2.5, 2.5}};
  const auto expected = maskWhere(w, h, [](int x, int y) { return x >= 2 && y <= 7 && y > x; });
  EXPECT_EQ(countDifferences(renderAlone(renderer, w, h, tri), expected), 0);
  EXPECT_EQ(countDifferences(referenceAlone(w, h, tri), expected), 0);
}

TEST(TopLeftRule, RightEdgeNotCoveredDiagonalLeftEdgeCovered) {
  const int w = 16, h = 16;
  Renderer renderer({.threads = 1});
  // Top edge y = 2.5 covered; right edge x = 8.5 not covered; hypotenuse
  // y = x has the triangle on its right: a left edge, covered (px == py).
  const glm::dvec2 tri[3] = {{2.5, 2.5}, {8.5, 2.5}, {8.5, 8.5}};
  const auto expected = maskWhere(w, h, [](int x, int y) { return y >= 2 && x <= 7 && x >= y; });
  EXPECT_EQ(countDifferences(renderAlone(renderer, w, h, tri), expected), 0);
  EXPECT_EQ(countDifferences(referenceAlone(w, h, tri), expected), 0);
}

TEST(TopLeftRule, WindingDoesNotChangeCoverage) {
  const int w = 16, h = 16;
  Renderer renderer({.threads = 1});
  const glm::dvec2 ccw[3] = {{2.5, 2.5}, {2.5, 8.5}, {8.5, 2.5}};
  const auto expected = maskWhere(w, h, [](int x, int y) { return x >= 2 && y >= 2 && x + y + 1 < 11; });
  EXPECT_EQ(countDifferences(renderAlone(renderer, w, h, ccw), expected), 0);
}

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

// The pipeline's rejection before setup (snappedTriangleKept) must drop
// exactly the triangles setupSnappedTriangle drops: random snapped corners
// (tiny ones near pixel centres, degenerate ones, ones off screen, large
// ones), every cull mode, against what setup appends and against a brute
// force of its rule (non-zero area, facing, a pixel centre 256 px + 128
// inside the corners' extent in both axes).
TEST(SetupRejection, SnappedTriangleKeptIsWhatSetupAppends) {
  const raster::Viewport viewport{40, 24};
  std::mt19937 rng(11);
  std::uniform_int_distribution<std::int32_t> coarse(-20 * 256, 60 * 256), fine(-300, 300), pick(0, 3);
  int kept = 0, dropped = 0;
  for (int i = 0; i < 60000; ++i) {
    raster::SnappedVertex v[3];
    const std::int32_t cx = coarse(rng), cy = coarse(rng);
    const int kind = pick(rng);
    for (int k = 0; k < 3; ++k) {
      const std::int32_t spread = kind == 0 ? 1 : kind == 1 ? 8 : 64;  // sub-pixel, a pixel, large
      v[k] = {cx + fine(rng) * spread / 8, cy + fine(rng) * spread / 8, 1.0f, 0.5f};
    }
    if (kind == 3) v[2] = v[1];  // degenerate
    const std::int64_t area = (std::int64_t(v[1].x) - v[0].x) * (std::int64_t(v[2].y) - v[0].y) -
                              (std::int64_t(v[1].y) - v[0].y) * (std::int64_t(v[2].x) - v[0].x);
    const auto centreWithin = [](std::int32_t a, std::int32_t b, std::int32_t c, int size) {
      const std::int32_t lo = std::min({a, b, c}), hi = std::max({a, b, c});
      for (int p = 0; p < size; ++p) {
        if (256 * p + 128 >= lo && 256 * p + 128 <= hi) return true;
      }
      return false;
    };
    const bool someCentre = centreWithin(v[0].x, v[1].x, v[2].x, viewport.width) &&
                            centreWithin(v[0].y, v[1].y, v[2].y, viewport.height);
    for (raster::CullMode cull : {raster::CullMode::None, raster::CullMode::Back, raster::CullMode::Front}) {
      const bool facingKept = cull == raster::CullMode::None || (cull == raster::CullMode::Back) == (area < 0);
      const bool expected = area != 0 && facingKept && someCentre;
      raster::SetupChunk chunk;
      chunk.reset(0);
      const float* const varyings[3] = {nullptr, nullptr, nullptr};
      raster::setupSnappedTriangle(v, varyings, 0, viewport, cull, 0, chunk);
      const bool appended = chunk.triangles.size() == 1;
      ASSERT_EQ(raster::snappedTriangleKept(v[0], v[1], v[2], viewport, cull), appended) << i;
      ASSERT_EQ(appended, expected) << i;
      (appended ? kept : dropped) += 1;
    }
  }
  EXPECT_GT(kept, 10000);  // both outcomes well exercised
  EXPECT_GT(dropped, 10000);
}

}  // namespace
}  // namespace tessera::testing
