// shade_pass.h — the deferred order's pass 2 (compiled per fragment
// shader): every visible pixel that pass 1 recorded is shaded exactly once,
// in packets filled with pixels of one triangle (or, for shaders that allow
// it, of several small triangles of one facing: mixed_packets.h). Because
// shading has no side effects and nothing blends, a pixel's colour is the
// shader's function of the last fragment written there either way, so this
// equals shading every fragment bit for bit, while it shades no hidden
// fragment and fills packets even for triangles a few pixels wide. A tile
// with one triangle takes one pass (tile_fast_paths.h).
#pragma once

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "raster/coverage.h"
#include "raster/fragment_store.h"
#include "raster/interpolation.h"
#include "raster/lane_masks.h"
#include "raster/mixed_packets.h"
#include "raster/row_order_pass.h"
#include "raster/shader_api.h"
#include "raster/tile_fast_paths.h"
#include "raster/tile_job.h"
#include "raster/tile_kernels.h"

namespace tessera::raster {

// Calls visit(xs, y, mine, bits) for every run of 8 pixels (xs .. xs + 7,
// y), xs = first, first + 8, ... up to x1, of the rows y0 .. y1, in which the
// tile's owner array holds `slotLanes` at some pixel; `mine` has those lanes
// set, `bits` is their mask. `first` is x0 rounded down to a block (block
// rows), or for a box at most 8 wide any column with [x0, x1] inside
// [first, first + 8) inside the tile (firstRunColumn). Pass 2's one scan of
// a triangle's pixels, for both kinds of packet.
template <class Visit>
inline void forEachOwnedBlockRow(const TileScratch& scratch, const TileRect& rect, int shift, int first, int x1, int y0,
                                 int y1, const MaskVector& slotLanes, Visit&& visit) {
  for (int y = y0; y <= y1; ++y) {
    const std::uint32_t* row = scratch.owner.data() + (std::size_t(y - rect.y0) << shift);
    for (int xs = first; xs <= x1; xs += kBlockSize) {
      MaskVector owner;
      std::memcpy(&owner, row + (xs - rect.x0), sizeof owner);
      const BoolLanes mine{owner == slotLanes};
      const LaneMask bits = bitsFromLanes(mine);
      if (bits != 0) visit(xs, y, mine, bits);
    }
  }
}

// Where pass 2 scans a triangle's box [x0, x1] of a tile: a box at most 32
// pixels wide is the fewest runs of 8 per row that hold it, the first from
// x0 (moved left to end at the tile's right edge), as in pass 1's runs per
// row, so a triangle that straddles block boundaries (most of a dense
// mesh's) is not visited, weighted and interpolated as one more partial
// block row per row; otherwise block rows from x0 rounded down to a block.
// Tiles too narrow for the runs take block rows.
inline int firstRunColumn(const TileRect& rect, int x0, int x1) {
  const int width = ((x1 - x0) / kLanes + 1) * kLanes;
  if (width <= kMaxRunsPerRow * kLanes && rect.x1 - rect.x0 >= width) return x0 < rect.x1 - width ? x0 : rect.x1 - width;
  return x0 - x0 % kBlockSize;
}

// Appends the pixels of block row (xs .. xs + 7, y) whose bits are set to
// x[count ..], y[count ..] in lane order and advances count by their number.
// All 8 candidates are written (kSetLaneOrder), so both arrays need 8 slots
// past the count: the same pixels in the same order as a loop over the set
// bits, with no branch on them.
inline void appendSetPixels(LaneMask bits, int xs, int y, int* x, int* rows, int& count) {
  const MaskVector columns = setLaneIndices(bits) + xs, row = MaskVector{} + y;
  std::memcpy(x + count, &columns, sizeof columns);
  std::memcpy(rows + count, &row, sizeof row);
  count += std::popcount(bits);
}

// Deferred order, pass 2 of a tile with several triangles, in triangle
// order: shades each visible pixel once, in packets of N pixels of one
// triangle (N = 8, or 16 where the target has 16-lane
// registers and the shader takes WideFloatLanes): per triangle, its box's
// block rows are scanned for the pixels it owns; block rows owned whole
// become runs of contiguous lanes (N / 8 runs per packet), the rest are
// gathered N at a time (a pixel's result does not depend on its packet, its
// lane or N). Weights are recomputed exactly (weightsOfRow /
// weightsOfPixels). Returns the number of fragments shaded.
// kFma: the RGBA8 pack's form (lanesPackUnorm8), true only where the
// target has the FMA (the AVX2 and AVX-512 kernels). Paths (Pass2Paths):
// how it calls shadeQueuedPacket for the queues' last packets.
template <class FS, int N, bool kFma, class Paths>
std::uint64_t shadeTrianglesInOrder(const TileJob& job, const TileScratch& scratch, const FS& fs, Framebuffer& fb) {
  constexpr int kVaryings = kVaryingFloats<typename FS::template Varyings<float>>;
  constexpr int kRuns = N / kLanes;
  using L = BasicFloatLanes<N>;
  const TileRect& rect = job.rect;
  const int shift = scratchStrideShift(rect);
  std::uint64_t shaded = 0;
  using MixedQueue = MixedPacketQueue<N, kVaryings>;
  MixedQueue queues[2];  // [frontFacing]: a packet has one facing
  const std::size_t slotCount = scratch.slots.size();
  for (std::size_t s = 0; s < slotCount; ++s) {
    const SetupChunk& chunk = *scratch.slots[s].chunk;
    const std::uint32_t triangle = scratch.slots[s].triangle;
    const SetupTriangle& t = chunk.triangles[triangle];
    const int x0 = t.minX > rect.x0 ? t.minX : rect.x0, x1 = t.maxX < rect.x1 - 1 ? t.maxX : rect.x1 - 1;
    const int y0 = t.minY > rect.y0 ? t.minY : rect.y0, y1 = t.maxY < rect.y1 - 1 ? t.maxY : rect.y1 - 1;
    if (x0 > x1 || y0 > y1) continue;
    const MaskVector slotLanes = MaskVector{} + std::int32_t(s);
    if constexpr (PacketsMayMixTriangles<FS>) {
      if ((x1 - x0 + 1) * (y1 - y0 + 1) <= kMixedPacketBoxPixels) {
        // The triangle's visible pixels first, in scan order and packed
        // (a row of a thin triangle has 1 to 3 of them), then weighted and
        // interpolated 8 at a time: interpolating each row's 8 candidates
        // used a quarter of the lanes on the bunny, whose triangles are
        // mostly 9 or 10 rows tall.
        int pixelX[kMixedPacketBoxPixels + kLanes], pixelY[kMixedPacketBoxPixels + kLanes];
        int pixels = 0;
        forEachOwnedBlockRow(scratch, rect, shift, firstRunColumn(rect, x0, x1), x1, y0, y1, slotLanes,
                             [&](int xs, int y, const BoolLanes&, LaneMask bits) {
                               appendSetPixels(bits, xs, y, pixelX, pixelY, pixels);
                             });
        if (pixels == 0) continue;
        {  // lanes past the last pixel repeat the first: finite weights, never queued
          const MaskVector firstX = MaskVector{} + pixelX[0], firstY = MaskVector{} + pixelY[0];
          std::memcpy(pixelX + pixels, &firstX, sizeof firstX);
          std::memcpy(pixelY + pixels, &firstY, sizeof firstY);
        }
        const TriangleVaryings<kLanes, kVaryings> interpolation8(chunk, triangle);
        MixedQueue& q = queues[t.frontFacing ? 1 : 0];
        for (int first = 0; first < pixels; first += kLanes) {
          FloatLanes w[3];
          weightsOfPixels(t, pixelX + first, pixelY + first, w);
          FloatLanes vary[MixedQueue::kArrays];
          if constexpr (kVaryings > 0) interpolateVaryings(interpolation8, w, vary);
          q.appendPixels(pixels - first < kLanes ? pixels - first : kLanes, vary, pixelX + first, pixelY + first,
                         t.primitiveId);
          if (q.count >= N) {
            // Inlined here: a call per packet cost the bunny 4-5 % (the
            // final packets below are one or two a tile).
            shaded += shadeQueuedPacket<FS, N, kVaryings, kFma>(q, N, t.frontFacing, fs, fb, job.writePrimitiveIds);
            q.dropPacket();
          }
        }
        continue;
      }
    }
    const TriangleVaryings<N, kVaryings> interpolation(chunk, triangle);

    // Whole owned block rows, kRuns per packet. The lane arrays of both
    // contexts are left uninitialized: every lane is written before a packet
    // is shaded (the flushes fill the unused ones), and zeroing 256 bytes per
    // triangle and tile was a tenth of pass 2 for triangles of ~10 pixels.
    BasicFragmentContext<N> runs;
    runs.primitiveId = t.primitiveId;
    runs.frontFacing = t.frontFacing;
    runs.mask = 0;
    FloatLanes runWeights[3][kRuns];
    int runCount = 0;
    auto flushRuns = [&] {
      for (int r = runCount; r < kRuns; ++r) {  // unused runs repeat the first: finite, never written
        repeatFirstRun(runs, r * kLanes);
        for (int k = 0; k < 3; ++k) runWeights[k][r] = runWeights[k][0];
      }
      runs.mask = kAllLanesOf<N> >> (N - runCount * kLanes);
      const L weights[3] = {concatLanes<N>(runWeights[0]), concatLanes<N>(runWeights[1]), concatLanes<N>(runWeights[2])};
      shadePacket<N, kVaryings, FS, kFma>(interpolation, weights, runs, fs, fb, job.writePrimitiveIds);
      shaded += std::uint64_t(runCount * kLanes);
      runCount = 0;
    };

    // Pixels of partly owned block rows, gathered N at a time (gatherX/Y
    // hold up to N - 1 + 8: a row's 8 candidates land past the count).
    int gatherX[N + kLanes], gatherY[N + kLanes];
    int gathered = 0;
    BasicFragmentContext<N> pending;
    pending.primitiveId = t.primitiveId;
    pending.frontFacing = t.frontFacing;
    pending.mask = 0;
    int pendingCount = 0;
    auto flushPending = [&] {
      for (int l = pendingCount; l < N; ++l) {  // unused lanes repeat the first pixel: finite, never written
        pending.x[l] = pending.x[0];
        pending.y[l] = pending.y[0];
      }
      pending.mask = kAllLanesOf<N> >> (N - pendingCount);
      FloatLanes parts[3][kRuns];
      for (int r = 0; r < kRuns; ++r) {
        FloatLanes w[3];
        weightsOfPixels(t, pending.x + r * kLanes, pending.y + r * kLanes, w);
        for (int k = 0; k < 3; ++k) parts[k][r] = w[k];
      }
      const L weights[3] = {concatLanes<N>(parts[0]), concatLanes<N>(parts[1]), concatLanes<N>(parts[2])};
      shadePacket<N, kVaryings, FS, kFma>(interpolation, weights, pending, fs, fb, job.writePrimitiveIds);
      shaded += std::uint64_t(pendingCount);
      pendingCount = 0;
    };
    // The first `count` gathered pixels as the pending packet.
    auto flushGathered = [&](int count) {
      std::memcpy(pending.x, gatherX, sizeof(int) * std::size_t(count));
      std::memcpy(pending.y, gatherY, sizeof(int) * std::size_t(count));
      pendingCount = count;
      flushPending();
    };

    forEachOwnedBlockRow(scratch, rect, shift, firstRunColumn(rect, x0, x1), x1, y0, y1, slotLanes,
                         [&](int xs, int y, const BoolLanes& mine, LaneMask bits) {
      if (bits == kAllLanes) {
        setRunCoordinates(runs, runCount * kLanes, xs, y);
        FloatLanes w[3];
        weightsOfRow(t, xs, y, mine, w);
        for (int k = 0; k < 3; ++k) runWeights[k][runCount] = w[k];
        if (++runCount == kRuns) flushRuns();
        return;
      }
      appendSetPixels(bits, xs, y, gatherX, gatherY, gathered);
      if (gathered >= N) {
        flushGathered(N);
        gathered -= N;
        for (int k = 0; k < gathered; ++k) {
          gatherX[k] = gatherX[N + k];
          gatherY[k] = gatherY[N + k];
        }
      }
    });
    if (runCount > 0) flushRuns();
    if (gathered > 0) flushGathered(gathered);
  }
  if constexpr (PacketsMayMixTriangles<FS>) {
    for (int facing = 0; facing < 2; ++facing) {
      if (queues[facing].count > 0) {
        shaded += Paths::template queuedPacket<FS, N, kVaryings, kFma>(queues[facing], queues[facing].count,
                                                                       facing == 1, fs, fb, job.writePrimitiveIds);
      }
    }
  }
  return shaded;
}

// How pass 2 calls its paths: the entries of TESSERA_PASS2_PATH_ENTRIES,
// each forwarding to its path with Self as the Paths of the paths it calls
// in turn. Pass2Paths declares them plain: GCC inlines them or not as it
// likes. A per-target kernel file declares them in its own struct with an
// attribute that makes each a flattened, never inlined function for its
// target (raster/kernel_targets.h, TESSERA_PATH_TARGET_*): the shader is
// then inlined into each of pass 2's eight shading sites inside functions
// of one path each, not all eight in one function per shader, which GCC
// compiled in 33-50 % less time (its register allocation and data-flow
// passes grow faster than the function). A call per tile and path.
#define TESSERA_PASS2_PATH_ENTRIES(Self, ATTR)                                                                    \
  template <class FS, int N, bool kFma>                                                                           \
  ATTR static std::uint64_t singleTriangle(const ::tessera::raster::TileJob& job,                                  \
                                           const ::tessera::raster::TileScratch::Slot& slot, const FS& fs,         \
                                           ::tessera::raster::Framebuffer& fb,                                     \
                                           const ::tessera::raster::TilePaths& paths) {                            \
    return ::tessera::raster::shadeSingleTriangle<FS, N, kFma, Self>(job, slot, fs, fb, paths);                    \
  }                                                                                                               \
  template <class FS, int N, bool kDepthPassesEverywhere, bool kFma>                                              \
  ATTR static std::uint64_t coveredTile(const ::tessera::raster::TileJob& job,                                     \
                                        const ::tessera::raster::SetupChunk& chunk, std::uint32_t triangle,        \
                                        const FS& fs, ::tessera::raster::Framebuffer& fb) {                        \
    return ::tessera::raster::shadeCoveredTile<FS, N, kDepthPassesEverywhere, kFma>(job, chunk, triangle, fs, fb); \
  }                                                                                                               \
  template <class FS, int N, bool kFma>                                                                           \
  ATTR static std::uint64_t rowOrder(const ::tessera::raster::TileJob& job,                                        \
                                     const ::tessera::raster::TileScratch& scratch, const FS& fs,                  \
                                     ::tessera::raster::Framebuffer& fb) {                                         \
    return ::tessera::raster::shadeOwnersInRowOrder<FS, N, kFma>(job, scratch, fs, fb);                            \
  }                                                                                                               \
  template <class FS, int N, bool kFma>                                                                           \
  ATTR static std::uint64_t trianglesInOrder(const ::tessera::raster::TileJob& job,                                \
                                             const ::tessera::raster::TileScratch& scratch, const FS& fs,          \
                                             ::tessera::raster::Framebuffer& fb) {                                 \
    return ::tessera::raster::shadeTrianglesInOrder<FS, N, kFma, Self>(job, scratch, fs, fb);                      \
  }                                                                                                               \
  template <class FS, int N, int kVaryings, bool kFma>                                                            \
  ATTR static std::uint64_t queuedPacket(::tessera::raster::MixedPacketQueue<N, kVaryings>& q, int lanes,          \
                                         bool frontFacing, const FS& fs, ::tessera::raster::Framebuffer& fb,       \
                                         bool writePrimitiveIds) {                                                 \
    return ::tessera::raster::shadeQueuedPacket<FS, N, kVaryings, kFma>(q, lanes, frontFacing, fs, fb,             \
                                                                        writePrimitiveIds);                        \
  }

struct Pass2Paths {
  TESSERA_PASS2_PATH_ENTRIES(Pass2Paths, )
};

// Pass 2 of one tile: the tile's path (one triangle, row order, triangle
// order), called through Paths.
template <class FS, int N = kLanes, bool kFma = (N == kWideLanes), class Paths = Pass2Paths>
std::uint64_t shadeDeferredBody(const TileJob& job, const TileScratch& scratch, const FS& fs, Framebuffer& fb,
                                const TilePaths& paths = kEveryTilePath) {
  static_assert(N == kLanes || N == 2 * kLanes);
  if (scratch.singleTriangle) return Paths::template singleTriangle<FS, N, kFma>(job, scratch.slots.front(), fs, fb, paths);
  if constexpr (PacketsMayMixTriangles<FS>) {
    if (paths.rowOrder && prefersRowOrder(scratch, job.rect, N)) return Paths::template rowOrder<FS, N, kFma>(job, scratch, fs, fb);
  }
  return Paths::template trianglesInOrder<FS, N, kFma>(job, scratch, fs, fb);
}

// Pass 2 of FS compiled with the including translation unit's flags.
template <class FS>
std::uint64_t shadeDeferredPortable(const TileJob& job, const TileScratch& scratch, const void* fs, Framebuffer& fb) {
  return shadeDeferredBody<FS>(job, scratch, *static_cast<const FS*>(fs), fb);
}

// Pass 2's entry for FS: its own per-target table (CompiledPerIsa), else the
// portable instantiation.
template <class FS>
ShadeDeferredFn shadeDeferredKernel(Isa isa) {
  if constexpr (CompiledPerIsa<FS>) {
    return FS::shadeKernel(isa);
  } else {
    (void)isa;
    return &shadeDeferredPortable<FS>;
  }
}

}  // namespace tessera::raster
