// raster_verify.h — dEQP's check of triangle rasterization, for a candidate
// whose vertex grid (subpixel precision) may differ from Tessera's: per pixel
// a reference coverage FULL / PARTIAL / NONE from the triangles' vertices
// snapped down and up at the candidate's subpixel bits, then the candidate's
// drawn pixels against it. Definitions followed (read, not copied): VK-GL-CTS
// framework/common/tcuRasterizationVerifier.cpp, calculateTriangleCoverage
// (single-sample branch) and verifyTriangleGroupRasterization, with
// pixelOnlyOnASharedEdge and pixelNearLineSegment; each step is restated
// where it is implemented (raster_verify.cpp).
// Inputs: window-space triangles (after clipping and culling: the caller's,
// e.g. reference/raster_triangles.h), a drawn mask (drawnMask: ID != none).
// Outputs: counts, the failing pixels, an error picture.
// Does not: clip, cull, read files or know about depth (the caller decides
// which triangles must be drawn: RasterTriangle::required).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "compare/heat_map.h"
#include "compare/image_compare.h"

namespace tessera::compare {

// tcu::CoverageType: NONE the triangle cannot reach the pixel centre,
// FULL it covers it whatever the rounding, PARTIAL either may happen.
enum class Coverage : std::uint8_t { None, Partial, Full };

// One triangle in window coordinates: pixels, y down, pixel (px, py)'s
// centre at (px + 0.5, py + 0.5), as raster::windowPosition gives them
// (unsnapped). Either winding.
struct RasterTriangle {
  double x[3] = {0, 0, 0};
  double y[3] = {0, 0, 0};
  // false: the candidate may or may not draw it (culling or the depth test
  // could go either way): its FULL pixels count as PARTIAL, and it is no
  // one's shared-edge partner.
  bool required = true;
  // Edge k (vertex k to vertex k+1 mod 3) is also an edge of another
  // required triangle, on its other side (TriangleSceneSpec::sharedEdge):
  // markSharedEdges.
  bool sharedEdge[3] = {false, false, false};
};

// Strict: no missing or unexpected pixel. Weak: at most kWeakAllowance of
// them together (dEQP's VERIFICATIONMODE_WEAK, weakVerificationThreshold).
// In both, PARTIAL pixels may be drawn or not ("anything goes").
enum class RasterVerifyMode { Strict, Weak };
inline constexpr std::size_t kWeakAllowance = 10;

// dEQP checks at 0..16 bits (it clamps larger counts to 16).
inline constexpr int kMinVerifySubpixelBits = 0;
inline constexpr int kMaxVerifySubpixelBits = 16;

// "strict" / "weak".
std::string_view rasterVerifyModeName(RasterVerifyMode mode);

// The coverage of pixel (px, py) by `t` alone on a grid of 2^subpixelBits
// subpixels per pixel (dEQP's calculateTriangleCoverage, single sample);
// ignores `required`. subpixelBits in kMinVerifySubpixelBits..kMax.
Coverage triangleCoverage(const RasterTriangle& t, int px, int py, int subpixelBits);

// Sets sharedEdge on every edge of a required triangle that is, with the
// same two end points exactly (either direction), an edge of another
// required triangle lying on the other side of it; clears it elsewhere.
// Vertices the pipeline computed once (a mesh's shared vertices, a clipped
// fan's) give equal doubles. Two triangles on the same side of a common
// edge (a mesh folded over it: a silhouette edge with culling off) do not
// share it: a pixel centre just beyond it is in neither, so the shared-edge
// rule's "one of the two must draw it" does not hold there.
void markSharedEdges(std::span<RasterTriangle> triangles);

// The drawn pixels of a candidate's primitive-ID image: id != kNoId.
Mask drawnMask(const IdImage& ids);

struct RasterPixelError {
  enum class Kind : std::uint8_t { Missing, Unexpected };
  int x, y;
  Kind kind;
};

struct RasterVerifyResult {
  int width = 0, height = 0;
  int subpixelBits = 0;
  RasterVerifyMode mode = RasterVerifyMode::Strict;
  std::vector<Coverage> coverage;  // per pixel, row-major: the reference (shared-edge rule applied)
  std::size_t fullPixels = 0, partialPixels = 0, drawnPixels = 0;
  std::size_t sharedEdgePixels = 0;  // PARTIAL made FULL by the shared-edge rule
  std::size_t missing = 0;     // FULL, not drawn
  std::size_t unexpected = 0;  // drawn, NONE for every triangle
  bool referenceEmpty = true;  // no pixel FULL or PARTIAL
  bool resultEmpty = true;     // no pixel drawn
  std::vector<RasterPixelError> failing;  // every missing and unexpected pixel, row-major order
  bool passed = false;
  // Missing plus unexpected pixels the mode allows: 0 or kWeakAllowance.
  std::size_t allowance() const { return mode == RasterVerifyMode::Weak ? kWeakAllowance : 0; }
};

// dEQP's verifyTriangleGroupRasterization on a drawn mask of the image's
// size: passes when missing + unexpected <= allowance() and the reference
// and the result are both empty or both not. Throws CompareError for
// subpixel bits outside kMinVerifySubpixelBits..kMax or an empty mask.
RasterVerifyResult verifyRasterization(std::span<const RasterTriangle> triangles, const Mask& drawn,
                                       int subpixelBits, RasterVerifyMode mode);

// dEQP's error mask colours (sRGB bytes), one per pixel of the picture.
inline constexpr Rgb8 kRasterMissingColor{255, 0, 255};     // FULL, not drawn
inline constexpr Rgb8 kRasterUnexpectedColor{255, 0, 0};    // drawn, NONE
inline constexpr Rgb8 kRasterPartialColor{255, 255, 0};     // PARTIAL, either way
inline constexpr Rgb8 kRasterFullDrawnColor{30, 30, 30};    // FULL and drawn
inline constexpr Rgb8 kRasterNothingColor{0, 0, 0};         // NONE, not drawn

// The error picture of a result, as dEQP logs its errorMask.
Rgb8Image rasterErrorImage(const RasterVerifyResult& result, const Mask& drawn);

}  // namespace tessera::compare
