// Sliver and zero-area triangles in the pipeline (issue 8, stiff cases;
// docs/numerics.md): a fan of slivers of aspect ratio 1e6 (3900 pixels
// long, 1/256 pixel wide at the rim) and a fan of still thinner ones (1e-3
// pixel at the rim, most of which snap to zero area) covers each pixel of
// its outline exactly once and no other pixel (counted per fragment in the
// immediate order against an independent point-in-triangle test of the
// outline), with finite colour, depth and varyings within the vertices'
// range; exactly degenerate triangles draw nothing.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "raster/renderer.h"
#include "tests/support/raster_harness.h"
#include "tests/support/test_shaders.h"

namespace tessera::testing {
namespace {

using raster::Framebuffer;
using raster::Renderer;

constexpr int kW = 4096, kH = 64;

// The fan's outline: apex (2, 32), rim x = 3902 from y = 28.5 to 35.5
// (window coordinates, y down). No pixel centre (k + 0.5, j + 0.5) lies on
// its slanted edges: (j + 0.5 - 32) 3900 = -+3.5 (k + 0.5 - 2), times 4,
// is (2j - 63) 7800 = -+7 (2k - 3), even on the left and odd on the right;
// nor on the rim (x = 3902 is no centre's x). So the fill rule never
// decides the outline, and the point-in-triangle test below needs no ties.
constexpr double kApexX = 2.0, kApexY = 32.0, kRimX = 3902.0, kRimY0 = 28.5, kRimY1 = 35.5;

bool insideOutline(double x, double y) {
  if (x >= kRimX) return false;
  // Between the two slanted edges: |y - 32| < 31.5 (x - 2) / 3900.
  return std::abs(y - kApexY) < (kRimY1 - kApexY) * (x - kApexX) / (kRimX - kApexX);
}

// Fan triangles (apex, rim i, rim i+1), the rim split into `segments`
// equal steps; clip z and w vary along the fan so depth and the
// perspective-correct weights are exercised (w from 1 at the apex to 4 at
// the rim, z_ndc from -0.5 to 0.5); attr = 0 at the apex, 1 on the rim.
std::vector<AttrVertex<1>> sliverFan(int segments) {
  std::vector<AttrVertex<1>> v;
  auto vertex = [](double x, double y, double zNdc, float w, float attr) {
    glm::vec4 p = clipFromWindow({x, y}, kW, kH, float(zNdc));
    return AttrVertex<1>{p * w, {attr}};
  };
  const AttrVertex<1> apex = vertex(kApexX, kApexY, -0.5, 1.0f, 0.0f);
  for (int i = 0; i < segments; ++i) {
    const double y0 = kRimY0 + (kRimY1 - kRimY0) * double(i) / double(segments);
    const double y1 = kRimY0 + (kRimY1 - kRimY0) * double(i + 1) / double(segments);
    // Apex, then the rim downwards: clockwise on screen, a back face in
    // NDC; culling is off.
    v.push_back(apex);
    v.push_back(vertex(kRimX, y0, 0.5 - double(i) / double(segments), 4.0f, 1.0f));
    v.push_back(vertex(kRimX, y1, 0.5 - double(i + 1) / double(segments), 4.0f, 1.0f));
  }
  return v;
}

void expectWatertight(int segments, const std::string& label) {
  const std::vector<AttrVertex<1>> fan = sliverFan(segments);
  Renderer renderer({.threads = 2, .tileSize = 64});
  Framebuffer fb(kW, kH);
  fb.clear(glm::vec4(0.0f), 1.0f);
  PixelCounts counts(kW, kH);
  raster::RasterState state;
  state.cull = raster::CullMode::None;
  state.depth.func = raster::DepthFunc::Always;  // every fragment passes: each is counted
  drawList<1>(renderer, fb, state, fan, counts.shader<1>());
  EXPECT_EQ(counts.outOfBounds(), 0u) << label;
  int wrong = 0, inside = 0, nonFinite = 0, attrOut = 0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const bool in = insideOutline(x + 0.5, y + 0.5);
      inside += in ? 1 : 0;
      const std::uint32_t expected = in ? 1u : 0u;
      if (counts.at(x, y) != expected && wrong++ < 3) {
        ADD_FAILURE() << label << ": pixel " << x << "," << y << " covered " << counts.at(x, y) << " times, expected "
                      << expected;
      }
      const glm::vec4 c = fb.color(x, y);
      if (!(std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b) && std::isfinite(c.a) &&
            std::isfinite(fb.depth(x, y)))) {
        ++nonFinite;
      }
      // attr (blue) is a convex combination of 0 and 1, up to the float
      // rounding of the weights (a few ulps); depth of -0.5..0.5 NDC, i.e.
      // window 0.25..0.75.
      if (in && !(c.b >= -1e-6f && c.b <= 1.0f + 1e-6f && fb.depth(x, y) >= 0.25f - 1e-6f &&
                  fb.depth(x, y) <= 0.75f + 1e-6f)) {
        ++attrOut;
      }
    }
  }
  EXPECT_EQ(wrong, 0) << label;
  EXPECT_GT(inside, 10000) << label;  // the outline covers ~3900 * 7 / 2 = 13650 pixels
  EXPECT_EQ(nonFinite, 0) << label;
  EXPECT_EQ(attrOut, 0) << label;
}

// 7 pixels of rim in 1792 steps of 1/256 pixel (the snap grid): every
// sliver keeps its area; 3900 pixels long and 1/256 wide at the rim, aspect
// ratio (longest edge)^2 / (2 area) = 3900 * 256 = 1.0e6.
TEST(Slivers, FanOfAspect1e6CoversEachPixelExactlyOnce) { expectWatertight(7 * 256, "1/256-pixel rim steps"); }

// 7 pixels of rim in 7000 steps of 1e-3 pixel: after snapping to 1/256
// most slivers have zero area and are dropped, the others cover exactly
// what they must (the shared rim vertices snap identically).
TEST(Slivers, FanThinnerThanTheSnapGridCoversEachPixelExactlyOnce) { expectWatertight(7000, "1e-3-pixel rim steps"); }

// A point (three equal corners), collinear corners, two equal corners, and
// a triangle of area 1e-6 pixel^2 that snaps to zero: nothing is drawn,
// nothing is non-finite.
TEST(Slivers, ZeroAreaTrianglesDrawNothing) {
  const int w = 64, h = 48;
  auto at = [&](double x, double y) { return AttrVertex<1>{clipFromWindow({x, y}, w, h, 0.0f), {0.5f}}; };
  const std::vector<AttrVertex<1>> vertices = {
      at(10.5, 10.5), at(10.5, 10.5), at(10.5, 10.5),  // a point on a pixel centre
      at(2.0, 2.0),   at(30.0, 20.0), at(58.0, 38.0),  // collinear, through pixel centres' neighbourhood
      at(5.0, 40.0),  at(50.0, 8.0),  at(5.0, 40.0),   // two equal corners
      at(20.0, 20.0), at(40.0, 20.0), at(30.0, 20.0 + 1e-7),  // area 1e-6 pixel^2: zero after snapping
  };
  Renderer renderer({.threads = 1});
  Framebuffer fb(w, h);
  fb.clear(glm::vec4(0.0f), 1.0f);
  PixelCounts counts(w, h);
  raster::RasterState state;
  state.cull = raster::CullMode::None;
  drawList<1>(renderer, fb, state, vertices, counts.shader<1>());
  EXPECT_EQ(renderer.stats().trianglesRasterized, 0u);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      ASSERT_EQ(counts.at(x, y), 0u) << x << "," << y;
      ASSERT_EQ(fb.depth(x, y), 1.0f);
      ASSERT_EQ(fb.primitiveId(x, y), raster::kNoPrimitive);
    }
  }
}

}  // namespace
}  // namespace tessera::testing
