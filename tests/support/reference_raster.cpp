#include "tests/support/reference_raster.h"

#include <algorithm>
#include <cmath>

namespace tessera::testing {

glm::dvec2 windowFromNdc(glm::dvec2 posNdc, int width, int height) {
  return {(posNdc.x * 0.5 + 0.5) * width, (1.0 - (posNdc.y * 0.5 + 0.5)) * height};
}

glm::dvec2 ndcFromWindow(glm::dvec2 posWindow, int width, int height) {
  return {2.0 * posWindow.x / width - 1.0, 1.0 - 2.0 * posWindow.y / height};
}

std::int64_t snapToFixed(double windowCoordinate) {
  return std::llround(windowCoordinate * double(kRefSubpixelScale));
}

FixedPoint snapWindow(glm::dvec2 posWindow) { return {snapToFixed(posWindow.x), snapToFixed(posWindow.y)}; }

FixedPoint fixedFromClip(const glm::vec4& posClip, int width, int height) {
  const double w = posClip.w;
  return snapWindow(windowFromNdc({posClip.x / w, posClip.y / w}, width, height));
}

namespace {

// Edge function of directed edge p->q at point s: positive when s lies to the
// right of p->q as seen on a y-down screen (clockwise interior). 128-bit so
// that coordinates far in the guard band (|x| up to 2^60) cannot overflow.
__int128 edgeValue(const FixedPoint& p, const FixedPoint& q, std::int64_t sx, std::int64_t sy) {
  return __int128(q.x - p.x) * __int128(sy - p.y) - __int128(q.y - p.y) * __int128(sx - p.x);
}

// Top-left rule (D3D11.3 functional spec §3.4.6.1, Vulkan "Polygon
// Rasterization"), restated for an edge p->q of a triangle whose interior lies
// where edgeValue > 0 (clockwise on a y-down screen): walking clockwise, the
// top edge runs exactly horizontally to the right (dy == 0, dx > 0) and left
// edges run upwards (dy < 0). A centre exactly on such an edge is inside.
bool isTopLeft(const FixedPoint& p, const FixedPoint& q) {
  const std::int64_t dx = q.x - p.x, dy = q.y - p.y;
  return (dy == 0 && dx > 0) || dy < 0;
}

bool insideEdge(const FixedPoint& p, const FixedPoint& q, std::int64_t sx, std::int64_t sy) {
  const __int128 e = edgeValue(p, q, sx, sy);
  return e > 0 || (e == 0 && isTopLeft(p, q));
}

}  // namespace

__int128 doubleSignedAreaFixed(const FixedPoint& a, const FixedPoint& b, const FixedPoint& c) {
  return edgeValue(a, b, c.x, c.y);
}

bool coversPixelCentre(const FixedPoint& a, const FixedPoint& b, const FixedPoint& c, int px, int py) {
  const __int128 area = doubleSignedAreaFixed(a, b, c);
  if (area == 0) return false;
  // Orient clockwise on screen so that the interior is edgeValue > 0.
  const FixedPoint& b2 = area > 0 ? b : c;
  const FixedPoint& c2 = area > 0 ? c : b;
  // Pixel centre (px + 1/2, py + 1/2) in 1/256 units.
  const std::int64_t sx = std::int64_t(px) * kRefSubpixelScale + kRefSubpixelScale / 2;
  const std::int64_t sy = std::int64_t(py) * kRefSubpixelScale + kRefSubpixelScale / 2;
  return insideEdge(a, b2, sx, sy) && insideEdge(b2, c2, sx, sy) && insideEdge(c2, a, sx, sy);
}

std::vector<std::uint8_t> referenceCoverage(const FixedPoint& a, const FixedPoint& b, const FixedPoint& c,
                                            int width, int height) {
  std::vector<std::uint8_t> mask(std::size_t(width) * std::size_t(height), 0);
  // Restrict the scan to the bounding box (clamped), for speed only.
  auto toPixelLow = [](std::int64_t v) { return v / kRefSubpixelScale - 1; };
  auto toPixelHigh = [](std::int64_t v) { return v / kRefSubpixelScale + 1; };
  const std::int64_t x0 = std::max<std::int64_t>(0, toPixelLow(std::min({a.x, b.x, c.x})));
  const std::int64_t x1 = std::min<std::int64_t>(width - 1, toPixelHigh(std::max({a.x, b.x, c.x})));
  const std::int64_t y0 = std::max<std::int64_t>(0, toPixelLow(std::min({a.y, b.y, c.y})));
  const std::int64_t y1 = std::min<std::int64_t>(height - 1, toPixelHigh(std::max({a.y, b.y, c.y})));
  for (std::int64_t y = y0; y <= y1; ++y) {
    for (std::int64_t x = x0; x <= x1; ++x) {
      if (coversPixelCentre(a, b, c, int(x), int(y))) mask[std::size_t(y) * std::size_t(width) + std::size_t(x)] = 1;
    }
  }
  return mask;
}

int windingNumberStrict(std::span<const FixedPoint> ring, int px, int py) {
  const std::int64_t sx = std::int64_t(px) * kRefSubpixelScale + kRefSubpixelScale / 2;
  const std::int64_t sy = std::int64_t(py) * kRefSubpixelScale + kRefSubpixelScale / 2;
  int winding = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const FixedPoint& p = ring[i];
    const FixedPoint& q = ring[(i + 1) % ring.size()];
    const __int128 e = edgeValue(p, q, sx, sy);
    // On the segment itself: collinear and within its bounding box.
    if (e == 0 && sx >= std::min(p.x, q.x) && sx <= std::max(p.x, q.x) && sy >= std::min(p.y, q.y) &&
        sy <= std::max(p.y, q.y)) {
      return 0;
    }
    // Crossing-number rule with half-open y intervals (each crossing counted once).
    if (p.y <= sy && q.y > sy && e < 0) ++winding;
    if (p.y > sy && q.y <= sy && e > 0) --winding;
  }
  return winding;
}

double centreDistanceToSegment(glm::dvec2 p, glm::dvec2 q, int px, int py) {
  const glm::dvec2 s{px + 0.5, py + 0.5};
  const glm::dvec2 d = q - p;
  const double len2 = d.x * d.x + d.y * d.y;
  double t = len2 > 0 ? ((s.x - p.x) * d.x + (s.y - p.y) * d.y) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const glm::dvec2 r = p + t * d - s;
  return std::sqrt(r.x * r.x + r.y * r.y);
}

}  // namespace tessera::testing
