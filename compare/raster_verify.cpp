// raster_verify.cpp — dEQP's triangle rasterization check; see raster_verify.h.
// Each rule below restates the definition of VK-GL-CTS
// framework/common/tcuRasterizationVerifier.cpp that it follows (read to
// learn the definitions; the code is Tessera's own), computed in double and
// exact integers where dEQP uses float.
#include "compare/raster_verify.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <tuple>

namespace tessera::compare {

namespace {

// Subpixel coordinates reach 2^15 pixels (the guard band, raster/clip.h)
// times 2^16 subpixels: differences up to 2^32, so their products need more
// than 64 bits.
using Wide = __int128;

struct SubpixelPoint {
  std::int64_t x, y;
};

// (b - a) x (c - a): > 0 when c lies to the left of a -> b in a frame where
// a positive-area triangle is wound that way.
Wide cross(const SubpixelPoint& a, const SubpixelPoint& b, const SubpixelPoint& c) {
  return Wide(b.x - a.x) * Wide(c.y - a.y) - Wide(b.y - a.y) * Wide(c.x - a.x);
}

// dEQP's lineLineIntersect: the segments meet unless one segment's end
// points lie strictly on one side of the other's line. (So two collinear
// segments "meet" even when they are apart, as in dEQP: the rule errs
// towards PARTIAL.)
bool segmentsMeet(const SubpixelPoint& a, const SubpixelPoint& b, const SubpixelPoint& c, const SubpixelPoint& d) {
  const Wide c1 = cross(a, b, c), c2 = cross(a, b, d);
  if ((c1 < 0 && c2 < 0) || (c1 > 0 && c2 > 0)) return false;
  const Wide c3 = cross(c, d, a), c4 = cross(c, d, b);
  return !((c3 < 0 && c4 < 0) || (c3 > 0 && c4 > 0));
}

void checkSubpixelBits(int subpixelBits) {
  if (subpixelBits < kMinVerifySubpixelBits || subpixelBits > kMaxVerifySubpixelBits) {
    throw CompareError("subpixel bits " + std::to_string(subpixelBits) + " outside " +
                       std::to_string(kMinVerifySubpixelBits) + ".." + std::to_string(kMaxVerifySubpixelBits));
  }
}

// dEQP's pixelNearLineSegment: the pixel centre within 1.414 pixels
// (twice the half-diagonal) of the segment's line, and no farther from
// either end than the segment's length plus 1.414.
bool pixelNearSegment(int px, int py, double x0, double y0, double x1, double y1) {
  const double cx = px + 0.5, cy = py + 0.5;
  const double lx = x1 - x0, ly = y1 - y0;
  const double c = lx * (cy - y0) - ly * (cx - x0);
  const double lengthSquared = lx * lx + ly * ly;
  if (c * c > 2.0 * lengthSquared) return false;
  const double reach = std::sqrt(lengthSquared) + 1.414;
  return std::hypot(cx - x0, cy - y0) <= reach && std::hypot(cx - x1, cy - y1) <= reach;
}

// dEQP's pixelOnlyOnASharedEdge: the pixel is near exactly one edge of the
// triangle, and that edge is shared.
bool pixelOnlyOnASharedEdge(const RasterTriangle& t, int px, int py) {
  if (!t.sharedEdge[0] && !t.sharedEdge[1] && !t.sharedEdge[2]) return false;
  int nearCount = 0, nearEdge = -1;
  for (int k = 0; k < 3; ++k) {
    const int n = (k + 1) % 3;
    if (pixelNearSegment(px, py, t.x[k], t.y[k], t.x[n], t.y[n])) {
      ++nearCount;
      nearEdge = k;
    }
  }
  return nearCount == 1 && t.sharedEdge[nearEdge];
}

}  // namespace

std::string_view rasterVerifyModeName(RasterVerifyMode mode) {
  return mode == RasterVerifyMode::Weak ? "weak" : "strict";
}

Coverage triangleCoverage(const RasterTriangle& t, int px, int py, int subpixelBits) {
  checkSubpixelBits(subpixelBits);
  // Wound so that the signed area is positive: inside every edge k -> k+1
  // the cross product is >= 0 (dEQP orders its vertices the same way).
  double vx[3] = {t.x[0], t.x[1], t.x[2]}, vy[3] = {t.y[0], t.y[1], t.y[2]};
  if (!((vx[1] - vx[0]) * (vy[2] - vy[0]) - (vy[1] - vy[0]) * (vx[2] - vx[0]) > 0)) {
    std::swap(vx[1], vx[2]);
    std::swap(vy[1], vy[2]);
  }

  // 1. The bounding box, widened by a pixel: outside it, NONE.
  const double minX = std::min({vx[0], vx[1], vx[2]}), maxX = std::max({vx[0], vx[1], vx[2]});
  const double minY = std::min({vy[0], vy[1], vy[2]}), maxY = std::max({vy[0], vy[1], vy[2]});
  if (px > maxX + 1 || py > maxY + 1 || px < minX - 1 || py < minY - 1) return Coverage::None;

  // 2. The broad test, in subpixel units: the pixel centre more than 5
  // subpixels (dEQP's pixelHitBoxSize, ceil(6 sqrt(2) / 2): a 3-subpixel
  // fuzz box's half-diagonal, doubled) outside some edge is NONE; at least
  // that far inside every edge, FULL.
  const double scale = std::ldexp(1.0, subpixelBits);
  const double cx = px * scale + scale / 2, cy = py * scale + scale / 2;
  constexpr double kHitBox = 5.0;
  bool insideAll = true;
  for (int k = 0; k < 3; ++k) {
    const int n = (k + 1) % 3;
    const double ex = (vx[n] - vx[k]) * scale, ey = (vy[n] - vy[k]) * scale;
    const double c = ex * (cy - vy[k] * scale) - ey * (cx - vx[k] * scale);
    const double limit = kHitBox * kHitBox * (ex * ex + ey * ey);
    if (c < 0 && c * c > limit) return Coverage::None;
    if (c < 0 || c * c < limit) insideAll = false;
  }
  if (insideAll) return Coverage::Full;

  // 3. The exact test. A box of +-3 subpixels around the pixel centre (the
  // fuzz dEQP allows for accumulated rounding); every vertex snapped both
  // down and up on the subpixel grid. If any edge, with any of the 4 x 4
  // roundings of its end points, meets a side of the box: PARTIAL.
  const std::int64_t half = (std::int64_t(1) << subpixelBits) / 2;
  const std::int64_t ccx = std::int64_t(px) * (std::int64_t(1) << subpixelBits) + half;
  const std::int64_t ccy = std::int64_t(py) * (std::int64_t(1) << subpixelBits) + half;
  const SubpixelPoint box[4] = {{ccx - 3, ccy - 3}, {ccx + 3, ccy - 3}, {ccx + 3, ccy + 3}, {ccx - 3, ccy + 3}};
  SubpixelPoint down[3], up[3];
  for (int k = 0; k < 3; ++k) {
    down[k] = {std::int64_t(std::floor(vx[k] * scale)), std::int64_t(std::floor(vy[k] * scale))};
    up[k] = {std::int64_t(std::ceil(vx[k] * scale)), std::int64_t(std::ceil(vy[k] * scale))};
  }
  for (int k = 0; k < 3; ++k) {
    const int n = (k + 1) % 3;
    for (int s = 0; s < 4; ++s) {
      const SubpixelPoint start{(s & 1) ? down[k].x : up[k].x, (s & 2) ? down[k].y : up[k].y};
      for (int e = 0; e < 4; ++e) {
        const SubpixelPoint end{(e & 1) ? down[n].x : up[n].x, (e & 2) ? down[n].y : up[n].y};
        for (int side = 0; side < 4; ++side) {
          if (segmentsMeet(start, end, box[side], box[(side + 1) % 4])) return Coverage::Partial;
        }
      }
    }
  }
  // No rounding of any edge crosses the box: it lies wholly inside or wholly
  // outside. One corner against the edges snapped down decides.
  for (int k = 0; k < 3; ++k) {
    if (cross(down[k], down[(k + 1) % 3], box[0]) < 0) return Coverage::None;
  }
  return Coverage::Full;
}

namespace {

// Which side of the line a -> b point c lies on: +1 left, -1 right, 0 on it
// or too near it to tell in double. The products are rounded, so a
// determinant within 1e-15 of their magnitudes (Shewchuk's orient2d filter
// bound is 3.3e-16 of it) has no certain sign; such a vertex is taken to be
// on the line. Only ever makes the shared-edge rule fire less (below).
int sideOfLine(double ax, double ay, double bx, double by, double cx, double cy) {
  const double left = (bx - ax) * (cy - ay), right = (by - ay) * (cx - ax);
  const double det = left - right;
  const double bound = 1e-15 * (std::abs(left) + std::abs(right));
  return det > bound ? 1 : det < -bound ? -1 : 0;
}

}  // namespace

void markSharedEdges(std::span<RasterTriangle> triangles) {
  struct EdgeKey {
    double ax, ay, bx, by;  // end points, the lexicographically smaller first
    std::size_t triangle;
    int edge;
    int side;  // where the triangle's third vertex lies against a -> b (sideOfLine)
    auto points() const { return std::tie(ax, ay, bx, by); }
  };
  std::vector<EdgeKey> keys;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    RasterTriangle& t = triangles[i];
    for (int k = 0; k < 3; ++k) {
      t.sharedEdge[k] = false;
      if (!t.required) continue;
      const int n = (k + 1) % 3, third = (k + 2) % 3;
      double ax = t.x[k], ay = t.y[k], bx = t.x[n], by = t.y[n];
      if (ax == bx && ay == by) continue;  // no edge
      if (std::tie(bx, by) < std::tie(ax, ay)) {
        std::swap(ax, bx);
        std::swap(ay, by);
      }
      keys.push_back({ax, ay, bx, by, i, k, sideOfLine(ax, ay, bx, by, t.x[third], t.y[third])});
    }
  }
  std::sort(keys.begin(), keys.end(), [](const EdgeKey& a, const EdgeKey& b) { return a.points() < b.points(); });
  // The rule's premise (raster_verify.h): two triangles on opposite sides of
  // the edge, as the two halves of a quad split along its diagonal, the only
  // edges dEQP marks (tcuRasterizationVerifier.cpp: a wide line's two
  // triangles, sharedEdge on the diagonal). Two on the same side, a mesh
  // folded over the edge (a cube's silhouette with culling off: a front and
  // a back face), cover the same side of it, and a centre just beyond it
  // belongs to neither, so their common edge is not marked.
  for (std::size_t first = 0; first < keys.size();) {
    std::size_t last = first + 1;
    bool left = keys[first].side > 0, right = keys[first].side < 0;
    while (last < keys.size() && keys[last].points() == keys[first].points()) {
      left = left || keys[last].side > 0;
      right = right || keys[last].side < 0;
      ++last;
    }
    if (left && right) {
      for (std::size_t j = first; j < last; ++j) {
        if (keys[j].side != 0) triangles[keys[j].triangle].sharedEdge[keys[j].edge] = true;
      }
    }
    first = last;
  }
}

Mask drawnMask(const IdImage& ids) {
  Mask mask{ids.width, ids.height, std::vector<std::uint8_t>(ids.ids.size())};
  for (std::size_t i = 0; i < ids.ids.size(); ++i) mask.covered[i] = ids.ids[i] != kNoId ? 1 : 0;
  return mask;
}

RasterVerifyResult verifyRasterization(std::span<const RasterTriangle> triangles, const Mask& drawn,
                                       int subpixelBits, RasterVerifyMode mode) {
  checkSubpixelBits(subpixelBits);
  const int width = drawn.width, height = drawn.height;
  if (width <= 0 || height <= 0 || drawn.covered.size() != std::size_t(width) * std::size_t(height)) {
    throw CompareError("the drawn mask is empty or not " + std::to_string(width) + "x" + std::to_string(height));
  }
  RasterVerifyResult r;
  r.width = width;
  r.height = height;
  r.subpixelBits = subpixelBits;
  r.mode = mode;
  const std::size_t pixels = std::size_t(width) * std::size_t(height);
  r.coverage.assign(pixels, Coverage::None);
  // Per pixel, how many required triangles reach it PARTIALly with the
  // pixel near only a shared edge of theirs (capped at 2).
  std::vector<std::uint8_t> onSharedEdge(pixels, 0);

  // The coverage map: the most any triangle gives each pixel. dEQP's
  // shared-edge rule: a PARTIAL pixel near only a shared edge of its
  // triangle is FULL when another triangle reaches it with the pixel near
  // only a shared edge of that one too: one of the two must draw it, or
  // the mesh has a crack.
  for (const RasterTriangle& t : triangles) {
    // dEQP's getTriangleAABB: floor of the smallest, ceil of the largest
    // coordinate, clamped to the image (in double first: clipped triangles
    // reach far outside it).
    auto clamped = [](double v, int hi) { return int(std::clamp(v, -1.0, double(hi))); };
    const int x0 = std::max(0, clamped(std::floor(std::min({t.x[0], t.x[1], t.x[2]})), width));
    const int x1 = std::min(width - 1, clamped(std::ceil(std::max({t.x[0], t.x[1], t.x[2]})), width));
    const int y0 = std::max(0, clamped(std::floor(std::min({t.y[0], t.y[1], t.y[2]})), height));
    const int y1 = std::min(height - 1, clamped(std::ceil(std::max({t.y[0], t.y[1], t.y[2]})), height));
    for (int y = y0; y <= y1; ++y) {
      for (int x = x0; x <= x1; ++x) {
        const std::size_t p = std::size_t(y) * std::size_t(width) + std::size_t(x);
        if (r.coverage[p] == Coverage::Full) continue;
        const Coverage c = triangleCoverage(t, x, y, subpixelBits);
        if (c == Coverage::None) continue;
        if (c == Coverage::Full && t.required) {
          r.coverage[p] = Coverage::Full;
          continue;
        }
        r.coverage[p] = Coverage::Partial;
        if (c == Coverage::Partial && t.required && onSharedEdge[p] < 2 && pixelOnlyOnASharedEdge(t, x, y)) {
          ++onSharedEdge[p];
        }
      }
    }
  }
  for (std::size_t p = 0; p < pixels; ++p) {
    if (r.coverage[p] == Coverage::Partial && onSharedEdge[p] >= 2) {
      r.coverage[p] = Coverage::Full;
      ++r.sharedEdgePixels;
    }
  }

  // The pixels against it: NONE and drawn is unexpected, FULL and not drawn
  // is missing, PARTIAL is either.
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const std::size_t p = std::size_t(y) * std::size_t(width) + std::size_t(x);
      const bool isDrawn = drawn.covered[p] != 0;
      r.drawnPixels += isDrawn;
      switch (r.coverage[p]) {
        case Coverage::None:
          if (isDrawn) {
            ++r.unexpected;
            r.failing.push_back({x, y, RasterPixelError::Kind::Unexpected});
          }
          break;
        case Coverage::Partial:
          ++r.partialPixels;
          break;
        case Coverage::Full:
          ++r.fullPixels;
          if (!isDrawn) {
            ++r.missing;
            r.failing.push_back({x, y, RasterPixelError::Kind::Missing});
          }
          break;
      }
    }
  }
  r.referenceEmpty = r.fullPixels + r.partialPixels == 0;
  r.resultEmpty = r.drawnPixels == 0;
  // dEQP also fails an image that is empty where the reference is not, or
  // the other way round, whatever the counts.
  r.passed = r.missing + r.unexpected <= r.allowance() && r.referenceEmpty == r.resultEmpty;
  return r;
}

Rgb8Image rasterErrorImage(const RasterVerifyResult& result, const Mask& drawn) {
  Rgb8Image image{result.width, result.height, std::vector<Rgb8>(result.coverage.size(), kRasterNothingColor)};
  for (std::size_t p = 0; p < result.coverage.size(); ++p) {
    const bool isDrawn = drawn.covered[p] != 0;
    switch (result.coverage[p]) {
      case Coverage::None: image.pixels[p] = isDrawn ? kRasterUnexpectedColor : kRasterNothingColor; break;
      case Coverage::Partial: image.pixels[p] = kRasterPartialColor; break;
      case Coverage::Full: image.pixels[p] = isDrawn ? kRasterFullDrawnColor : kRasterMissingColor; break;
    }
  }
  return image;
}

}  // namespace tessera::compare
