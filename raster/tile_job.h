// tile_job.h — what the back end of one tile works on (TileJob), its
// per-task working memory (TileScratch), the switches of its equivalent
// paths (TilePaths), and the exact edge values every stage of it is computed
// from.
//
// The back end, stage by stage (each header's own comment says how): the
// deferred order's pass 1, coverage and depth (cover_pass.h, on coverage.h),
// and pass 2, shading each visible pixel once (shade_pass.h, with
// mixed_packets.h and the one-triangle fast paths of tile_fast_paths.h, on
// interpolation.h and fragment_store.h); the immediate order (immediate.h);
// the tile depth bounds (depth_bounds.h). Every value of a pixel is computed
// from that pixel's exact edge values, so it depends neither on the tile
// size, nor on the packet the pixel lands in, nor on the order tiles run in:
// the output is bit-identical for any thread count and tile size, and
// (isa.h) for every instruction set.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "raster/bin.h"
#include "raster/framebuffer.h"
#include "raster/lanes.h"
#include "raster/pixel_box.h"
#include "raster/raster_state.h"
#include "raster/setup.h"

namespace tessera::raster {

// Edge of a coverage block in pixels: one block row is one packet.
inline constexpr int kBlockSize = kLanes;

// Exact edge value of pixel (x, y)'s centre.
inline std::int64_t edgeValueAt(const EdgeFunction& e, int x, int y) {
  return e.at(std::int64_t(x) * kSubpixelOne + kSubpixelHalf, std::int64_t(y) * kSubpixelOne + kSubpixelHalf);
}

// The back end's equivalent paths, each of which may be turned off to
// send its tiles through the general one: every combination gives the same
// bytes. The pipeline always takes every path (kEveryTilePath); the tests
// that compare a fast path with the general one, and the benchmarks of pass
// 1 alone, turn one off. Kept out of TileJob: no draw ever changes them.
struct TilePaths {
  // A tile with one triangle is rasterized and shaded in one pass
  // (coverDeferredBody leaves it to pass 2); false runs both passes on it.
  bool fuseSingleTriangle = true;
  // Pass 1 takes coverSmallTriangleOwners for the triangles it fits; false
  // sends every triangle through the block walk.
  bool smallTriangles = true;
  // A tile with one triangle that covers all of it is shaded in rows of
  // packets (shadeCoveredTile); false sends it through the block walk.
  bool coveredTile = true;
  // Pass 2 of a tile of few, large triangles runs in row order for shaders
  // whose packets may mix triangles (row_order_pass.h); false shades it
  // triangle by triangle.
  bool rowOrder = true;
};
inline constexpr TilePaths kEveryTilePath{};

// What the back end of one tile works on.
struct TileJob {
  TileRect rect;
  std::size_t tile;
  std::span<const SetupChunk> chunks;
  DepthState depth;
  bool writePrimitiveIds;  // the framebuffer has an ID plane and the draw fills it
  // Set by the pipeline where it left out the tile's deferred clear
  // (tileWrittenWhole): the stored depth is not read (every fragment passes
  // for sure) and every pixel of every plane is written.
  bool depthPassesEverywhere = false;
  // An upper bound on the tile's stored depths (Framebuffer::tileDepthBounds)
  // where the pipeline knows one, else NaN; not read with depthPassesEverywhere.
  float storedDepthBound = std::numeric_limits<float>::quiet_NaN();
  // Where the pipeline keeps tile depth bounds: this tile's, unknown (NaN)
  // when the kernels start; a kernel that learns the tile's largest stored
  // depth after the draw (shadeCoveredTile, which visits every pixel)
  // stores it here.
  float* depthBoundOut = nullptr;
};

// Per-task working memory of the deferred order, reused across tiles. One
// cache line each (alignas): the workers' scratches lie side by side in one
// vector, and every triangle's slots.push_back writes the vector's end
// pointer; sharing a line, two workers' writes made it bounce between the
// cores and doubled the raster time of a batch of the 4.2M-triangle sphere
// at 2 threads (55 -> 110 ms of work per thread).
struct alignas(64) TileScratch {
  struct Slot {
    const SetupChunk* chunk;
    std::uint32_t triangle;
  };
  std::vector<Slot> slots;           // the tile's triangles in submission order
  std::vector<std::uint32_t> owner;  // per tile pixel (rows of scratchStrideShift): slot of the last fragment written, or kNone
  // Pass 1 left the tile's only triangle to pass 2 (slots holds it; owner
  // and depth untouched): see coverDeferredBody.
  bool singleTriangle = false;
  // Pass 1's union of its triangles' boxes inside the tile
  // (triangleBoxInTile): a box holding every pixel the two passes may
  // write, for the tile's dirty box (tile_pass.h).
  PixelBox boxWritten = kEmptyBox;
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
};

// The widest box (in runs of kLanes pixels) that pass 1 covers and pass 2
// scans in runs per row from the box's first column instead of block by
// block (cover_pass.h coverSmallTriangleOwners, shade_pass.h
// firstRunColumn): 32 pixels.
inline constexpr int kMaxRunsPerRow = 4;

// The part of a triangle's pixel bounding box (SetupTriangle::minX..maxY,
// which holds every covered pixel centre) inside `rect`.
inline PixelBox triangleBoxInTile(const SetupTriangle& t, const TileRect& rect) {
  return intersect(PixelBox{t.minX, t.minY, t.maxX + 1, t.maxY + 1}, rect);
}

// Row stride of the per-tile arrays, as a shift: the tile width rounded up
// to a power of two (at least one block row), so a block row at the
// framebuffer's right edge stays inside its own row of the scratch arrays and
// a pixel index splits into column and row with a mask and a shift.
inline int scratchStrideShift(const TileRect& rect) {
  int shift = 3;  // 8 = kLanes
  while ((1 << shift) < rect.x1 - rect.x0) ++shift;
  return shift;
}

// Whether the triangle covers every pixel centre of `rect`: each edge value
// is affine in the pixel, so its minimum over the rectangle is at a corner.
inline bool triangleCoversRect(const SetupTriangle& t, const TileRect& rect) {
  for (int k = 0; k < 3; ++k) {
    const EdgeFunction& e = t.edge[k];
    const std::int64_t threshold = e.threshold();
    if (edgeValueAt(e, rect.x0, rect.y0) <= threshold || edgeValueAt(e, rect.x1 - 1, rect.y0) <= threshold ||
        edgeValueAt(e, rect.x0, rect.y1 - 1) <= threshold || edgeValueAt(e, rect.x1 - 1, rect.y1 - 1) <= threshold) {
      return false;
    }
  }
  return true;
}

}  // namespace tessera::raster
