// reference_raster.h — an independent coverage oracle for the raster tests.
//
// Window-space triangles (double-precision viewport transform of issue 2,
// snapped to 8 sub-pixel bits with std::llround) -> per-pixel coverage of
// pixel centres under the top-left fill rule in y-down window coordinates,
// decided with exact 128-bit integer edge functions.
// Does not: share any code with raster/ (written from the rule's statement),
// interpolate attributes, or test depth.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

namespace tessera::testing {

// Sub-pixel precision of issue 2: window coordinates carry 8 fractional bits.
inline constexpr int kRefSubpixelBits = 8;
inline constexpr std::int64_t kRefSubpixelScale = std::int64_t(1) << kRefSubpixelBits;

// A snapped window position: window coordinate times 256, y down.
struct FixedPoint {
  std::int64_t x, y;
};

// Issue 2's viewport: x_win = (x_ndc*0.5+0.5)*W, y_win = (1-(y_ndc*0.5+0.5))*H.
glm::dvec2 windowFromNdc(glm::dvec2 posNdc, int width, int height);
// NDC of a window position (inverse of windowFromNdc), used to place test
// vertices at chosen window coordinates.
glm::dvec2 ndcFromWindow(glm::dvec2 posWindow, int width, int height);

// Round to nearest on the 1/256 grid (std::llround: ties away from zero).
std::int64_t snapToFixed(double windowCoordinate);
FixedPoint snapWindow(glm::dvec2 posWindow);
// Perspective divide and viewport in double of a float clip position, then snap.
FixedPoint fixedFromClip(const glm::vec4& posClip, int width, int height);

// True when the centre of pixel (px, py) is covered by triangle abc under the
// top-left rule (either winding; a zero-area triangle covers nothing).
bool coversPixelCentre(const FixedPoint& a, const FixedPoint& b, const FixedPoint& c, int px, int py);

// width*height bytes, row 0 at the top: 1 where the triangle covers the centre.
std::vector<std::uint8_t> referenceCoverage(const FixedPoint& a, const FixedPoint& b, const FixedPoint& c,
                                            int width, int height);

// Twice the signed area in fixed-point units squared (positive when a->b->c
// turns clockwise on screen, i.e. counter-clockwise in y-up NDC).
__int128 doubleSignedAreaFixed(const FixedPoint& a, const FixedPoint& b, const FixedPoint& c);

// Winding number of the closed polygon `ring` around the centre of (px, py),
// or 0 if the centre lies exactly on the polygon's boundary. Exact.
int windingNumberStrict(std::span<const FixedPoint> ring, int px, int py);

// Distance in pixels from the centre of (px, py) to the segment pq given in
// window coordinates (double).
double centreDistanceToSegment(glm::dvec2 p, glm::dvec2 q, int px, int py);

}  // namespace tessera::testing
