// setup.h — triangle setup: perspective divide, viewport transform, snapping
// to fixed point, facing and culling, edge functions with the fill rule, and
// the pixel bounding box. Input: three clipped vertices [x,y,z,w,varyings...];
// output: a SetupTriangle appended to a SetupChunk (or nothing).
//
// Fixed point: window coordinates carry kSubpixelBits = 8 fractional bits
// (1/256 pixel, as llvmpipe's FIXED_ORDER), rounded to nearest with ties
// away from zero (roundHalfAwayFromZero below, std::llround's rule without
// the libm call; tests pin the tie at 1/512 pixel and compare with llround). Bit budget:
// the guard band (clip.h) keeps |x_win - W/2| <= 2^14 and W <= 2^14, so every
// snapped coordinate lies in (-2^23, 2^23). Edge coefficients a = yi - yj and
// b = xj - xi are then below 2^24 in magnitude, c = -(a xi + b yi) below
// 2^48, and E(X, Y) = a X + b Y + c, evaluated at pixel centres inside the
// framebuffer (X, Y < 2^22), stays below 2^49: exact in int64 with margin.
//
// Fill rule: top-left, as in the D3D11.3 functional spec (§3.4.1 "Triangle
// Rasterization Rules") and Vulkan, in y-down window coordinates: a pixel
// centre exactly on an edge belongs to the triangle only if that edge is a top
// edge (exactly horizontal, triangle below it) or a left edge. So an edge
// shared by two triangles covers each centre on it exactly once.
//
// Attribute planes: coverage, facing and depth use the snapped corners, but
// the varyings follow the planes of the unsnapped triangle, as in llvmpipe
// (lp_setup_tri.c snaps for the edges; lp_state_setup.c computes the attribute
// coefficients from the float window positions). Snapping moves a corner by up to
// 1/512 pixel per axis, and weighting the exact corner values with the
// snapped triangle's barycentrics shifts every varying by that displacement
// times its gradient: at a pixel or less per triangle, that shift was the
// largest error of Phong shading (docs/accuracy, issue 25). Instead each
// corner's varyings are replaced, once per triangle, by the unsnapped
// triangle's perspective-correct attribute planes evaluated at the snapped
// corner (setupSnappedTriangle; derivation there), so the pipeline's
// interpolation from the snapped weights reproduces the unsnapped planes
// exactly in real arithmetic, at no per-pixel cost.
// Does not: rasterize (coverage.h) or bin (bin.h).
#pragma once

#include <algorithm>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "raster/clip.h"
#include "raster/raster_state.h"

namespace tessera::raster {

inline constexpr int kSubpixelBits = 8;
inline constexpr std::int64_t kSubpixelOne = std::int64_t(1) << kSubpixelBits;
inline constexpr std::int64_t kSubpixelHalf = kSubpixelOne / 2;
static_assert(Viewport{}.subpixelBits == kSubpixelBits, "the default vertex grid is the fixed-point grid");

// The coarsest vertex grid a renderer emulates (RenderOptions::subpixelBits).
// Vulkan's subPixelPrecisionBits ("the number of bits of subpixel precision
// in framebuffer coordinates x_f and y_f", Vulkan spec, limits-subPixel-
// PrecisionBits) must be at least 4 (its "Required Limits" table), as GL's
// SUBPIXEL_BITS (OpenGL 4.6 core, the implementation-dependent values
// table). A GPU at 4 bits moves vertices by up to 1/32 pixel where Tessera
// moves them by 1/512: other pixels and primitive IDs at edges, legitimately.
inline constexpr int kMinSubpixelBits = 4;

// Rounds to the nearest integer, ties away from zero: std::llround's result
// for every |v| < 2^52 (the setup sees |v| < 2^23). Truncation (one
// cvttsd2si) then a correction: v - trunc(v) is exact for such v (both have
// the same sign and exponent at most that of v, so the difference is
// representable), hence comparing it with +-0.5 decides exactly, where
// trunc(v + 0.5) would round wrongly for v = 0.5 - 2^-54.
inline std::int64_t roundHalfAwayFromZero(double v) {
  const std::int64_t t = std::int64_t(v);
  const double fraction = v - double(t);
  return t + std::int64_t(fraction >= 0.5) - std::int64_t(fraction <= -0.5);
}

// E(X, Y) = a X + b Y + c over fixed-point window coordinates. A pixel centre
// is inside the edge when E > threshold(): -1 for top and left edges (E == 0
// counts as inside) and 0 for the others (E == 0 is outside). With the
// setup's winding (E > 0 inside) a top edge runs exactly horizontally to the
// right (a == 0, b > 0) and a left edge runs upwards (a > 0). a and b are
// below 2^24 in magnitude (bit budget above), so they are stored in 32 bits:
// 16 bytes per edge, which keeps a SetupTriangle at 104 bytes.
struct EdgeFunction {
  std::int64_t c;
  std::int32_t a, b;
  std::int64_t at(std::int64_t x, std::int64_t y) const { return a * x + b * y + c; }
  std::int64_t threshold() const { return a > 0 || (a == 0 && b > 0) ? -1 : 0; }
};

struct SetupTriangle {
  // edge[k] is the edge opposite vertex k, oriented so E > 0 inside; its
  // value at a point is 2 * area of the sub-triangle, i.e. vertex k's
  // screen-space barycentric weight times 2 * area.
  EdgeFunction edge[3];
  float invDoubleArea;  // 1 / (2 * area) in fixed-point units squared
  // 1 / w_clip per vertex, for perspective-correct weights: the unsnapped
  // triangle's 1/w plane at the snapped corner (attribute planes, above).
  float invW[3];
  float zWindow[3];     // window depth per vertex: z_ndc * 0.5 + 0.5, or z_ndc (ClipDepthRange::ZeroToOne)
  int minX, minY, maxX, maxY;  // pixels whose centres may be covered, inclusive, inside the framebuffer
  std::uint32_t primitiveId;
  bool frontFacing;  // counter-clockwise in NDC
  // Every edge has |a| + |b| < kBlockEdgeLimit32, so block-relative edge
  // values fit in 32 bits (bit budget in coverage.h).
  bool blockEdges32;
};

// Bound on |a| + |b| (fixed-point units) for the 32-bit block path: edges
// spanning fewer than 2^19 / 256 = 2048 pixels in |dx| + |dy|.
inline constexpr std::int64_t kBlockEdgeLimit32 = std::int64_t(1) << 19;

// The front end's output for one fixed range of input triangles: setup
// triangles in submission order, their vertices' varyings, and their bins.
// One cache line at least each (alignas): chunks lie side by side in one
// vector and are set up by different threads, each push_back writing its
// vector's end pointer (TileScratch in tile_job.h says what sharing cost).
struct alignas(64) SetupChunk {
  std::vector<SetupTriangle> triangles;
  // 3 * varyingFloats per triangle, vertex order as in edge[]: the unsnapped
  // attribute planes at the snapped corners (attribute planes, above).
  std::vector<float> varyings;
  int varyingFloats = 0;
  // Bins in compressed form: the triangles (indices into `triangles`) that
  // touch tile t are binTriangles[binStart[t] .. binStart[t + 1]), in order.
  std::vector<std::size_t> binStart;
  std::vector<std::uint32_t> binTriangles;
  std::vector<std::size_t> binCursor;  // binChunk's working copy of binStart, kept for its capacity
  // binChunk's per-triangle note between its two passes: the one tile a
  // triangle's box lies in, or kSeveralTiles (kept for its capacity).
  std::vector<std::uint32_t> binSingleTile;
  static constexpr std::uint32_t kSeveralTiles = 0xFFFFFFFFu;
  // The smallest window depth of any vertex of `triangles`, or -infinity
  // if one is negative or NaN (the depth bounds of depth_bounds.h,
  // depthBoundsInRect, hold for depths >= 0 only); +infinity when empty.
  float lowestDepth = std::numeric_limits<float>::infinity();

  void reset(int varyingFloatsPerVertex) {
    lowestDepth = std::numeric_limits<float>::infinity();
    triangles.clear();
    varyings.clear();
    binStart.clear();
    binTriangles.clear();
    varyingFloats = varyingFloatsPerVertex;
  }
  std::span<const std::uint32_t> bin(std::size_t tile) const {
    return {binTriangles.data() + binStart[tile], binTriangles.data() + binStart[tile + 1]};
  }
  const float* vertexVaryings(std::size_t triangle, int vertex) const {
    return varyings.data() + (triangle * 3 + std::size_t(vertex)) * std::size_t(varyingFloats);
  }
};

// A vertex after the perspective divide and the viewport transform, snapped
// to fixed point: x, y in 1/256 pixel, y down (|x|, |y| < 2^23 for every
// vertex inside the guard band, bit budget above), 1 / w_clip and the window
// depth. Computed in double and rounded to nearest (ties away from zero):
// the result depends on the vertex alone, so a vertex shared by several
// triangles snaps identically in each, and the pipeline may snap each
// vertex once (Renderer::draw does, for vertices inside the guard band).
//
// Coarser grids (viewport.subpixelBits = B in kMinSubpixelBits..7): the
// window position is rounded once, by the same rule, to a multiple of 2^-B
// pixel, and kept in the same 1/256 units (a multiple of 2^(8-B)); what
// follows the snap (edge functions, fill rule, bounding box, binning) is the
// 8-bit pipeline's, unchanged. Vulkan: "x_f and y_f have limited precision,
// where the number of fractional bits retained is specified by
// subPixelPrecisionBits" (Vulkan spec, vertexpostproc-viewport); neither
// API fixes the rounding, so Tessera keeps its own. B = 8 is the 8-bit snap
// of before, bit for bit (the factor is 256.0, the step 1). One rounding from
// the double position, not a second one of the 8-bit value: x = 0.530625 px
// is 8.49 sixteenths, so 8 (0.5 px), where rounding 135.84 to 136 first
// would make 8.5 sixteenths, a tie, and round it to 9.
//
// dx, dy: what the snap removed, the unsnapped window position minus the
// snapped one in 1/256 pixel (|d| <= 2^(7-B): 1/2 on the 8-bit grid, 8 on
// the 4-bit one; the double difference rounded to float), for the attribute
// planes.
struct SnappedVertex {
  std::int32_t x, y;
  float invW, zWindow;
  float dx, dy;
};
SnappedVertex snapVertex(const float* clipVertex, const Viewport& viewport);

// The window position snapVertex rounds, in double: pixels, y down, pixel
// (px, py)'s centre at (px + 0.5, py + 0.5); invW = 1 / w_clip, zNdc =
// z_clip / w_clip. What a rasterization verifier (compare/raster_verify.h)
// needs to see the triangles exactly where the pipeline snaps them from.
struct WindowPosition {
  double x, y, invW, zNdc;
};
inline WindowPosition windowPosition(const float* v, const Viewport& viewport) {
  const double invW = 1.0 / double(v[3]);
  const double xNdc = double(v[0]) * invW, yNdc = double(v[1]) * invW, zNdc = double(v[2]) * invW;
  return {(xNdc * 0.5 + 0.5) * double(viewport.width),
          (0.5 - yNdc * 0.5) * double(viewport.height),  // y down: NDC +1 is row 0's top
          invW, zNdc};
}

// floor(v / 256) and ceil(v / 256) for signed v (>> is arithmetic in C++20).
inline std::int64_t floorDivSubpixel(std::int64_t v) { return v >> kSubpixelBits; }
inline std::int64_t ceilDivSubpixel(std::int64_t v) { return -((-v) >> kSubpixelBits); }

// Twice the signed area of a snapped triangle in y-down window coordinates,
// exact in int64 (bit budget above). Negative means counter-clockwise on
// screen, i.e. counter-clockwise in NDC (y up): front facing.
inline std::int64_t snappedDoubleArea(const SnappedVertex& v0, const SnappedVertex& v1, const SnappedVertex& v2) {
  const std::int64_t x0 = v0.x, y0 = v0.y;
  return (v1.x - x0) * (std::int64_t(v2.y) - y0) - (v1.y - y0) * (std::int64_t(v2.x) - x0);
}

// The pixels whose centres X = px * 256 + 128 lie within the corners' extent,
// inside the viewport, inclusive (empty when min > max).
struct PixelCentreBox {
  std::int64_t minX, maxX, minY, maxY;
  bool empty() const { return minX > maxX || minY > maxY; }
};
inline PixelCentreBox pixelCentreBox(const SnappedVertex& v0, const SnappedVertex& v1, const SnappedVertex& v2,
                                     const Viewport& viewport) {
  const std::int64_t minXf = std::min({v0.x, v1.x, v2.x}), maxXf = std::max({v0.x, v1.x, v2.x});
  const std::int64_t minYf = std::min({v0.y, v1.y, v2.y}), maxYf = std::max({v0.y, v1.y, v2.y});
  return {std::max<std::int64_t>(0, ceilDivSubpixel(minXf - kSubpixelHalf)),
          std::min<std::int64_t>(viewport.width - 1, floorDivSubpixel(maxXf - kSubpixelHalf)),
          std::max<std::int64_t>(0, ceilDivSubpixel(minYf - kSubpixelHalf)),
          std::min<std::int64_t>(viewport.height - 1, floorDivSubpixel(maxYf - kSubpixelHalf))};
}

// Whether setupSnappedTriangle may append a triangle for these corners:
// non-zero area, not culled, some pixel centre inside the box (it also drops
// a small triangle that covers none of its box's centres). Cheap enough to
// run before the call (Renderer::draw does): most triangles of a dense mesh
// are culled or fall between pixel centres.
inline bool snappedTriangleKept(const SnappedVertex& v0, const SnappedVertex& v1, const SnappedVertex& v2,
                                const Viewport& viewport, CullMode cull) {
  const std::int64_t doubleArea = snappedDoubleArea(v0, v1, v2);
  if (doubleArea == 0) return false;
  const bool frontFacing = doubleArea < 0;
  if ((cull == CullMode::Back && !frontFacing) || (cull == CullMode::Front && frontFacing)) return false;
  return !pixelCentreBox(v0, v1, v2, viewport).empty();
}

// Sets up one clipped triangle (vertices as laid out by clip.h) and appends
// it to `out` unless it is culled, has zero area after snapping, or covers no
// pixel centre's bounding box inside the framebuffer, or (a box of at most
// 16 centres, setup.cpp) covers none of its box's centres.
void setupTriangle(const float* v0, const float* v1, const float* v2, int varyingFloats, const Viewport& viewport,
                   CullMode cull, std::uint32_t primitiveId, SetupChunk& out);

// The same for three vertices already snapped by snapVertex, whose varyings
// (varyingFloats floats each) are at varyings[k]: setupTriangle(v0, v1, v2)
// is exactly setupSnappedTriangle({snapVertex(v0), ...}, {v0 + 4, ...}).
void setupSnappedTriangle(const SnappedVertex (&snapped)[3], const float* const (&varyings)[3], int varyingFloats,
                          const Viewport& viewport, CullMode cull, std::uint32_t primitiveId, SetupChunk& out);

}  // namespace tessera::raster
