// The fill rule of triangle setup's edge functions (raster/setup.h):
// meshes whose triangles share edges cover every pixel exactly once
// (watertight), and the top-left rule on hand-derived triangles, observed
// through Renderer::draw and checked against the reference rasterizer.
#include <cmath>
#include <cstdint>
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

}  // namespace
}  // namespace tessera::testing
