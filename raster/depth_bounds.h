// depth_bounds.h — conservative bounds on the window depths the back end
// computes for a triangle over a rectangle, and the decisions taken on them:
// a tile left out of a draw behind its stored depths (chunksBehindInTile,
// Framebuffer::tileDepthBounds), a covered tile's depth test that passes or
// fails everywhere for sure, and a tile whose deferred clear can be left out
// (tileWrittenWhole).
#pragma once

#include <cstdint>
#include <cstring>
#include <limits>
#include <span>

#include "raster/framebuffer.h"
#include "raster/lanes.h"
#include "raster/raster_state.h"
#include "raster/setup.h"
#include "raster/tile_job.h"

namespace tessera::raster {

// The relative margin of every depth bound below: a computed depth is
// within a factor 1 +- kDepthRoundingMargin of the exact one (the argument
// follows).
inline constexpr double kDepthRoundingMargin = 0x1p-20;

// Bounds on the window depths the rasterizer computes for a triangle inside
// a rectangle it covers. A pixel's depth, z = fl(fl(fl(w0 z0) + fl(w1 z1)) +
// fl(w2 z2)) with w_k = fl(fl(E_k) s) and s = fl(1 / 2A), is within a factor
// (1 +- 2^-24)^7, so strictly within 1 +- 2^-20, of the exact
// z = sum_k (E_k / 2A) z_k when every z_k >= 0 (each rounding multiplies by
// a factor in [1 - 2^-24, 1 + 2^-24], and no term is negative); the exact z
// is affine in the pixel, so its extremes over the rectangle are at corners,
// computed here in double (relative error ~2^-50, inside the margin).
// Returns false where a z_k is negative or NaN (no bound).
inline bool depthBoundsInRect(const SetupTriangle& t, const TileRect& rect, double& lowest, double& highest) {
  for (float z : t.zWindow) {
    if (!(z >= 0.0f)) return false;
  }
  lowest = 1e300;
  highest = 0.0;
  for (int corner = 0; corner < 4; ++corner) {
    const int x = corner & 1 ? rect.x1 - 1 : rect.x0, y = corner & 2 ? rect.y1 - 1 : rect.y0;
    double e[3];
    for (int k = 0; k < 3; ++k) e[k] = double(edgeValueAt(t.edge[k], x, y));  // exact (below 2^49)
    // E_0 + E_1 + E_2 = 2A at every point (the three sub-triangles).
    const double z = (e[0] * t.zWindow[0] + e[1] * t.zWindow[1] + e[2] * t.zWindow[2]) / (e[0] + e[1] + e[2]);
    lowest = z < lowest ? z : lowest;
    highest = z > highest ? z : highest;
  }
  lowest *= 1.0 - kDepthRoundingMargin;
  highest *= 1.0 + kDepthRoundingMargin;
  return true;
}

// Whether every fragment the triangle has in `rect` (which it covers)
// passes `func` against a stored depth of `stored` for certain
// (depthBoundsInRect). Only Less, LEqual and Always can answer true.
inline bool depthPassesInRect(const SetupTriangle& t, const TileRect& rect, DepthFunc func, float stored) {
  if (func == DepthFunc::Always) return true;
  if (func != DepthFunc::Less && func != DepthFunc::LEqual) return false;
  double lowest, highest;
  if (!depthBoundsInRect(t, rect, lowest, highest)) return false;
  return func == DepthFunc::Less ? highest < double(stored) : highest <= double(stored);
}

// Whether fragments no nearer than `lowest` fail Less or LEqual against
// stored depths whose largest is `storedMax` (NaN depths fail anyway): false
// for a NaN `storedMax`.
inline bool failsAgainstAll(DepthFunc func, double lowest, float storedMax) {
  return func == DepthFunc::Less ? lowest >= double(storedMax) : lowest > double(storedMax);
}

// Whether every fragment the triangle has in `rect` (which it covers) fails
// `func` against stored depths whose largest is `storedMax` (NaN depths
// fail Less and LEqual anyway) for certain. Only Less and LEqual can answer
// true.
inline bool depthFailsInRect(const SetupTriangle& t, const TileRect& rect, DepthFunc func, float storedMax) {
  if (func != DepthFunc::Less && func != DepthFunc::LEqual) return false;
  double lowest, highest;
  if (!depthBoundsInRect(t, rect, lowest, highest)) return false;
  return failsAgainstAll(func, lowest, storedMax);
}

// The largest stored depth of a rectangle, NaN depths left out (-infinity
// if every one is NaN). Takes the framebuffer non-const for its row
// pointers (the const accessor returns values). In 4-float vectors: the
// pipeline calls it from baseline code, where GCC splits FloatLanes' 8
// lanes through the stack (a quarter of a front-to-back layer frame);
// 16 bytes is one SSE register there and a part of one on every target.
inline float storedDepthMax(Framebuffer& fb, const TileRect& rect) {
  using Float4 = float __attribute__((vector_size(16)));
  constexpr float kLowest = -std::numeric_limits<float>::infinity();
  const int width = rect.x1 - rect.x0, whole = width - width % 8;
  Float4 highest[2] = {{kLowest, kLowest, kLowest, kLowest}, {kLowest, kLowest, kLowest, kLowest}};
  float tail = kLowest;
  for (int y = rect.y0; y < rect.y1; ++y) {
    const float* row = fb.depthRow(rect.x0, y);
    for (int x = 0; x < whole; x += 8) {
      for (int h = 0; h < 2; ++h) {
        Float4 stored;
        std::memcpy(&stored, row + x + 4 * h, sizeof stored);
        highest[h] = stored > highest[h] ? stored : highest[h];  // a NaN stored depth keeps `highest`
      }
    }
    for (int x = whole; x < width; ++x) tail = lanesMax(row[x], tail);
  }
  float result = tail;
  for (int h = 0; h < 2; ++h) {
    for (int l = 0; l < 4; ++l) result = lanesMax(highest[h][l], result);
  }
  return result;
}

// Whether every fragment of every triangle binned to the tile fails the
// depth test (Less or LEqual) against stored depths whose largest is
// `storedMax`, for sure, from the chunks' lowest vertex depths alone
// (SetupChunk::lowestDepth): a covered pixel's exact depth is a convex
// combination of its triangle's vertex depths, so at least their smallest,
// and the computed one is within a factor 1 +- 2^-20 of it
// (depthBoundsInRect, for depths >= 0; lowestDepth is -infinity
// otherwise). A NaN `storedMax` answers false.
inline bool chunksBehindInTile(const TileJob& job, float storedMax) {
  for (const SetupChunk& chunk : job.chunks) {
    if (chunk.bin(job.tile).empty()) continue;
    if (!failsAgainstAll(job.depth.func, double(chunk.lowestDepth) * (1.0 - kDepthRoundingMargin), storedMax)) {
      return false;
    }
  }
  return true;
}

// Whether a tile's deferred clear can be left out: its only triangle (over
// all chunks) covers it, writes depth, and passes the depth test against the
// clear value at every pixel for sure, so the draw writes every pixel of
// every plane. The pipeline then sets TileJob::depthPassesEverywhere and
// does not clear the tile. The tile's width must be a multiple of 16, so
// that the covered-tile path takes it at every packet width.
inline bool tileWrittenWhole(const TileJob& job, const ClearValues& clear, const TilePaths& paths = kEveryTilePath) {
  if (!job.depth.test || !job.depth.write || !paths.fuseSingleTriangle || !paths.coveredTile) return false;
  if ((job.rect.x1 - job.rect.x0) % kWideLanes != 0) return false;
  const SetupTriangle* only = nullptr;
  for (const SetupChunk& chunk : job.chunks) {
    const std::span<const std::uint32_t> bin = chunk.bin(job.tile);
    if (bin.empty()) continue;
    if (only != nullptr || bin.size() > 1) return false;
    only = &chunk.triangles[bin.front()];
  }
  return only != nullptr && triangleCoversRect(*only, job.rect) &&
         depthPassesInRect(*only, job.rect, job.depth.func, clear.depth);
}

}  // namespace tessera::raster
