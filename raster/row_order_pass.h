// row_order_pass.h — deferred pass 2 in row order, for fragment shaders whose
// packets may mix triangles (kPacketsMayMixTriangles, shader_api.h) in tiles
// of few, large triangles: the tile's owner array (pass 1's record of the
// last fragment written at each pixel) is read run by run, N contiguous
// pixels of one row at a time, and each run is shaded as one packet whose
// lanes take their own triangle's weights and varying constants. Every
// packet is then a contiguous run (whole runs of 8 are single stores), and
// no pixel is scanned, gathered or packed per triangle: the per-triangle
// order (shade_pass.h) shaded the 960-triangle sphere's fragments at 1.8x
// the per-pixel cost of a full-screen layer, from the scans of each
// triangle's box, the gathered rows at its edges and their lane-by-lane
// stores (perf, 1 thread: packets of gathered pixels and their weights were
// 28 % of pass 2, the scans 24 %).
// Bytes: a lane's weights are computed from its pixel's exact edge values
// and rounded once (weightsOfRow's arithmetic), its varyings by
// interpolateVaryings' operations on its own triangle's constants, and the
// shader's result is a function of the lane's varyings, its pixel and the
// packet's facing (shader_api.h): the bits of the per-triangle order.
// Packets have one facing: a run with pixels of both is shaded twice, each
// time storing the lanes of one facing.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>

#include "raster/fragment_store.h"
#include "raster/interpolation.h"
#include "raster/lane_masks.h"
#include "raster/shader_api.h"
#include "raster/tile_job.h"

namespace tessera::raster {

// Whether pass 2 takes the row order for N-lane runs in a tile after pass 1
// (scratch.slots its triangles, scratch.boxWritten the box they wrote in):
// the scratch row holds whole runs, and the box has at least
// kRowOrderBoxPixelsPerTriangle pixels per triangle (otherwise a run mixes many triangles, and each
// costs its weights and constants once more; the per-triangle order with
// mixed packets of small triangles is cheaper there).
inline constexpr int kRowOrderBoxPixelsPerTriangle = 256;
inline bool prefersRowOrder(const TileScratch& scratch, const TileRect& rect, int n) {
  const PixelBox& box = scratch.boxWritten;
  if (box.empty() || (1 << scratchStrideShift(rect)) % n != 0) return false;
  const std::int64_t area = std::int64_t(box.x1 - box.x0) * (box.y1 - box.y0);
  return area >= std::int64_t(scratch.slots.size()) * kRowOrderBoxPixelsPerTriangle;
}

// Screen weights of triangle t at the N pixels (xs .. xs + N - 1, y), as
// weightsOfRow computes them 8 at a time: the exact edge value at each
// centre (integers below 2^49, exact in double), rounded once to float,
// times 1 / (2 area).
template <int N>
inline void weightsOfRun(const SetupTriangle& t, int xs, int y, BasicFloatLanes<N> (&weights)[3]) {
  constexpr int kRuns = N / kLanes;
  for (int k = 0; k < 3; ++k) {
    const EdgeFunction& e = t.edge[k];
    const double first = double(edgeValueAt(e, xs, y)), stepX = double(e.a * kSubpixelOne);
    FloatLanes parts[kRuns];
    for (int r = 0; r < kRuns; ++r) {
      const DoubleVector value = first + stepX * (kLaneIndices + double(r * kLanes));
      parts[r] = FloatLanes(__builtin_convertvector(value, FloatVector));
    }
    weights[k] = concatLanes<N>(parts) * BasicFloatLanes<N>(t.invDoubleArea);
  }
}

// Pass 2 of a tile in row order (prefersRowOrder; the caller checked
// PacketsMayMixTriangles<FS>). Returns the number of fragments shaded.
template <class FS, int N, bool kFma = (N == kWideLanes)>
std::uint64_t shadeOwnersInRowOrder(const TileJob& job, const TileScratch& scratch, const FS& fs, Framebuffer& fb) {
  constexpr int kVaryings = kVaryingFloats<typename FS::template Varyings<float>>;
  using L = BasicFloatLanes<N>;
  using Int = BasicMaskVector<N>;
  const TileRect& rect = job.rect;
  const int shift = scratchStrideShift(rect);
  const PixelBox& box = scratch.boxWritten;
  // Runs start at multiples of N from the tile's left edge: the scratch row
  // (a power of two, a multiple of N: prefersRowOrder) holds each whole,
  // and its columns past the tile are kNone, so they are never shaded.
  const int firstColumn = rect.x0 + (box.x0 - rect.x0) / N * N;
  Int laneX;
  for (int l = 0; l < N; ++l) laneX[l] = l;
  const Int none = Int{} + std::int32_t(TileScratch::kNone);
  std::uint64_t shaded = 0;
  BasicFragmentContext<N> ctx;
  std::uint32_t laneIds[N];
  // Varying constants by permutation: with at most N slots (every row-order
  // tile of the default 64-pixel tiles: prefersRowOrder allows 4096 / 256 =
  // 16), lane s of a per-tile table holds slot s's value of each constant, and
  // a run takes each constant in one lane permutation by its owners, however
  // many triangles it mixes. The selects below instead broadcast and select
  // all 21 constants of Phong once more per triangle of the run (the
  // 960-triangle sphere: 1.8 triangles a run; its raster stage 6 % faster
  // with the tables). The same values in the same lanes, so the same bits;
  // lanes past the slots repeat slot 0's constants. 16-lane runs only: in the
  // AVX2 kernels' 8-lane runs the tables made the sphere 14 % slower (4.66 ->
  // 5.37 ms at 1 thread: GCC's code for the loop around them).
  constexpr bool kMayPermute = kVaryings > 0 && N == kWideLanes;
  const bool permuteConstants = kMayPermute && scratch.slots.size() <= std::size_t(N);
  TriangleVaryings<N, kVaryings> slotTable;
  if constexpr (kMayPermute) {
    if (permuteConstants) {
      for (int s = 0; s < N; ++s) {
        const TileScratch::Slot& slot = scratch.slots[std::size_t(s) < scratch.slots.size() ? std::size_t(s) : 0];
        slotTable.setLane(s, *slot.chunk, slot.triangle);
      }
    }
  }
  for (int y = box.y0; y < box.y1; ++y) {
    const std::uint32_t* row = scratch.owner.data() + (std::size_t(y - rect.y0) << shift);
    for (int xs = firstColumn; xs < box.x1; xs += N) {
      Int owners;
      std::memcpy(&owners, row + (xs - rect.x0), sizeof owners);
      const LaneMask covered = bitsFromLanesOf(BasicBoolLanes<N>{owners != none});
      if (covered == 0) continue;
      // Each triangle of the run in turn: its weights and constants into
      // its lanes (the first fills every lane: finite values where no
      // triangle owns the pixel, never stored).
      L weights[3];
      TriangleVaryings<N, kVaryings> constants;
      Int ids;
      LaneMask front = 0;
      for (LaneMask rest = covered, first = 1; rest != 0; first = 0) {
        const std::uint32_t slot = std::uint32_t(owners[std::countr_zero(rest)]);
        const SetupChunk& chunk = *scratch.slots[slot].chunk;
        const std::uint32_t triangle = scratch.slots[slot].triangle;
        const SetupTriangle& t = chunk.triangles[triangle];
        const BasicBoolLanes<N> mine{owners == std::int32_t(slot)};
        const LaneMask bits = bitsFromLanesOf(mine);
        rest &= ~bits;
        if (t.frontFacing) front |= bits;
        L w[3];
        weightsOfRun<N>(t, xs, y, w);
        const Int id = Int{} + std::int32_t(t.primitiveId);
        if (first) {
          for (int k = 0; k < 3; ++k) weights[k] = w[k];
          ids = id;
        } else {
          for (int k = 0; k < 3; ++k) weights[k] = lanesSelect(mine, w[k], weights[k]);
          ids = (mine.v & id) | (~mine.v & ids);
        }
        if constexpr (kVaryings > 0) {
          for (int k = 0; k < 3 && !permuteConstants; ++k) {
            const float* v = chunk.vertexVaryings(triangle, k);
            if (first) {
              constants.invW[k] = L(t.invW[k]);
              for (int j = 0; j < kVaryings; ++j) constants.vary[k][j] = L(v[j]);
            } else {
              constants.invW[k] = lanesSelect(mine, L(t.invW[k]), constants.invW[k]);
              for (int j = 0; j < kVaryings; ++j) constants.vary[k][j] = lanesSelect(mine, L(v[j]), constants.vary[k][j]);
            }
          }
        }
      }
      if constexpr (kMayPermute) {
        if (permuteConstants) {
          // Lane l takes slot owners[l]'s constants (an owner of kNone
          // takes slot kNone mod N's: finite, never stored).
          for (int k = 0; k < 3; ++k) {
            constants.invW[k] = L(__builtin_shuffle(slotTable.invW[k].v, owners));
            for (int j = 0; j < kVaryings; ++j) constants.vary[k][j] = L(__builtin_shuffle(slotTable.vary[k][j].v, owners));
          }
        }
      }
      if (covered != kAllLanesOf<N>) {  // lanes no triangle owns: 1/3, finite downstream (coverTriangle's rule)
        const BasicBoolLanes<N> on{owners != none};
        for (int k = 0; k < 3; ++k) weights[k] = lanesSelect(on, weights[k], L(1.0f / 3.0f));
      }
      const Int px = laneX + xs, py = Int{} + y;
      std::memcpy(ctx.x, &px, sizeof px);
      std::memcpy(ctx.y, &py, sizeof py);
      std::memcpy(laneIds, &ids, sizeof laneIds);
      ctx.primitiveId = laneIds[std::countr_zero(covered)];  // such shaders do not read it (shader_api.h)
      for (int facing = 1; facing >= 0; --facing) {
        const LaneMask mask = facing ? front : covered & ~front;
        if (mask == 0) continue;
        ctx.frontFacing = facing == 1;
        ctx.mask = mask;
        L rgba[4];
        shadeLanes(constants, weights, ctx, fs, rgba);
        storePacket<N, kFma>(rgba, ctx.primitiveId, ctx, fb, job.writePrimitiveIds, laneIds);
      }
      shaded += std::uint64_t(std::popcount(covered));
    }
  }
  return shaded;
}

}  // namespace tessera::raster
