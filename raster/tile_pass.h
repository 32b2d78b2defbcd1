// tile_pass.h — a batch's tile pass (Renderer::rasterizeChunks): a pending
// clear of the tiles no triangle touches, then one task per tile that some
// triangle of the batch touches: its part of the pending clear (or none,
// where the draw writes it whole), the tile depth bound's rejection, the
// dirty box's widening, and the back end (deferred passes 1 and 2, or the
// immediate order).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>

#include "raster/bin.h"
#include "raster/depth_bounds.h"
#include "raster/framebuffer.h"
#include "raster/immediate.h"
#include "raster/pixel_box.h"
#include "raster/renderer.h"
#include "raster/setup.h"
#include "raster/shade_pass.h"
#include "raster/shader_api.h"
#include "raster/stage_timer.h"
#include "raster/tile_job.h"
#include "raster/tile_kernels.h"

namespace tessera::raster {

// A box holding every pixel of the tile that the job's triangles may write:
// the union of their boxes inside the tile (triangleBoxInTile). Past 64
// triangles the whole tile, so that a tile of a dense mesh costs a bounded
// walk (such a tile is mostly covered anyway). The immediate order's; the
// deferred order's pass 1 unites the boxes as it reads the triangles
// (TileScratch::boxWritten), where their records are in cache anyway.
inline PixelBox boxWrittenInTile(const TileJob& job) {
  constexpr int kMaxTriangles = 64;
  PixelBox box = kEmptyBox;
  int visited = 0;
  for (const SetupChunk& chunk : job.chunks) {
    for (const std::uint32_t triangle : chunk.bin(job.tile)) {
      if (++visited > kMaxTriangles) return job.rect;
      box = unite(box, triangleBoxInTile(chunk.triangles[triangle], job.rect));
    }
  }
  return box;
}

template <FragmentShader FS>
void Renderer::rasterizeChunks(Framebuffer& fb, const RasterState& state, const FS& fs, const TileGrid& grid,
                               std::span<const SetupChunk> chunks, bool firstBatch, StageTimer& timer) {
  const std::size_t workers = std::size_t(arena_.threads());
  fragmentsPerTile_.assign(grid.tileCount(), 0);  // within capacity once warm
  std::uint64_t* const fragmentsPerTile = fragmentsPerTile_.data();
  if (tileScratch_.size() != workers) tileScratch_.resize(workers);
  // A deferred clear (applied by the first batch of the draw after it): the
  // tiles no triangle touches first, in one pass over tile rows that clears
  // each run of consecutive empty tiles as one rectangle (long contiguous row
  // segments, whole rows where a tile row is empty), timed as msClear; every
  // other tile is cleared by its own task just before it is drawn.
  const std::optional<ClearValues> pendingClear = fb.pendingClear();
  tileEmpty_.assign(grid.tileCount(), 1);
  std::uint8_t* const tileEmpty = tileEmpty_.data();
  busyTiles_.clear();
  for (std::size_t tile = 0; tile < grid.tileCount(); ++tile) {
    for (const SetupChunk& c : chunks) {
      if (!c.bin(tile).empty()) {
        tileEmpty[tile] = 0;
        busyTiles_.push_back(std::uint32_t(tile));
        break;
      }
    }
  }
  // Tile depth bounds (Framebuffer::tileDepthBounds): a tile whose binned
  // chunks all lie behind its bound for sure is left out of this draw (its
  // fragments would all fail a Less or LEqual test), without reading its
  // depths: a layer under others drawn before it.
  std::span<float> depthBounds = fb.tileDepthBounds(grid.tileSize(), grid.tileCount());
  if (pendingClear) std::fill(depthBounds.begin(), depthBounds.end(), depthBoundOfUniform(pendingClear->depth));
  const bool rejectsBehind = tileDepthBounds_ && state.depth.test &&
                             (state.depth.func == DepthFunc::Less || state.depth.func == DepthFunc::LEqual);
  const bool writesDepth = state.depth.test && state.depth.write;
  // Dirty boxes (Framebuffer::dirtyBoxesForClear): a deferred clear writes
  // only each tile's box, then empties it; every tile this draw works on
  // widens its box by what it may write. Empty span: not tracked (every
  // clear writes whole tiles).
  std::span<PixelBox> dirty;
  if (!clearOnlyDirtyBoxes_) {
    fb.forgetDirtyBoxes();
  } else if (pendingClear) {
    dirty = fb.dirtyBoxesForClear(grid.tileSize(), grid.tileCount(), *pendingClear);
  } else {
    dirty = fb.dirtyBoxesForDraw(grid.tileSize(), grid.tileCount());
  }
  // The part of tile `tile` that a clear must write.
  auto boxToClear = [&](std::size_t tile) {
    const TileRect whole = grid.tileRect(tile);
    return dirty.empty() ? whole : intersect(dirty[tile], whole);
  };
  if (pendingClear) {
    stats_.tilesClean += clearTiles(fb, grid, *pendingClear, dirty, tileEmpty);
    stats_.msClear += timer.lapMs();
  }
  // One task per tile that some triangle of the chunks touches: the only
  // ones with work (a batch of a large mesh touches a band of the screen;
  // tasks over every tile would leave the work of the band to whichever
  // thread's share of the range it fell in).
  const CoverDeferredFn cover = coverDeferredKernel(isa_);
  const ShadeDeferredFn shade = shadeDeferredKernel<FS>(isa_);
  const std::uint32_t* const busy = busyTiles_.data();
  tilesBehindPerWorker_.assign(workers, 0);
  tilesCleanPerWorker_.assign(workers, 0);
  arena_.parallelForWorkers(busyTiles_.size(), 1, [&](std::size_t worker, std::size_t begin, std::size_t end) {
    TileScratch& scratch = tileScratch_[worker];
    std::uint64_t tilesBehind = 0, tilesClean = 0;
    for (std::size_t b = begin; b < end; ++b) {
      const std::size_t tile = busy[b];
      TileJob job{grid.tileRect(tile), tile, chunks, state.depth, fb.hasPrimitiveIds()};
      if (pendingClear) {
        // A tile the draw writes whole is not cleared first
        // (depth_bounds.h tileWrittenWhole): its planes are written once instead of twice.
        if constexpr (!ShadesEveryFragment<FS>) job.depthPassesEverywhere = tileWrittenWhole(job, *pendingClear);
        if (!job.depthPassesEverywhere) {
          if (const PixelBox box = boxToClear(tile); !box.empty()) {
            fb.clearRect(box.x0, box.y0, box.x1, box.y1, *pendingClear);
          } else {
            ++tilesClean;
          }
        }
        if (!dirty.empty()) dirty[tile] = kEmptyBox;
      }
      if (rejectsBehind) {
        float& bound = depthBounds[tile];
        // Unknown after an earlier draw wrote the tile: one pass over its
        // depths, which the kernels would read anyway, and known for the
        // draws after this one as long as none writes the tile. Not in a
        // draw's later batches: a mesh's next band of triangles is rarely
        // behind the last one (the 4.2M-triangle sphere's 32 batches would
        // read their tiles' depths for nothing).
        if (bound != bound && firstBatch) bound = storedDepthMax(fb, job.rect);
        job.storedDepthBound = bound;
        if (chunksBehindInTile(job, bound)) {
          fragmentsPerTile[tile] = 0;
          ++tilesBehind;
          continue;
        }
      }
      if (writesDepth) {
        depthBounds[tile] = std::numeric_limits<float>::quiet_NaN();  // written: unknown, unless the kernel knows
        job.depthBoundOut = &depthBounds[tile];
      }
      if constexpr (ShadesEveryFragment<FS>) {
        if (!dirty.empty()) dirty[tile] = unite(dirty[tile], boxWrittenInTile(job));
        fragmentsPerTile[tile] = rasterizeImmediateBody<FS>(job, fs, fb);
      } else {
        cover(job, fb, scratch, kEveryTilePath);
        if (!dirty.empty()) dirty[tile] = unite(dirty[tile], scratch.boxWritten);
        fragmentsPerTile[tile] = shade(job, scratch, &fs, fb);
      }
    }
    tilesBehindPerWorker_[worker] += tilesBehind;
    tilesCleanPerWorker_[worker] += tilesClean;
  });
  for (std::uint64_t n : tilesBehindPerWorker_) stats_.tilesBehind += n;
  for (std::uint64_t n : tilesCleanPerWorker_) stats_.tilesClean += n;
  fb.dropPendingClear();
  for (std::size_t tile = 0; tile < grid.tileCount(); ++tile) stats_.fragmentsShaded += fragmentsPerTile[tile];
  stats_.msRaster += timer.lapMs();
}

}  // namespace tessera::raster
