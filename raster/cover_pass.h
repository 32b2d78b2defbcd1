// cover_pass.h — the deferred order's pass 1 (shader-independent):
// coverage and depth of every triangle binned to a tile, in submission
// order, recording for each pixel the last triangle that wrote it (its
// owner slot). Compiled once per instruction set (tile_kernels.cpp). A
// triangle whose box inside the tile is at most 32 pixels wide skips the
// block walk and covers one to four runs of 8 lanes per row of its box
// (coverSmallTriangleOwners, with its own bound).
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>

#include "raster/coverage.h"
#include "raster/framebuffer.h"
#include "raster/tile_job.h"

namespace tessera::raster {

// Pass 1's record of a block row or run: the 8 owner slots from `row` on
// take `slotLanes` where `on`, and keep their value elsewhere.
inline void markOwners(std::uint32_t* row, const BoolLanes& on, const MaskVector& slotLanes) {
  MaskVector owners;
  std::memcpy(&owners, row, sizeof owners);
  owners = (on.v & slotLanes) | (~on.v & owners);
  std::memcpy(row, &owners, sizeof owners);
}

// Deferred pass 1 of a narrow triangle: one whose box inside the tile is
// at most kRuns * 8 pixels wide, of any height. Most triangles of a dense
// mesh are: of the bunny's ~17-pixel ones at 1080p, 95% of the
// triangle-tile pairs are at most 8 wide, but only 56% also at most 8 tall
// (9 and 10 rows are the most common heights, and those took the block walk
// over two block rows). Each row of the box is kRuns runs of 8 lanes, the
// first starting at x0 (moved left to end at the tile's right edge where
// needed), with no block walk and no branch per row: a row whose lanes are
// all outside or behind stores back the depth and owner values it loaded.
// Edge values are exact int32 (the bound below), and float(E) is their one
// correct rounding, so the weights, depth and owners are those of
// coverTriangleBlocks bit for bit. Returns false, having done nothing, for a
// triangle that does not qualify.
template <int kRuns>
bool coverTriangleRunsPerRow(const SetupTriangle& t, const TileRect& rect, const DepthState& depth, Framebuffer& fb,
                             std::uint32_t* owner, int strideShift, const MaskVector& slotLanes, int x0, int x1,
                             int y0, int y1) {
  constexpr int kWidth = kRuns * kLanes;
  // The runs must fit in the tile's columns (a tile at the framebuffer's
  // right edge can be narrower): they then never touch another tile's
  // pixels, and they stay inside the framebuffer row and the owner row.
  if (rect.x1 - rect.x0 < kWidth) return false;
  const int xs = x0 < rect.x1 - kWidth ? x0 : rect.x1 - kWidth;
  MaskVector value[3][kRuns];
  std::int32_t stepY[3], threshold[3];
  for (int k = 0; k < 3; ++k) {
    const EdgeFunction& e = t.edge[k];
    const std::int64_t origin = edgeValueAt(e, xs, y0);
    const std::int64_t stepX = std::int64_t(e.a) * kSubpixelOne, stepDown = std::int64_t(e.b) * kSubpixelOne;
    // Every lane of every row, and the value after the last row (one more
    // stepY): |E| <= |origin| + (kWidth - 1) |stepX| + (y1 - y0 + 1) |stepY|.
    // Below 2^31 every one of them is exact in int32, and float(E), one
    // correctly rounded conversion of the exact integer, is the float the
    // block walk gets through double (exact there) for every E. Larger
    // values (the tips of large triangles, far from the opposite edge) take
    // the block walk.
    const std::int64_t bound = (origin < 0 ? -origin : origin) + (kWidth - 1) * (stepX < 0 ? -stepX : stepX) +
                               std::int64_t(y1 - y0 + 1) * (stepDown < 0 ? -stepDown : stepDown);
    if (bound >= (std::int64_t(1) << 31)) return false;
    for (int r = 0; r < kRuns; ++r) {
      value[k][r] = (kLaneOffsets + r * kLanes) * std::int32_t(stepX) + std::int32_t(origin);
    }
    stepY[k] = std::int32_t(stepDown);
    threshold[k] = std::int32_t(e.threshold());
  }
  MaskVector columns[kRuns];
  for (int r = 0; r < kRuns; ++r) {
    const MaskVector column = kLaneOffsets + r * kLanes;
    columns[r] = (column >= x0 - xs) & (column <= x1 - xs);
  }
  const bool writeDepth = depth.test && depth.write;
  const DepthOrderings orderings(depth.func);
  const FloatLanes invDoubleArea(t.invDoubleArea);
  const FloatLanes zWindow[3] = {FloatLanes(t.zWindow[0]), FloatLanes(t.zWindow[1]), FloatLanes(t.zWindow[2])};
  for (int y = y0; y <= y1; ++y) {
    for (int r = 0; r < kRuns; ++r) {
      BoolLanes on{columns[r] & (value[0][r] > threshold[0]) & (value[1][r] > threshold[1]) &
                   (value[2][r] > threshold[2])};
      if (depth.test) {
        FloatLanes weights[3];
        for (int k = 0; k < 3; ++k) {
          const FloatLanes w = FloatLanes(__builtin_convertvector(value[k][r], FloatVector)) * invDoubleArea;
          weights[k] = lanesSelect(on, w, FloatLanes(1.0f / 3.0f));
        }
        float* depthRow = fb.depthRow(xs + r * kLanes, y);
        FloatLanes stored;
        std::memcpy(&stored.v, depthRow, sizeof stored.v);
        const FloatLanes z = weights[0] * zWindow[0] + weights[1] * zWindow[1] + weights[2] * zWindow[2];
        on = on && orderings.passes(z, stored);
        if (writeDepth) {
          const FloatLanes updated = lanesSelect(on, z, stored);
          std::memcpy(depthRow, &updated.v, sizeof updated.v);
        }
      }
      markOwners(owner + (std::size_t(y - rect.y0) << strideShift) + std::size_t(xs + r * kLanes - rect.x0), on,
                 slotLanes);
      for (int k = 0; k < 3; ++k) value[k][r] += stepY[k];
    }
  }
  return true;
}

// Pass 1 by runs per row (coverTriangleRunsPerRow) for a triangle whose box
// inside the tile is at most kMaxRunsPerRow * 8 = 32 pixels wide: one run of
// 8 per 8 columns.
// Wider boxes take the block walk, which rejects and accepts whole blocks
// (returns false). Measured on BM_Coverage and BM_Depth (1 thread,
// avx512): triangles of 64 pixels (boxes 11 wide) 4.8-5.2 -> 2.8-3.2 ms,
// and with depth 7.6-7.8 -> 4.6-5.9 ms; of 256 pixels (boxes 23 wide) with
// depth 5.5-5.9 -> 3.5-3.6 ms with up to 4 runs, against 5.1-6.1 ms with up
// to 2.
inline bool coverSmallTriangleOwners(const SetupTriangle& t, const TileRect& rect, const DepthState& depth,
                                     Framebuffer& fb, std::uint32_t* owner, int strideShift,
                                     const MaskVector& slotLanes) {
  const int x0 = t.minX > rect.x0 ? t.minX : rect.x0;
  const int x1 = t.maxX < rect.x1 - 1 ? t.maxX : rect.x1 - 1;  // inclusive
  const int y0 = t.minY > rect.y0 ? t.minY : rect.y0;
  const int y1 = t.maxY < rect.y1 - 1 ? t.maxY : rect.y1 - 1;
  if (x0 > x1 || y0 > y1) return true;  // nothing of it in the tile
  static_assert(kMaxRunsPerRow == 4, "one case per run count");
  switch ((x1 - x0) / kLanes + 1) {  // runs of 8 that hold [x0, x1]
    case 1: return coverTriangleRunsPerRow<1>(t, rect, depth, fb, owner, strideShift, slotLanes, x0, x1, y0, y1);
    case 2: return coverTriangleRunsPerRow<2>(t, rect, depth, fb, owner, strideShift, slotLanes, x0, x1, y0, y1);
    case 3: return coverTriangleRunsPerRow<3>(t, rect, depth, fb, owner, strideShift, slotLanes, x0, x1, y0, y1);
    case 4: return coverTriangleRunsPerRow<4>(t, rect, depth, fb, owner, strideShift, slotLanes, x0, x1, y0, y1);
    default: return false;
  }
}

// How many bin entries ahead pass 1 asks for a triangle's records. A tile's
// triangles lie anywhere in the chunk (the bunny's index order has no
// locality) and the chunk was written by the setup of the whole batch, so
// each record is usually a miss to L3 or memory; asking a few triangles
// ahead overlaps those misses with the rasterization of the current one.
// 1 to 12 measured within noise of each other on the bunny (1 thread); 2
// kept. Without it, the load of the triangle's box took a fifth of pass 1
// and the first load of its varyings a fifth of pass 2 (perf annotate).
inline constexpr std::size_t kPrefetchAhead = 2;

// Asks for the cache lines of a triangle's setup record (pass 1 reads it)
// and of its vertices' varyings (pass 2 reads them: asked for now, they are
// in cache when the tile's second pass gets to the triangle). Always
// inlined: GCC 12 counts __builtin_prefetch as free of side effects, finds
// an out-of-line function made of nothing else "const", and deletes every
// call to it (checked: the kernels had no prefetch at all).
[[gnu::always_inline]] inline void prefetchTriangle(const SetupChunk& chunk, std::uint32_t triangle) {
  const char* record = reinterpret_cast<const char*>(&chunk.triangles[triangle]);
  static_assert(sizeof(SetupTriangle) <= 128);  // at most three cache lines: start, start + 64, end
  __builtin_prefetch(record);
  __builtin_prefetch(record + 64);
  __builtin_prefetch(record + sizeof(SetupTriangle) - 1);
  if (chunk.varyingFloats > 0) {
    const char* varyings = reinterpret_cast<const char*>(chunk.vertexVaryings(triangle, 0));
    const std::size_t bytes = 3 * std::size_t(chunk.varyingFloats) * sizeof(float);
    for (std::size_t offset = 0; offset < bytes; offset += 64) __builtin_prefetch(varyings + offset);
    __builtin_prefetch(varyings + bytes - 1);
  }
}

// Deferred order, pass 1 (shader-independent): coverage and depth of every
// triangle binned to the tile, in submission order, remembering the last
// writer of each pixel.
inline void coverDeferredBody(const TileJob& job, Framebuffer& fb, TileScratch& scratch,
                              const TilePaths& paths = kEveryTilePath) {
  const TileRect& rect = job.rect;
  const int shift = scratchStrideShift(rect), stride = 1 << shift;
  scratch.slots.clear();
  scratch.singleTriangle = false;
  scratch.boxWritten = kEmptyBox;
  // A tile no triangle touches needs neither the owner array nor its depth
  // rows (pass 2 visits only slots): most tiles of a frame with little
  // geometry.
  std::size_t triangles = 0;
  for (const SetupChunk& chunk : job.chunks) triangles += chunk.bin(job.tile).size();
  if (triangles == 0) return;
  // A tile with one triangle has no hidden fragment to leave unshaded: pass 2
  // rasterizes and shades it in one go (shadeSingleTriangle), which gives the
  // same bits (every value of a pixel comes from its own exact edge values)
  // without the owner array, its scan and the weights computed twice. Most
  // tiles of large triangles, e.g. a full-screen layer, are such tiles.
  if (triangles == 1 && paths.fuseSingleTriangle) {
    for (const SetupChunk& chunk : job.chunks) {
      for (std::uint32_t triangle : chunk.bin(job.tile)) {
        scratch.slots.push_back({&chunk, triangle});
        scratch.boxWritten = triangleBoxInTile(chunk.triangles[triangle], rect);
      }
    }
    scratch.singleTriangle = true;
    return;
  }
  scratch.owner.assign(std::size_t(stride) * std::size_t(rect.y1 - rect.y0), TileScratch::kNone);
  // The tile's depth rows are far apart in memory (one framebuffer row each)
  // and usually cold after the frame's clear: ask for all of them at once, so
  // their cache misses overlap instead of stalling the first block row of
  // every row one after another.
  if (job.depth.test) {
    constexpr int kFloatsPerLine = 64 / int(sizeof(float));
    for (int y = rect.y0; y < rect.y1; ++y) {
      const float* row = fb.depthRow(rect.x0, y);
      for (int x = 0; x < rect.x1 - rect.x0; x += kFloatsPerLine) __builtin_prefetch(row + x, 1);
    }
  }
  for (const SetupChunk& chunk : job.chunks) {
    const std::span<const std::uint32_t> bin = chunk.bin(job.tile);
    for (std::size_t i = 0; i < bin.size(); ++i) {
      const std::uint32_t triangle = bin[i];
      if (i + kPrefetchAhead < bin.size()) prefetchTriangle(chunk, bin[i + kPrefetchAhead]);
      const std::uint32_t slot = std::uint32_t(scratch.slots.size());
      scratch.slots.push_back({&chunk, triangle});
      scratch.boxWritten = unite(scratch.boxWritten, triangleBoxInTile(chunk.triangles[triangle], rect));
      const MaskVector slotLanes = MaskVector{} + std::int32_t(slot);
      if (paths.smallTriangles &&
          coverSmallTriangleOwners(chunk.triangles[triangle], rect, job.depth, fb, scratch.owner.data(), shift,
                                   slotLanes)) {
        continue;
      }
      coverTriangle<false>(chunk.triangles[triangle], rect, job.depth, fb,
                           [&](int xs, int y, const BoolLanes& on, LaneMask, const FloatLanes (&)[3]) {
                             markOwners(scratch.owner.data() + std::size_t(y - rect.y0) * std::size_t(stride) +
                                            std::size_t(xs - rect.x0),
                                        on, slotLanes);
                           });
    }
  }
}

}  // namespace tessera::raster
