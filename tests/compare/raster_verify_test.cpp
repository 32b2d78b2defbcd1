// compare/raster_verify.h on hand-built triangles and drawn masks: dEQP's
// coverage classes at known pixels, missing and unexpected pixels, the weak
// allowance, the empty-image rule, the shared-edge rule (a crack on a shared
// edge fails; a folded edge is not shared), optional triangles, the subpixel grid's effect, the error
// picture's colours.
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "compare/image_compare.h"
#include "compare/raster_verify.h"

namespace tessera::compare {
namespace {

RasterTriangle triangle(double x0, double y0, double x1, double y1, double x2, double y2) {
  RasterTriangle t;
  t.x[0] = x0;
  t.y[0] = y0;
  t.x[1] = x1;
  t.y[1] = y1;
  t.x[2] = x2;
  t.y[2] = y2;
  return t;
}

Mask emptyMask(int width, int height) {
  return Mask{width, height, std::vector<std::uint8_t>(std::size_t(width) * std::size_t(height), 0)};
}

void draw(Mask& m, int x, int y, bool on = true) { m.covered[std::size_t(y) * std::size_t(m.width) + std::size_t(x)] = on; }

// The pixels whose centres lie strictly inside a triangle wound either way,
// the top-left rule left aside: what an exact rasterizer draws for a
// triangle whose edges pass through no centre.
Mask centresInside(const RasterTriangle& t, int width, int height, int shiftX = 0) {
  Mask m = emptyMask(width, height);
  const double area = (t.x[1] - t.x[0]) * (t.y[2] - t.y[0]) - (t.y[1] - t.y[0]) * (t.x[2] - t.x[0]);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const double cx = x + 0.5, cy = y + 0.5;
      bool inside = true;
      for (int k = 0; k < 3; ++k) {
        const int n = (k + 1) % 3;
        const double e = (t.x[n] - t.x[k]) * (cy - t.y[k]) - (t.y[n] - t.y[k]) * (cx - t.x[k]);
        inside = inside && e * area > 0;
      }
      const int sx = x + shiftX;
      if (inside && sx >= 0 && sx < width) draw(m, sx, y);
    }
  }
  return m;
}

// A triangle whose edges pass through no pixel centre (vertices on quarter
// positions off the centres' half-integers by 0.2 or more).
const RasterTriangle kBig = triangle(2.3, 1.7, 27.8, 4.2, 9.1, 21.6);

TEST(RasterCoverage, ClassesAtKnownPixels) {
  // A vertical edge at x = 2.5 through the centres of column 2, the
  // triangle to its right.
  const RasterTriangle t = triangle(2.5, 0.2, 2.5, 15.8, 12.0, 8.0);
  for (int bits : {4, 8}) {
    EXPECT_EQ(triangleCoverage(t, 2, 8, bits), Coverage::Partial) << bits;  // centre exactly on the edge
    EXPECT_EQ(triangleCoverage(t, 5, 8, bits), Coverage::Full) << bits;     // 2.5 px inside every edge
    EXPECT_EQ(triangleCoverage(t, 0, 8, bits), Coverage::None) << bits;     // 2 px outside
    EXPECT_EQ(triangleCoverage(t, 20, 8, bits), Coverage::None) << bits;    // outside the box
  }
  // Either winding gives the same classes.
  const RasterTriangle reversed = triangle(2.5, 0.2, 12.0, 8.0, 2.5, 15.8);
  EXPECT_EQ(triangleCoverage(reversed, 2, 8, 8), Coverage::Partial);
  EXPECT_EQ(triangleCoverage(reversed, 5, 8, 8), Coverage::Full);
  EXPECT_EQ(triangleCoverage(reversed, 0, 8, 8), Coverage::None);
}

// The grid matters: an edge at x = 3.53 passes 0.03 px right of column 3's
// centres. At 8 bits that is 7.7 subpixels, beyond the 5-subpixel hit box:
// NONE. At 4 bits it is half a subpixel, inside the 3-subpixel fuzz box:
// PARTIAL (a 4-bit GPU may snap the edge onto the centre).
TEST(RasterCoverage, CoarserGridsWidenThePartialBand) {
  const RasterTriangle t = triangle(3.53, 0.3, 3.53, 15.7, 12.0, 8.0);
  EXPECT_EQ(triangleCoverage(t, 3, 8, 8), Coverage::None);
  EXPECT_EQ(triangleCoverage(t, 3, 8, 4), Coverage::Partial);
  // And 0.3 px inside: FULL at 8 bits (77 subpixels), PARTIAL nowhere.
  const RasterTriangle u = triangle(3.2, 0.3, 3.2, 15.7, 12.0, 8.0);
  EXPECT_EQ(triangleCoverage(u, 3, 8, 8), Coverage::Full);
  EXPECT_EQ(triangleCoverage(u, 3, 8, 4), Coverage::Full);
}

TEST(RasterVerify, ExactDrawingPassesStrict) {
  const std::vector<RasterTriangle> tris{kBig};
  const Mask drawn = centresInside(kBig, 32, 24);
  const RasterVerifyResult r = verifyRasterization(tris, drawn, 8, RasterVerifyMode::Strict);
  EXPECT_TRUE(r.passed);
  EXPECT_EQ(r.missing, 0u);
  EXPECT_EQ(r.unexpected, 0u);
  EXPECT_GT(r.fullPixels, 100u);
  EXPECT_GT(r.partialPixels, 0u);
  EXPECT_EQ(r.width, 32);
  EXPECT_FALSE(r.referenceEmpty);
  EXPECT_FALSE(r.resultEmpty);
}

TEST(RasterVerify, ADrawnPixelOutsideEveryTriangleIsUnexpected) {
  const std::vector<RasterTriangle> tris{kBig};
  Mask drawn = centresInside(kBig, 32, 24);
  draw(drawn, 30, 22);
  const RasterVerifyResult r = verifyRasterization(tris, drawn, 8, RasterVerifyMode::Strict);
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.unexpected, 1u);
  EXPECT_EQ(r.missing, 0u);
  ASSERT_EQ(r.failing.size(), 1u);
  EXPECT_EQ(r.failing[0].x, 30);
  EXPECT_EQ(r.failing[0].y, 22);
  EXPECT_EQ(r.failing[0].kind, RasterPixelError::Kind::Unexpected);
  // Weak allows it.
  EXPECT_TRUE(verifyRasterization(tris, drawn, 8, RasterVerifyMode::Weak).passed);
}

TEST(RasterVerify, AnUndrawnInteriorPixelIsMissing) {
  const std::vector<RasterTriangle> tris{kBig};
  Mask drawn = centresInside(kBig, 32, 24);
  ASSERT_EQ(triangleCoverage(kBig, 10, 8, 8), Coverage::Full);
  draw(drawn, 10, 8, false);
  const RasterVerifyResult r = verifyRasterization(tris, drawn, 8, RasterVerifyMode::Strict);
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.missing, 1u);
  EXPECT_EQ(r.unexpected, 0u);
  ASSERT_EQ(r.failing.size(), 1u);
  EXPECT_EQ(r.failing[0].kind, RasterPixelError::Kind::Missing);
  EXPECT_EQ(r.failing[0].x, 10);
  EXPECT_EQ(r.failing[0].y, 8);
}

TEST(RasterVerify, PartialPixelsMayGoEitherWay) {
  const std::vector<RasterTriangle> tris{kBig};
  Mask drawn = centresInside(kBig, 32, 24);
  const RasterVerifyResult exact = verifyRasterization(tris, drawn, 8, RasterVerifyMode::Strict);
  // Flip every PARTIAL pixel: still no error.
  std::size_t flipped = 0;
  for (std::size_t p = 0; p < exact.coverage.size(); ++p) {
    if (exact.coverage[p] == Coverage::Partial) {
      drawn.covered[p] = !drawn.covered[p];
      ++flipped;
    }
  }
  ASSERT_GT(flipped, 0u);
  EXPECT_TRUE(verifyRasterization(tris, drawn, 8, RasterVerifyMode::Strict).passed);
}

TEST(RasterVerify, WeakAllowsTenBadPixelsNotEleven) {
  const std::vector<RasterTriangle> tris{kBig};
  Mask drawn = centresInside(kBig, 32, 24);
  for (int x = 20; x < 30; ++x) draw(drawn, x, 22);  // ten unexpected pixels along the bottom
  const RasterVerifyResult ten = verifyRasterization(tris, drawn, 8, RasterVerifyMode::Weak);
  EXPECT_EQ(ten.unexpected, 10u);
  EXPECT_TRUE(ten.passed);
  EXPECT_EQ(ten.allowance(), kWeakAllowance);
  draw(drawn, 10, 8, false);  // and one missing
  const RasterVerifyResult eleven = verifyRasterization(tris, drawn, 8, RasterVerifyMode::Weak);
  EXPECT_EQ(eleven.missing + eleven.unexpected, 11u);
  EXPECT_FALSE(eleven.passed);
}

// A drawing shifted one pixel right (a wrong pixel-centre convention):
// unexpected pixels along the right edges, missing along the left.
TEST(RasterVerify, AMaskShiftedByOnePixelFailsWeak) {
  const std::vector<RasterTriangle> tris{kBig};
  const Mask shifted = centresInside(kBig, 32, 24, 1);
  const RasterVerifyResult r = verifyRasterization(tris, shifted, 4, RasterVerifyMode::Weak);
  EXPECT_FALSE(r.passed);
  EXPECT_GT(r.missing, 0u);
  EXPECT_GT(r.unexpected, 0u);
  EXPECT_GT(r.missing + r.unexpected, kWeakAllowance);
}

// dEQP's emptiness rule: a drawing where the reference is empty fails even
// when the one pixel is within the weak allowance, and so does drawing
// nothing where something is due.
TEST(RasterVerify, EmptyAgainstNonEmptyFailsWhateverTheCounts) {
  Mask one = emptyMask(16, 16);
  draw(one, 3, 3);
  const RasterVerifyResult r = verifyRasterization({}, one, 8, RasterVerifyMode::Weak);
  EXPECT_EQ(r.unexpected, 1u);
  EXPECT_TRUE(r.referenceEmpty);
  EXPECT_FALSE(r.resultEmpty);
  EXPECT_FALSE(r.passed);
  // A triangle with PARTIAL pixels only (a sliver along a row of centres),
  // nothing drawn: no missing pixel, and still a failure.
  const std::vector<RasterTriangle> sliver{triangle(1.0, 4.5, 14.0, 4.5, 7.0, 4.52)};
  const RasterVerifyResult s = verifyRasterization(sliver, emptyMask(16, 16), 8, RasterVerifyMode::Weak);
  EXPECT_EQ(s.fullPixels, 0u);
  EXPECT_GT(s.partialPixels, 0u);
  EXPECT_EQ(s.missing, 0u);
  EXPECT_FALSE(s.passed);
  EXPECT_TRUE(verifyRasterization({}, emptyMask(16, 16), 8, RasterVerifyMode::Strict).passed);
}

// Two triangles split a 16 x 16 square along the diagonal through the
// centres (k + 1/2, k + 1/2). Those centres lie on both triangles' shared
// edge: PARTIAL for each, but one of the two must draw them. A rasterizer
// that gives edge centres to neither (a crack) leaves the 14 diagonal
// pixels near no other edge missing; the top-left rule draws them.
TEST(RasterVerify, ACrackOnASharedEdgeFails) {
  std::vector<RasterTriangle> tris{triangle(2, 2, 18, 2, 18, 18), triangle(2, 2, 18, 18, 2, 18)};
  markSharedEdges(tris);
  EXPECT_FALSE(tris[0].sharedEdge[0]);
  EXPECT_FALSE(tris[0].sharedEdge[1]);
  EXPECT_TRUE(tris[0].sharedEdge[2]);  // (18, 18) -> (2, 2)
  EXPECT_TRUE(tris[1].sharedEdge[0]);  // (2, 2) -> (18, 18)
  EXPECT_FALSE(tris[1].sharedEdge[1]);
  Mask cracked = emptyMask(20, 20), whole = emptyMask(20, 20);
  for (int y = 2; y < 18; ++y) {
    for (int x = 2; x < 18; ++x) {
      draw(whole, x, y);
      if (x != y) draw(cracked, x, y);
    }
  }
  const RasterVerifyResult crack = verifyRasterization(tris, cracked, 8, RasterVerifyMode::Weak);
  EXPECT_EQ(crack.sharedEdgePixels, 14u);
  EXPECT_EQ(crack.missing, 14u);
  EXPECT_EQ(crack.unexpected, 0u);
  EXPECT_FALSE(crack.passed);
  for (const RasterPixelError& e : crack.failing) EXPECT_EQ(e.x, e.y);
  EXPECT_TRUE(verifyRasterization(tris, whole, 8, RasterVerifyMode::Strict).passed);
  // Without the shared edges marked the diagonal is PARTIAL and the crack passes.
  std::vector<RasterTriangle> unmarked{triangle(2, 2, 18, 2, 18, 18), triangle(2, 2, 18, 18, 2, 18)};
  EXPECT_TRUE(verifyRasterization(unmarked, cracked, 8, RasterVerifyMode::Strict).passed);
}

TEST(RasterVerify, OptionalTrianglesAreNeverMissingAndShareNoEdge) {
  std::vector<RasterTriangle> tris{triangle(2, 2, 18, 2, 18, 18), triangle(2, 2, 18, 18, 2, 18)};
  tris[1].required = false;
  markSharedEdges(tris);
  EXPECT_FALSE(tris[0].sharedEdge[2]);
  EXPECT_FALSE(tris[1].sharedEdge[0]);
  Mask firstOnly = emptyMask(20, 20);
  for (int y = 2; y < 18; ++y) {
    for (int x = 2; x < 18; ++x) {
      if (x > y) draw(firstOnly, x, y);  // the first triangle, its diagonal left out
    }
  }
  const RasterVerifyResult r = verifyRasterization(tris, firstOnly, 8, RasterVerifyMode::Strict);
  EXPECT_EQ(r.missing, 0u);
  EXPECT_TRUE(r.passed);
  // Required, the second triangle's interior is missing.
  tris[1].required = true;
  EXPECT_GT(verifyRasterization(tris, firstOnly, 8, RasterVerifyMode::Strict).missing, 50u);
}

// A fold: two triangles on the same side of their common edge (2, 2) ->
// (18, 3), as a cube's front and back face meet at its silhouette with
// culling off (random.s42.0012: triangles 1737 and 1738). The edge's line
// is y = 2 + (x - 2) / 16: at x = 10.5 it is at 2.53125, so the centre
// (10.5, 2.5) of pixel (10, 2) lies 1/32 px beyond it, outside both
// triangles (their third vertices lie below it, far from the pixel), and
// (10.5, 3.5) of pixel (10, 3) 0.97 px inside both. At 2 subpixel bits the
// +-3-subpixel box is +-3/4 px, so pixel (10, 2) is PARTIAL for each
// triangle, near only their common edge: marked as shared, the rule would
// make it FULL ("one of the two must draw it"), and a rasterizer drawing
// the exact centres would miss it.
TEST(RasterVerify, AFoldedEdgeIsNotShared) {
  std::vector<RasterTriangle> tris{triangle(2, 2, 18, 3, 10, 14), triangle(18, 3, 2, 2, 6, 12)};
  markSharedEdges(tris);
  for (const RasterTriangle& t : tris) {
    for (bool shared : t.sharedEdge) EXPECT_FALSE(shared);
  }
  // The same edge with the second triangle on its other side is shared.
  std::vector<RasterTriangle> split{triangle(2, 2, 18, 3, 10, 14), triangle(18, 3, 2, 2, 10, -10)};
  markSharedEdges(split);
  EXPECT_TRUE(split[0].sharedEdge[0]);
  EXPECT_TRUE(split[1].sharedEdge[0]);

  // The centres inside either triangle: what an exact rasterizer draws.
  Mask drawn = emptyMask(20, 16);
  for (const RasterTriangle& t : tris) {
    const Mask m = centresInside(t, 20, 16);
    for (std::size_t p = 0; p < m.covered.size(); ++p) drawn.covered[p] = drawn.covered[p] || m.covered[p];
  }
  ASSERT_FALSE(drawn.covered[2 * 20 + 10]);  // (10, 2): beyond the edge
  ASSERT_TRUE(drawn.covered[3 * 20 + 10]);   // (10, 3): inside
  EXPECT_EQ(triangleCoverage(tris[0], 10, 2, 2), Coverage::Partial);
  EXPECT_EQ(triangleCoverage(tris[1], 10, 2, 2), Coverage::Partial);
  const RasterVerifyResult coarse = verifyRasterization(tris, drawn, 2, RasterVerifyMode::Strict);
  EXPECT_EQ(coarse.coverage[2 * 20 + 10], Coverage::Partial);
  EXPECT_EQ(coarse.sharedEdgePixels, 0u);
  EXPECT_EQ(coarse.missing, 0u);
  EXPECT_TRUE(coarse.passed);
  EXPECT_TRUE(verifyRasterization(tris, drawn, 8, RasterVerifyMode::Strict).passed);
}

TEST(RasterVerify, SharedEdgesNeedTheSameEndPoints) {
  // The second triangle's edge ends 1e-9 px away: not shared.
  std::vector<RasterTriangle> tris{triangle(2, 2, 18, 2, 18, 18), triangle(2, 2, 18, 18 + 1e-9, 2, 18)};
  markSharedEdges(tris);
  for (const RasterTriangle& t : tris) {
    for (bool shared : t.sharedEdge) EXPECT_FALSE(shared);
  }
}

TEST(RasterVerify, ErrorImageUsesDeqpColours) {
  const std::vector<RasterTriangle> tris{kBig};
  Mask drawn = centresInside(kBig, 32, 24);
  draw(drawn, 10, 8, false);  // missing
  draw(drawn, 30, 22);        // unexpected
  const RasterVerifyResult r = verifyRasterization(tris, drawn, 8, RasterVerifyMode::Strict);
  const Rgb8Image image = rasterErrorImage(r, drawn);
  ASSERT_EQ(image.width, 32);
  ASSERT_EQ(image.height, 24);
  EXPECT_EQ(image.at(10, 8), kRasterMissingColor);
  EXPECT_EQ(image.at(30, 22), kRasterUnexpectedColor);
  EXPECT_EQ(image.at(12, 8), kRasterFullDrawnColor);
  EXPECT_EQ(image.at(0, 23), kRasterNothingColor);
  std::size_t partial = 0;
  for (std::size_t p = 0; p < r.coverage.size(); ++p) {
    if (r.coverage[p] == Coverage::Partial) {
      ++partial;
      EXPECT_EQ(image.pixels[p], kRasterPartialColor);
    }
  }
  EXPECT_EQ(partial, r.partialPixels);
}

TEST(RasterVerify, DrawnMaskIsEveryIdButNone) {
  IdImage ids{3, 1, {0u, kNoId, 7u}};
  const Mask m = drawnMask(ids);
  EXPECT_EQ(m.covered, (std::vector<std::uint8_t>{1, 0, 1}));
  EXPECT_EQ(m.width, 3);
}

TEST(RasterVerify, RefusesBadSubpixelBitsAndMasks) {
  const std::vector<RasterTriangle> tris{kBig};
  EXPECT_THROW(verifyRasterization(tris, emptyMask(8, 8), 17, RasterVerifyMode::Strict), CompareError);
  EXPECT_THROW(verifyRasterization(tris, emptyMask(8, 8), -1, RasterVerifyMode::Strict), CompareError);
  EXPECT_THROW(verifyRasterization(tris, Mask{}, 8, RasterVerifyMode::Strict), CompareError);
  EXPECT_THROW(triangleCoverage(kBig, 0, 0, 17), CompareError);
  EXPECT_EQ(rasterVerifyModeName(RasterVerifyMode::Weak), "weak");
}

}  // namespace
}  // namespace tessera::compare
