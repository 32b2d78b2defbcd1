// rasterize.h — the back end for one tile: hierarchical coverage from exact
// integer edge functions, window depth and the early depth test,
// perspective-correct interpolation of the declared varyings, the fragment
// shader, and the framebuffer write (colour clamped to [0, 1], NaN -> 0).
//
// Coverage. A tile is walked in blocks of 8x8 pixels aligned to multiples of
// 8 in window coordinates (tiles are multiples of 8, so a block never
// straddles two tiles). Per block and edge, the edge value at the block's
// first pixel centre is computed exactly in int64; its minimum and maximum
// over the block's 64 centres follow from the signs of the steps. A block
// outside some edge is rejected; a block inside all three is fully covered
// and runs no per-pixel edge test; otherwise only the edges that cross the
// block are tested per pixel, one block row (8 lanes) at a time.
// Bit budget of the per-pixel test (the llvmpipe idea of block-relative
// values): an edge crosses a block only when its value v at the block origin
// satisfies |v - threshold| <= 7 (|a| + |b|) * 256, and a pixel of the block
// adds at most the same again. When |a| + |b| < 2^19 for every edge
// (SetupTriangle::blockEdges32: edges shorter than 2048 pixels in |dx|+|dy|)
// both are below 7 * 2^27 < 2^30, so v - threshold and every pixel's value
// fit in int32 with a factor 2 to spare; larger triangles take the same code
// in int64 (setup.h bounds every edge value below 2^49). The covered set is
// exactly the pixels with E > threshold for all three edges, as before.
// Narrow triangles: in the deferred first pass, a triangle whose box inside
// the tile is at most 8 pixels wide skips the block walk and covers one run
// of 8 lanes per row of its box (coverSmallTriangleOwners, with its own
// bound).
//
// Screen weights. A covered pixel's weight of vertex k is float(E_k) / (2
// area) with E_k its exact edge value; E_k is evaluated in double, where it
// is exact (an integer below 2^49 < 2^53), so float(E_k) is the one correct
// rounding on every target. Depth and the varyings use these weights.
//
// Two shading orders, chosen per fragment shader (shader_api.h):
// - deferred (default): the tile's triangles are first all rasterized for
//   coverage and depth in submission order, recording for each pixel the last
//   triangle that wrote it and its screen weights there; then every visible
//   pixel is shaded exactly once, in packets filled with pixels of one
//   triangle (or, for shaders that allow it, of several small triangles of
//   one facing: MixedPacketQueue). Because shading has no side effects and
//   nothing blends, a pixel's colour is the shader's function of the last
//   fragment written there either way, so this equals shading every fragment
//   bit for bit, while it shades no hidden fragment and fills packets even
//   for triangles a few pixels wide. The first pass does not depend on the shader
//   (coverDeferred, compiled once per instruction set in tile_kernels); the
//   second (shadeDeferred) is compiled per shader. A tile with one triangle
//   takes one pass (shadeSingleTriangle); one that the triangle covers whole
//   is shaded in rows of packets with no coverage test (shadeCoveredTile),
//   and not even cleared first where the depth test passes for sure against
//   a pending clear (tileWrittenWhole): a full-screen layer's tiles.
// - immediate: every fragment that passes the depth test is shaded at once,
//   packets being the covered pixels of one 8-pixel block row.
// Every value of a pixel is computed from that pixel's exact edge values, so
// it depends neither on the tile size, nor on the packet the pixel lands in,
// nor on the order tiles run in: the output is bit-identical for any thread
// count and tile size, and (isa.h) for every instruction set.
// Does not: blend, or choose the instruction set (tile_kernels.h does).
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <span>
#include <type_traits>
#include <vector>

#if defined(__x86_64__) || defined(__i386__)
#include <xmmintrin.h>
#endif

#include "raster/bin.h"
#include "raster/framebuffer.h"
#include "raster/raster_state.h"
#include "raster/setup.h"
#include "raster/shader_api.h"

namespace tessera::raster {

// Edge of a coverage block in pixels: one block row is one packet.
inline constexpr int kBlockSize = kLanes;

// Clamp to [0, 1] for the framebuffer write; NaN maps to 0 (both comparisons
// are false), so nothing in the framebuffer is ever NaN.
inline float clampUnit(float v) { return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; }
template <int N>
inline BasicFloatLanes<N> clampUnit(const BasicFloatLanes<N>& v) {
  using L = BasicFloatLanes<N>;
  return lanesSelect(v > L(0.0f), lanesSelect(v < L(1.0f), v, L(1.0f)), L(0.0f));
}

// Exact edge value of pixel (x, y)'s centre.
inline std::int64_t edgeValueAt(const EdgeFunction& e, int x, int y) {
  return e.at(std::int64_t(x) * kSubpixelOne + kSubpixelHalf, std::int64_t(y) * kSubpixelOne + kSubpixelHalf);
}

// What the back end of one tile works on.
struct TileJob {
  TileRect rect;
  std::size_t tile;
  std::span<const SetupChunk> chunks;
  DepthState depth;
  bool writePrimitiveIds;  // the framebuffer has an ID plane and the draw fills it
  // A tile with one triangle is rasterized and shaded in one pass
  // (coverDeferredBody); false runs both passes on it (benchmarks of pass 1,
  // and the test that both give the same bytes).
  bool fuseSingleTriangle = true;
  // Pass 1 takes coverSmallTriangleOwners for the triangles it fits; false
  // sends every triangle through the block walk (the test that both give
  // the same bytes).
  bool smallTrianglePath = true;
  // A tile with one triangle that covers all of it is shaded in rows of
  // packets (shadeCoveredTile); false sends it through the block walk (the
  // test that both give the same bytes).
  bool coveredTilePath = true;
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
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
};

// Row stride of the per-tile arrays, as a shift: the tile width rounded up
// to a power of two (at least one block row), so a block row at the
// framebuffer's right edge stays inside its own row of the scratch arrays and
// a pixel index splits into column and row with a mask and a shift.
inline int scratchStrideShift(const TileRect& rect) {
  int shift = 3;  // 8 = kLanes
  while ((1 << shift) < rect.x1 - rect.x0) ++shift;
  return shift;
}

// 8 lanes of int32 / int64 / double, as generic vectors (lanes.h explains why).
using Int64Vector = std::int64_t __attribute__((vector_size(kLanes * sizeof(std::int64_t))));
using DoubleVector = double __attribute__((vector_size(kLanes * sizeof(double))));

template <class Int>
using EdgeVector = std::conditional_t<std::is_same_v<Int, std::int32_t>, MaskVector, Int64Vector>;

// Per-edge constants of one triangle for the block walk.
template <class Int>
struct BlockEdge {
  std::int64_t stepX, stepY;     // edge value change per pixel to the right / down (a * 256, b * 256)
  std::int64_t lowest, highest;  // min / max over a block of (value - value at the block origin)
  std::int64_t threshold;
  EdgeVector<Int> laneStep;      // stepX * l
  DoubleVector laneStepDouble;   // the same, exactly, in double
};

inline constexpr MaskVector kLaneBits = {1, 2, 4, 8, 16, 32, 64, 128};
inline constexpr MaskVector kLaneOffsets = {0, 1, 2, 3, 4, 5, 6, 7};
inline constexpr DoubleVector kLaneIndices = {0, 1, 2, 3, 4, 5, 6, 7};

// Lanes whose bit is set in `bits`.
inline BoolLanes lanesFromBits(LaneMask bits) { return BoolLanes{(kLaneBits & std::int32_t(bits)) != 0}; }

// For each 8-bit lane mask, the indices of its set lanes in increasing
// order, one per byte (the rest 0): pass 2 appends a partly owned block
// row's pixels with 8 unconditional stores and a popcount instead of a loop
// over the set bits, whose exit is a data-dependent branch per row.
struct SetLaneOrder {
  std::uint64_t lanes[256];
  constexpr SetLaneOrder() : lanes{} {
    for (unsigned mask = 0; mask < 256; ++mask) {
      int k = 0;
      for (unsigned l = 0; l < 8; ++l) {
        if ((mask >> l) & 1u) lanes[mask] |= std::uint64_t(l) << (8 * k++);
      }
    }
  }
};
inline constexpr SetLaneOrder kSetLaneOrder{};

// The indices of the lanes set in `bits`, in increasing order, then zeros:
// kSetLaneOrder's bytes widened to 8 lanes of int.
inline MaskVector setLaneIndices(LaneMask bits) {
  const std::uint64_t order = kSetLaneOrder.lanes[bits];
  MaskVector indices;
  if constexpr (std::endian::native == std::endian::little) {
    using ByteVector = std::uint8_t __attribute__((vector_size(kLanes)));
    ByteVector bytes;
    std::memcpy(&bytes, &order, sizeof bytes);
    indices = __builtin_convertvector(bytes, MaskVector);
  } else {
    for (int k = 0; k < kLanes; ++k) indices[k] = int((order >> (8 * k)) & 0xFFu);
  }
  return indices;
}

// The bits of the set lanes (every lane is 0 or -1, so its sign bit is its
// value). On x86 two SSE movemasks, which every target has: GCC does not turn
// the lane loop into one, and in deferred pass 2 the loop took a tenth of the
// time of a frame of small triangles (perf, the 261k-triangle sphere).
inline LaneMask bitsFromLanes(const BoolLanes& on) {
#if defined(__x86_64__) || defined(__i386__)
  __m128 low, high;
  std::memcpy(&low, &on.v, sizeof low);
  std::memcpy(&high, reinterpret_cast<const char*>(&on.v) + sizeof low, sizeof high);
  return LaneMask(_mm_movemask_ps(low)) | (LaneMask(_mm_movemask_ps(high)) << 4);
#else
  LaneMask bits = 0;
  for (int l = 0; l < kLanes; ++l) bits |= LaneMask(on.v[l] & 1) << l;
  return bits;
#endif
}

inline bool anyLane(const BoolLanes& on) { return bitsFromLanes(on) != 0; }

// bitsFromLanes for 8 or 16 lanes (lane l is bit l).
template <int N>
inline LaneMask bitsFromLanesOf(const BasicBoolLanes<N>& on) {
  static_assert(N == kLanes || N == 2 * kLanes);
  if constexpr (N == kLanes) {
    return bitsFromLanes(on);
  } else {
    const BoolLanes low{__builtin_shufflevector(on.v, on.v, 0, 1, 2, 3, 4, 5, 6, 7)};
    const BoolLanes high{__builtin_shufflevector(on.v, on.v, 8, 9, 10, 11, 12, 13, 14, 15)};
    return bitsFromLanes(low) | (bitsFromLanes(high) << kLanes);
  }
}

// depthPasses for 8 lanes without a branch: the function as the set of
// orderings (less, equal, greater, unordered) it accepts. Unordered (a NaN
// stored depth) passes exactly where depthPasses does: NotEqual and Always.
struct DepthOrderings {
  std::int32_t less, equal, greater, unordered;  // -1 accepted, 0 not
  explicit DepthOrderings(DepthFunc f)
      : less(depthPasses(f, 0.0f, 1.0f) ? -1 : 0),
        equal(depthPasses(f, 1.0f, 1.0f) ? -1 : 0),
        greater(depthPasses(f, 1.0f, 0.0f) ? -1 : 0),
        unordered(f == DepthFunc::NotEqual || f == DepthFunc::Always ? -1 : 0) {}
  BoolLanes passes(const FloatLanes& z, const FloatLanes& stored) const {
    // Less (the default function) is the one ordering: one compare.
    if (less && !equal && !greater && !unordered) return BoolLanes{z.v < stored.v};
    const MaskVector lt = z.v < stored.v, eq = z.v == stored.v, gt = z.v > stored.v;
    return BoolLanes{(lt & less) | (eq & equal) | (gt & greater) | (~(lt | eq | gt) & unordered)};
  }
  // 16 lanes as two halves of 8: written on 16-lane vectors, GCC 12 turned
  // the compares into 16 scalar comparisons each (48 vcomiss per packet in
  // the AVX-512 kernels).
  BasicBoolLanes<2 * kLanes> passes(const BasicFloatLanes<2 * kLanes>& z,
                                    const BasicFloatLanes<2 * kLanes>& stored) const {
    const BoolLanes low = passes(FloatLanes(__builtin_shufflevector(z.v, z.v, 0, 1, 2, 3, 4, 5, 6, 7)),
                                 FloatLanes(__builtin_shufflevector(stored.v, stored.v, 0, 1, 2, 3, 4, 5, 6, 7)));
    const BoolLanes high =
        passes(FloatLanes(__builtin_shufflevector(z.v, z.v, 8, 9, 10, 11, 12, 13, 14, 15)),
               FloatLanes(__builtin_shufflevector(stored.v, stored.v, 8, 9, 10, 11, 12, 13, 14, 15)));
    return BasicBoolLanes<2 * kLanes>{
        __builtin_shufflevector(low.v, high.v, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15)};
  }
};

// Screen weights of one triangle at 8 pixels, from exact edge values
// evaluated in double (every product and sum is an integer below 2^49, so
// exact), each rounded once to float: bit for bit the same whichever way the
// exact value was reached. Lanes that are off get 1/3.
inline void weightsOfRow(const SetupTriangle& t, int xs, int y, const BoolLanes& on, FloatLanes (&weights)[3]) {
  for (int k = 0; k < 3; ++k) {
    const EdgeFunction& e = t.edge[k];
    // step * l and the sum are integers below 2^49: exact.
    const DoubleVector value = double(edgeValueAt(e, xs, y)) + double(e.a * kSubpixelOne) * kLaneIndices;
    const FloatLanes w = FloatLanes(__builtin_convertvector(value, FloatVector)) * t.invDoubleArea;
    weights[k] = lanesSelect(on, w, FloatLanes(1.0f / 3.0f));
  }
}
// The same at 8 arbitrary pixels (x[l], y[l]) of the framebuffer: the
// fixed-point centre 256 x + 128 is below 2^22 (x < 2^14), so int32, and
// every product and sum below 2^49 (setup.h), so exact in double.
inline void weightsOfPixels(const SetupTriangle& t, const int* x, const int* y, FloatLanes (&weights)[3]) {
  MaskVector column, row;
  std::memcpy(&column, x, sizeof column);
  std::memcpy(&row, y, sizeof row);
  const DoubleVector px = __builtin_convertvector(column * std::int32_t(kSubpixelOne) + std::int32_t(kSubpixelHalf),
                                                  DoubleVector);
  const DoubleVector py = __builtin_convertvector(row * std::int32_t(kSubpixelOne) + std::int32_t(kSubpixelHalf),
                                                  DoubleVector);
  for (int k = 0; k < 3; ++k) {
    const EdgeFunction& e = t.edge[k];
    const DoubleVector value = double(e.a) * px + double(e.b) * py + double(e.c);
    weights[k] = FloatLanes(__builtin_convertvector(value, FloatVector)) * t.invDoubleArea;
  }
}

// Calls visit(xs, y, on, bits, weights) for every block row (xs a multiple
// of kLanes) in which some pixel of the triangle inside `rect` is covered and
// passes the depth test (`on` those lanes, `bits` their mask); writes depth
// where enabled. weights[k] holds vertex
// k's screen weight at the lanes that are on and 1/3 elsewhere, so nothing
// downstream sees an infinity or NaN from outside the triangle; computed only
// when the depth test or the visitor (kVisitWeights) needs them.
template <class Int, bool kVisitWeights, class Visit>
void coverTriangleBlocks(const SetupTriangle& t, const TileRect& rect, const DepthState& depth, Framebuffer& fb,
                         Visit&& visit) {
  const int x0 = t.minX > rect.x0 ? t.minX : rect.x0;
  const int x1 = t.maxX < rect.x1 - 1 ? t.maxX : rect.x1 - 1;  // inclusive
  const int y0 = t.minY > rect.y0 ? t.minY : rect.y0;
  const int y1 = t.maxY < rect.y1 - 1 ? t.maxY : rect.y1 - 1;
  if (x0 > x1 || y0 > y1) return;
  const bool writeDepth = depth.test && depth.write;
  const DepthOrderings orderings(depth.func);
  // Per-triangle constants as locals: the depth stores below could alias the
  // triangle's floats, which would make the compiler rebuild these
  // broadcasts for every block row.
  const FloatLanes invDoubleArea(t.invDoubleArea);
  const FloatLanes zWindow[3] = {FloatLanes(t.zWindow[0]), FloatLanes(t.zWindow[1]), FloatLanes(t.zWindow[2])};
  const int bx0 = x0 - x0 % kBlockSize, by0 = y0 - y0 % kBlockSize;

  BlockEdge<Int> edge[3];
  for (int k = 0; k < 3; ++k) {
    BlockEdge<Int>& e = edge[k];
    e.stepX = t.edge[k].a * kSubpixelOne;
    e.stepY = t.edge[k].b * kSubpixelOne;
    const std::int64_t spanX = e.stepX * (kBlockSize - 1), spanY = e.stepY * (kBlockSize - 1);
    e.lowest = (spanX < 0 ? spanX : 0) + (spanY < 0 ? spanY : 0);
    e.highest = (spanX > 0 ? spanX : 0) + (spanY > 0 ? spanY : 0);
    e.threshold = t.edge[k].threshold();
    // stepX * l as vectors (a lane loop compiled to 16 scalar conversions
    // and stores per triangle and tile): |stepX * l| < 2^35, exact in int64
    // and double, and below 2^30 where Int is int32 (bit budget above).
    if constexpr (std::is_same_v<Int, std::int32_t>) {
      e.laneStep = kLaneOffsets * std::int32_t(e.stepX);
    } else {
      e.laneStep = __builtin_convertvector(kLaneOffsets, Int64Vector) * e.stepX;
    }
    e.laneStepDouble = double(e.stepX) * kLaneIndices;
  }

  for (int by = by0; by <= y1; by += kBlockSize) {
    const int rowFirst = by > y0 ? by : y0, rowLast = by + kBlockSize - 1 < y1 ? by + kBlockSize - 1 : y1;
    std::int64_t origin[3];
    for (int k = 0; k < 3; ++k) origin[k] = edgeValueAt(t.edge[k], bx0, by);
    for (int bx = bx0; bx <= x1; bx += kBlockSize) {
      // Classify the block against each edge: outside, inside, or crossing.
      bool rejected = false;
      int crossing[3], crossingCount = 0;
      std::int64_t blockValue[3];  // at the block's first pixel centre
      for (int k = 0; k < 3; ++k) {
        const std::int64_t v = blockValue[k] = origin[k] + std::int64_t(bx - bx0) * edge[k].stepX;
        if (v + edge[k].highest <= edge[k].threshold) rejected = true;
        if (v + edge[k].lowest <= edge[k].threshold) crossing[crossingCount++] = k;
      }
      if (rejected) continue;
      // Columns of the block inside the triangle's box and the tile.
      const int colFirst = bx > x0 ? bx : x0, colLast = bx + kBlockSize - 1 < x1 ? bx + kBlockSize - 1 : x1;
      const LaneMask columnBits = ((LaneMask(2) << (colLast - bx)) - 1u) & ~((LaneMask(1) << (colFirst - bx)) - 1u);
      const BoolLanes columns = lanesFromBits(columnBits);

      for (int y = rowFirst; y <= rowLast; ++y) {
        std::int64_t rowValue[3];
        for (int k = 0; k < 3; ++k) {
          rowValue[k] = blockValue[k] + std::int64_t(y - by) * edge[k].stepY;
        }
        BoolLanes on = columns;
        for (int c = 0; c < crossingCount; ++c) {
          const BlockEdge<Int>& e = edge[crossing[c]];
          // value - threshold > 0 <=> inside; fits Int by the bit budget above.
          const EdgeVector<Int> inside = (Int(rowValue[crossing[c]] - e.threshold) + e.laneStep) > 0;
          if constexpr (std::is_same_v<Int, std::int32_t>) {
            on.v &= inside;
          } else {
            on.v &= __builtin_convertvector(inside, MaskVector);
          }
        }
        // A block no edge crosses has every column of the box covered (and
        // the box has at least one column in every block walked): no
        // movemask for it.
        LaneMask bits = crossingCount > 0 ? bitsFromLanes(on) : columnBits;
        if (bits == 0) continue;

        FloatLanes weights[3];
        if (kVisitWeights || depth.test) {
          for (int k = 0; k < 3; ++k) {
            // Exact in double (|E| < 2^49), then rounded once to float (as weightsOfRow).
            const DoubleVector value = double(rowValue[k]) + edge[k].laneStepDouble;
            const FloatLanes w = FloatLanes(__builtin_convertvector(value, FloatVector)) * invDoubleArea;
            weights[k] = lanesSelect(on, w, FloatLanes(1.0f / 3.0f));
          }
        }
        if (depth.test) {
          // Depth, linear in screen space (D3D/Vulkan; OpenGL's window z is too).
          float* depthRow = fb.depthRow(bx, y);
          // A block row that runs past the framebuffer's right edge goes
          // through a copy (the lanes outside stay unused).
          const int inImage = fb.width() - bx < kLanes ? fb.width() - bx : kLanes;
          FloatLanes stored(0.0f);
          if (inImage == kLanes) {
            std::memcpy(&stored.v, depthRow, sizeof stored.v);
          } else {
            for (int l = 0; l < inImage; ++l) stored[l] = depthRow[l];
          }
          const FloatLanes z = weights[0] * zWindow[0] + weights[1] * zWindow[1] + weights[2] * zWindow[2];
          on = on && orderings.passes(z, stored);
          bits = bitsFromLanes(on);
          if (bits == 0) continue;
          if (writeDepth) {
            const FloatLanes updated = lanesSelect(on, z, stored);
            if (inImage == kLanes) {
              std::memcpy(depthRow, &updated.v, sizeof updated.v);
            } else {
              for (int l = 0; l < inImage; ++l) depthRow[l] = updated[l];
            }
          }
        }
        visit(bx, y, on, bits, weights);
      }
    }
  }
}

// coverTriangleBlocks with the narrowest edge arithmetic the triangle allows.
template <bool kVisitWeights, class Visit>
void coverTriangle(const SetupTriangle& t, const TileRect& rect, const DepthState& depth, Framebuffer& fb,
                   Visit&& visit) {
  if (t.blockEdges32) {
    coverTriangleBlocks<std::int32_t, kVisitWeights>(t, rect, depth, fb, visit);
  } else {
    coverTriangleBlocks<std::int64_t, kVisitWeights>(t, rect, depth, fb, visit);
  }
}

// Pass 1's record of a block row or run: the 8 owner slots from `row` on
// take `slotLanes` where `on`, and keep their value elsewhere.
inline void markOwners(std::uint32_t* row, const BoolLanes& on, const MaskVector& slotLanes) {
  MaskVector owners;
  std::memcpy(&owners, row, sizeof owners);
  owners = (on.v & slotLanes) | (~on.v & owners);
  std::memcpy(row, &owners, sizeof owners);
}

// Deferred pass 1 of a narrow triangle: one whose box inside the tile is at
// most 8 pixels wide, of any height (most triangles of a dense mesh: of the
// bunny's ~17-pixel ones at 1080p, 95% of the triangle-tile pairs are at
// most 8 wide, but only 56% also at most 8 tall; 9 and 10 rows are the most
// common heights, and those took the block walk over two block rows). Each
// row of the box is one run of 8 lanes starting at x0 (moved left to end at
// the tile's right edge where needed), with no block walk and no branch per
// row: a row whose lanes are all outside or behind stores back the depth and
// owner values it loaded. Edge values are exact int32 (the bound below), and
// float(E) is their one correct rounding, so the weights, depth and owners
// are those of coverTriangleBlocks bit for bit. Returns false, having done
// nothing, for a triangle that does not qualify.
inline bool coverSmallTriangleOwners(const SetupTriangle& t, const TileRect& rect, const DepthState& depth,
                                     Framebuffer& fb, std::uint32_t* owner, int strideShift,
                                     const MaskVector& slotLanes) {
  const int x0 = t.minX > rect.x0 ? t.minX : rect.x0;
  const int x1 = t.maxX < rect.x1 - 1 ? t.maxX : rect.x1 - 1;  // inclusive
  const int y0 = t.minY > rect.y0 ? t.minY : rect.y0;
  const int y1 = t.maxY < rect.y1 - 1 ? t.maxY : rect.y1 - 1;
  if (x0 > x1 || y0 > y1) return true;  // nothing of it in the tile
  // A run of 8 must fit in the tile's columns (a tile at the framebuffer's
  // right edge can be narrower than 8): it then never touches another
  // tile's pixels, and it stays inside the framebuffer row and the owner row.
  if (x1 - x0 >= kLanes || rect.x1 - rect.x0 < kLanes) return false;
  const int xs = x0 < rect.x1 - kLanes ? x0 : rect.x1 - kLanes;
  MaskVector value[3];
  std::int32_t stepY[3], threshold[3];
  for (int k = 0; k < 3; ++k) {
    const EdgeFunction& e = t.edge[k];
    const std::int64_t origin = edgeValueAt(e, xs, y0);
    const std::int64_t stepX = std::int64_t(e.a) * kSubpixelOne, stepDown = std::int64_t(e.b) * kSubpixelOne;
    // Every lane of every row, and the value after the last row (one more
    // stepY): |E| <= |origin| + 7 |stepX| + (y1 - y0 + 1) |stepY|. Below 2^31
    // every one of them is exact in int32, and float(E), one correctly
    // rounded conversion of the exact integer, is the float the block walk
    // gets through double (exact there) for every E. Larger values (the
    // tips of large triangles, far from the opposite edge) take the block
    // walk.
    const std::int64_t bound = (origin < 0 ? -origin : origin) + 7 * (stepX < 0 ? -stepX : stepX) +
                               std::int64_t(y1 - y0 + 1) * (stepDown < 0 ? -stepDown : stepDown);
    if (bound >= (std::int64_t(1) << 31)) return false;
    value[k] = kLaneOffsets * std::int32_t(stepX) + std::int32_t(origin);
    stepY[k] = std::int32_t(stepDown);
    threshold[k] = std::int32_t(e.threshold());
  }
  const MaskVector columns = (kLaneOffsets >= x0 - xs) & (kLaneOffsets <= x1 - xs);
  const bool writeDepth = depth.test && depth.write;
  const DepthOrderings orderings(depth.func);
  const FloatLanes invDoubleArea(t.invDoubleArea);
  const FloatLanes zWindow[3] = {FloatLanes(t.zWindow[0]), FloatLanes(t.zWindow[1]), FloatLanes(t.zWindow[2])};
  for (int y = y0; y <= y1; ++y) {
    BoolLanes on{columns & (value[0] > threshold[0]) & (value[1] > threshold[1]) & (value[2] > threshold[2])};
    if (depth.test) {
      FloatLanes weights[3];
      for (int k = 0; k < 3; ++k) {
        const FloatLanes w = FloatLanes(__builtin_convertvector(value[k], FloatVector)) * invDoubleArea;
        weights[k] = lanesSelect(on, w, FloatLanes(1.0f / 3.0f));
      }
      float* depthRow = fb.depthRow(xs, y);
      FloatLanes stored;
      std::memcpy(&stored.v, depthRow, sizeof stored.v);
      const FloatLanes z = weights[0] * zWindow[0] + weights[1] * zWindow[1] + weights[2] * zWindow[2];
      on = on && orderings.passes(z, stored);
      if (writeDepth) {
        const FloatLanes updated = lanesSelect(on, z, stored);
        std::memcpy(depthRow, &updated.v, sizeof updated.v);
      }
    }
    markOwners(owner + (std::size_t(y - rect.y0) << strideShift) + std::size_t(xs - rect.x0), on, slotLanes);
    for (int k = 0; k < 3; ++k) value[k] += stepY[k];
  }
  return true;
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
inline void coverDeferredBody(const TileJob& job, Framebuffer& fb, TileScratch& scratch) {
  const TileRect& rect = job.rect;
  const int shift = scratchStrideShift(rect), stride = 1 << shift;
  scratch.slots.clear();
  scratch.singleTriangle = false;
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
  if (triangles == 1 && job.fuseSingleTriangle) {
    for (const SetupChunk& chunk : job.chunks) {
      for (std::uint32_t triangle : chunk.bin(job.tile)) scratch.slots.push_back({&chunk, triangle});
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
      const MaskVector slotLanes = MaskVector{} + std::int32_t(slot);
      if (job.smallTrianglePath &&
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

// What interpolation needs of one triangle, copied out of the chunk once per
// triangle and broadcast to the packet width N: as a local it cannot alias
// the framebuffer stores, and as whole vectors the packets' multiplies take
// it as memory operands. Kept as floats, GCC rebuilt every broadcast (an add
// of 0 and a shuffle, lanes.h) in every packet: 42 instructions of a Phong
// packet.
template <int N, int kVaryings>
struct TriangleVaryings {
  using L = BasicFloatLanes<N>;
  std::uint32_t primitiveId;
  L invW[3];                                 // unused without varyings
  L vary[3][kVaryings > 0 ? kVaryings : 1];  // per vertex, as in edge[]

  TriangleVaryings(const SetupChunk& chunk, std::size_t triangle) {
    const SetupTriangle& t = chunk.triangles[triangle];
    primitiveId = t.primitiveId;
    if constexpr (kVaryings > 0) {
      for (int k = 0; k < 3; ++k) {
        invW[k] = L(t.invW[k]);
        const float* v = chunk.vertexVaryings(triangle, k);
        for (int j = 0; j < kVaryings; ++j) vary[k][j] = L(v[j]);
      }
    }
  }
};

// Lanes [first, first + 8) of a packet are the block row (xs .. xs + 7, y):
// two vector stores (a loop over the lanes compiled to eight scalar stores,
// each reloading xs, in every block row of pass 2).
template <int N>
inline void setRunCoordinates(BasicFragmentContext<N>& ctx, int first, int xs, int y) {
  const MaskVector x = kLaneOffsets + xs, rowY = MaskVector{} + y;
  std::memcpy(ctx.x + first, &x, sizeof x);
  std::memcpy(ctx.y + first, &rowY, sizeof rowY);
}

// Lanes [first, first + 8) of a packet repeat lanes [0, 8): the unused runs
// of a packet shaded with fewer than N / 8 (finite, never written).
template <int N>
inline void repeatFirstRun(BasicFragmentContext<N>& ctx, int first) {
  std::memcpy(ctx.x + first, ctx.x, kLanes * sizeof(int));
  std::memcpy(ctx.y + first, ctx.y, kLanes * sizeof(int));
}

// The N lanes of a packet from its N / kLanes runs of 8 (N = 8 or 16).
template <int N>
inline BasicFloatLanes<N> concatLanes(const FloatLanes (&parts)[N / kLanes]) {
  static_assert(N == kLanes || N == 2 * kLanes);
  if constexpr (N == kLanes) {
    return parts[0];
  } else {
    return BasicFloatLanes<N>(
        __builtin_shufflevector(parts[0].v, parts[1].v, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
  }
}

// Lanes [8 s, 8 s + 8) of a packet.
template <int N>
inline FloatLanes segmentLanes(const BasicFloatLanes<N>& a, int s) {
  FloatLanes r;
  std::memcpy(&r.v, reinterpret_cast<const float*>(&a.v) + s * kLanes, sizeof r.v);
  return r;
}

// Writes 8 RGBA pixels of one row, given as 4 planes of 8 lanes, with one
// contiguous store: transposed with shuffles (pure data movement: the same
// bits as storing lane by lane).
inline void storeRgbaRun(const FloatLanes (&rgba)[4], glm::vec4* destination) {
  const FloatVector rgLow = __builtin_shufflevector(rgba[0].v, rgba[1].v, 0, 8, 1, 9, 2, 10, 3, 11);
  const FloatVector rgHigh = __builtin_shufflevector(rgba[0].v, rgba[1].v, 4, 12, 5, 13, 6, 14, 7, 15);
  const FloatVector baLow = __builtin_shufflevector(rgba[2].v, rgba[3].v, 0, 8, 1, 9, 2, 10, 3, 11);
  const FloatVector baHigh = __builtin_shufflevector(rgba[2].v, rgba[3].v, 4, 12, 5, 13, 6, 14, 7, 15);
  const FloatVector pixels01 = __builtin_shufflevector(rgLow, baLow, 0, 1, 8, 9, 2, 3, 10, 11);
  const FloatVector pixels23 = __builtin_shufflevector(rgLow, baLow, 4, 5, 12, 13, 6, 7, 14, 15);
  const FloatVector pixels45 = __builtin_shufflevector(rgHigh, baHigh, 0, 1, 8, 9, 2, 3, 10, 11);
  const FloatVector pixels67 = __builtin_shufflevector(rgHigh, baHigh, 4, 5, 12, 13, 6, 7, 14, 15);
  // One store per register, straight to the framebuffer: copying an array of
  // the four through memory made GCC store them to the stack as 32-byte
  // halves and reload them as 64-byte zmm words, a store-forwarding stall
  // that took a third of a flat layer's pass 2 (perf annotate).
  std::memcpy(destination + 0, &pixels01, sizeof pixels01);
  std::memcpy(destination + 2, &pixels23, sizeof pixels23);
  std::memcpy(destination + 4, &pixels45, sizeof pixels45);
  std::memcpy(destination + 6, &pixels67, sizeof pixels67);
}

// Writes the masked lanes of a shaded packet (channels clamped to [0, 1])
// in the framebuffer's colour plane, run of 8 by run of 8: 8 lanes on one
// row spanning 8 columns (lanes are filled in scan order, x increasing
// within a row) are one contiguous store, other lanes are written one by one.
// laneIds, where not null, gives each lane's primitive ID (a packet of
// several triangles' pixels, MixedPacketQueue); otherwise every lane's is
// primitiveId.
template <int N>
void storePacket(const BasicFloatLanes<N> (&rgba)[4], std::uint32_t primitiveId, const BasicFragmentContext<N>& ctx,
                 Framebuffer& fb, bool writePrimitiveIds, const std::uint32_t* laneIds = nullptr) {
  const bool unorm8 = fb.colorPlane() == ColorPlane::Unorm8;
  std::uint32_t packed[N];  // ColorPlane::Unorm8 pixels
  if (unorm8) {
    const auto lanes = lanesPackUnorm8<N>(rgba);
    std::memcpy(packed, &lanes, sizeof packed);
  }
  for (int s = 0; s < N / kLanes; ++s) {
    const LaneMask mask = (ctx.mask >> (s * kLanes)) & kAllLanes;
    if (mask == 0) continue;
    const int* x = ctx.x + s * kLanes;
    const int* y = ctx.y + s * kLanes;
    const std::uint32_t* bytes = packed + s * kLanes;
    // A run: lane l at (x[0] + l, y[0]) for every l (a packet of several
    // triangles' pixels can have 8 pixels of one row out of order).
    bool wholeRun = false;
    if (mask == kAllLanes) {
      MaskVector runX, runY;
      std::memcpy(&runX, x, sizeof runX);
      std::memcpy(&runY, y, sizeof runY);
      wholeRun = bitsFromLanes(BoolLanes{(runX == kLaneOffsets + x[0]) & (runY == y[0])}) == kAllLanes;
    }
    // Float: transposed once with shuffles, straight to the framebuffer for
    // a run; otherwise into `pixels`, then one 16-byte copy per written pixel
    // (instead of four lane extractions each).
    glm::vec4 pixels[kLanes];
    if (!unorm8) {
      const FloatLanes run[4] = {segmentLanes(rgba[0], s), segmentLanes(rgba[1], s), segmentLanes(rgba[2], s),
                                 segmentLanes(rgba[3], s)};
      storeRgbaRun(run, wholeRun ? fb.colorRow(x[0], y[0]) : pixels);
    }
    if (wholeRun) {
      if (unorm8) std::memcpy(fb.rgba8Row(x[0], y[0]), bytes, kLanes * sizeof(std::uint32_t));
      if (writePrimitiveIds) {
        std::uint32_t* ids = fb.primitiveIdRow(x[0], y[0]);
        for (int l = 0; l < kLanes; ++l) ids[l] = laneIds ? laneIds[s * kLanes + l] : primitiveId;
      }
      continue;
    }
    for (LaneMask rest = mask; rest != 0; rest &= rest - 1) {
      const int l = std::countr_zero(rest);
      if (unorm8) {
        *fb.rgba8Row(x[l], y[l]) = bytes[l];
      } else {
        *fb.colorRow(x[l], y[l]) = pixels[l];
      }
      if (writePrimitiveIds) *fb.primitiveIdRow(x[l], y[l]) = laneIds ? laneIds[s * kLanes + l] : primitiveId;
    }
  }
}

// The triangle's varyings at N lanes of screen weights, perspective-correct:
// b_k = (l_k / w_k) / sum_j (l_j / w_j), varying j = sum_k b_k v_kj. Lane by
// lane the same operations for every N, so a pixel's varyings do not depend
// on the packet it is interpolated in.
template <int N, int kVaryings>
inline void interpolateVaryings(const TriangleVaryings<N, kVaryings>& t, const BasicFloatLanes<N> (&weights)[3],
                                BasicFloatLanes<N> (&out)[kVaryings]) {
  using L = BasicFloatLanes<N>;
  const auto& vary = t.vary;
  const L f0 = weights[0] * t.invW[0], f1 = weights[1] * t.invW[1], f2 = weights[2] * t.invW[2];
  const L inv = L(1.0f) / (f0 + f1 + f2);  // > 0: weights are >= 0, not all 0, and every 1/w > 0
  const L b0 = f0 * inv, b1 = f1 * inv, b2 = f2 * inv;
  for (int j = 0; j < kVaryings; ++j) out[j] = b0 * vary[0][j] + b1 * vary[1][j] + b2 * vary[2][j];
}

// Interpolates the triangle's varyings at the packet's N lanes (screen
// weights in `weights`), runs the fragment shader and clamps its colour to
// [0, 1] (NaN -> 0): the packet's pixels, ready to store.
template <int N, int kVaryings, class FS>
void shadeLanes(const TriangleVaryings<N, kVaryings>& t, const BasicFloatLanes<N> (&weights)[3],
                const BasicFragmentContext<N>& ctx, const FS& fs, BasicFloatLanes<N> (&rgba)[4]) {
  using L = BasicFloatLanes<N>;
  typename FS::template Varyings<L> packet;
  if constexpr (kVaryings > 0) {
    L soa[kVaryings];
    interpolateVaryings(t, weights, soa);
    static_assert(sizeof(packet) == sizeof(soa));
    std::memcpy(&packet, soa, sizeof(soa));
  } else {
    (void)weights;
  }
  const LaneVec4<L> shaded = fs.shadeFragments(packet, ctx);
  rgba[0] = clampUnit(shaded.x);
  rgba[1] = clampUnit(shaded.y);
  rgba[2] = clampUnit(shaded.z);
  rgba[3] = clampUnit(shaded.w);
}

// Interpolates the triangle's varyings at the packet's N lanes (screen
// weights in `weights`), runs the fragment shader and writes the masked
// lanes, run of 8 by run of 8.
template <int N, int kVaryings, class FS>
void shadePacket(const TriangleVaryings<N, kVaryings>& t, const BasicFloatLanes<N> (&weights)[3],
                 const BasicFragmentContext<N>& ctx, const FS& fs, Framebuffer& fb, bool writePrimitiveIds) {
  BasicFloatLanes<N> rgba[4];
  shadeLanes(t, weights, ctx, fs, rgba);
  storePacket<N>(rgba, t.primitiveId, ctx, fb, writePrimitiveIds);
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
inline bool tileWrittenWhole(const TileJob& job, const ClearValues& clear) {
  if (!job.depth.test || !job.depth.write || !job.fuseSingleTriangle || !job.coveredTilePath) return false;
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

// Writes N shaded pixels (x .. x + N - 1, y), every lane: one contiguous
// store per plane.
template <int N>
inline void storeWholeRow(const BasicFloatLanes<N> (&rgba)[4], int x, int y, std::uint32_t primitiveId,
                          Framebuffer& fb, bool writePrimitiveIds) {
  if (fb.colorPlane() == ColorPlane::Unorm8) {
    const auto packed = lanesPackUnorm8<N>(rgba);
    std::memcpy(fb.rgba8Row(x, y), &packed, sizeof packed);
  } else {
    for (int s = 0; s < N / kLanes; ++s) {
      const FloatLanes run[4] = {segmentLanes(rgba[0], s), segmentLanes(rgba[1], s), segmentLanes(rgba[2], s),
                                 segmentLanes(rgba[3], s)};
      storeRgbaRun(run, fb.colorRow(x + s * kLanes, y));
    }
  }
  if (writePrimitiveIds) {
    const MaskVector ids = MaskVector{} + std::int32_t(primitiveId);
    for (int s = 0; s < N / kLanes; ++s) std::memcpy(fb.primitiveIdRow(x + s * kLanes, y), &ids, sizeof ids);
  }
}

// Deferred pass 2 of a tile whose only triangle covers all of it
// (triangleCoversRect) and whose width is a multiple of N: no coverage test
// at all; each row is walked in packets of N contiguous pixels, their edge
// values stepped exactly in double from the row's first pixel (integers
// below 2^49: every sum exact), so the weights, depth and varyings are
// those of the block walk bit for bit. A packet lives in registers from its
// weights to its store: the block walk's packets of two 8-pixel rows went
// through memory between the two (a store-forwarding stall per packet, a
// tenth of a full-screen Gouraud layer in perf) and were checked run by run
// before the store.
template <class FS, int N, bool kDepthPassesEverywhere>
std::uint64_t shadeCoveredTile(const TileJob& job, const SetupChunk& chunk, std::uint32_t triangle, const FS& fs,
                               Framebuffer& fb) {
  constexpr int kVaryings = kVaryingFloats<typename FS::template Varyings<float>>;
  constexpr int kRuns = N / kLanes;
  using L = BasicFloatLanes<N>;
  const SetupTriangle& t = chunk.triangles[triangle];
  const TileRect& rect = job.rect;
  const TriangleVaryings<N, kVaryings> interpolation(chunk, triangle);
  const L invDoubleArea(t.invDoubleArea);
  const L zWindow[3] = {L(t.zWindow[0]), L(t.zWindow[1]), L(t.zWindow[2])};
  const bool writeDepth = job.depth.test && job.depth.write;
  const DepthOrderings orderings(job.depth.func);
  DoubleVector laneStep[3][kRuns];  // stepX * l for lane l, exact
  double packetStep[3];             // stepX * N, exact
  for (int k = 0; k < 3; ++k) {
    const double stepX = double(t.edge[k].a * kSubpixelOne);
    for (int r = 0; r < kRuns; ++r) laneStep[k][r] = stepX * (kLaneIndices + double(r * kLanes));
    packetStep[k] = stepX * N;
  }
  // A tile behind what is drawn already (a layer under another, drawn front
  // to back): one pass over its stored depths instead of a depth test per
  // packet.
  if constexpr (!kDepthPassesEverywhere) {
    if (job.depth.test && (job.depth.func == DepthFunc::Less || job.depth.func == DepthFunc::LEqual)) {
      const float storedMax =
          job.storedDepthBound == job.storedDepthBound ? job.storedDepthBound : storedDepthMax(fb, rect);
      if (depthFailsInRect(t, rect, job.depth.func, storedMax)) {
        if (job.depthBoundOut != nullptr) *job.depthBoundOut = storedMax;  // nothing written
        return 0;
      }
    }
  }
  // Every pixel of the tile is visited: the largest depth stored after the
  // draw comes for one max per packet (job.depthBoundOut).
  L depthHighest(-std::numeric_limits<float>::infinity());
  BasicFragmentContext<N> ctx;
  ctx.primitiveId = t.primitiveId;
  ctx.frontFacing = t.frontFacing;
  using Int = BasicMaskVector<N>;
  Int laneX;
  for (int l = 0; l < N; ++l) laneX[l] = l;
  std::uint64_t shaded = 0;
  for (int y = rect.y0; y < rect.y1; ++y) {
    double value[3];  // edge k at the packet's first pixel
    for (int k = 0; k < 3; ++k) value[k] = double(edgeValueAt(t.edge[k], rect.x0, y));
    for (int x = rect.x0; x < rect.x1; x += N) {
      L weights[3];
      for (int k = 0; k < 3; ++k) {
        FloatLanes parts[kRuns];
        for (int r = 0; r < kRuns; ++r) {
          parts[r] = FloatLanes(__builtin_convertvector(value[k] + laneStep[k][r], FloatVector));
        }
        weights[k] = concatLanes<N>(parts) * invDoubleArea;
        value[k] += packetStep[k];
      }
      LaneMask mask = kAllLanesOf<N>;
      if constexpr (kDepthPassesEverywhere) {
        // Every fragment passes (tileWrittenWhole): depth is written, not read.
        const L z = weights[0] * zWindow[0] + weights[1] * zWindow[1] + weights[2] * zWindow[2];
        std::memcpy(fb.depthRow(x, y), &z.v, sizeof z.v);
        depthHighest = lanesMax(z, depthHighest);
      } else if (job.depth.test) {
        float* depthRow = fb.depthRow(x, y);
        L stored;
        std::memcpy(&stored.v, depthRow, sizeof stored.v);
        const L z = weights[0] * zWindow[0] + weights[1] * zWindow[1] + weights[2] * zWindow[2];
        const BasicBoolLanes<N> on = orderings.passes(z, stored);
        mask = bitsFromLanesOf(on);
        if (mask == 0) {
          depthHighest = lanesMax(stored, depthHighest);  // a NaN stored depth keeps `depthHighest`
          continue;
        }
        if (writeDepth) {
          const L updated = lanesSelect(on, z, stored);
          std::memcpy(depthRow, &updated.v, sizeof updated.v);
          depthHighest = lanesMax(updated, depthHighest);
        }
      }
      ctx.mask = mask;
      const Int px = laneX + x, py = Int{} + y;
      std::memcpy(ctx.x, &px, sizeof px);
      std::memcpy(ctx.y, &py, sizeof py);
      L rgba[4];
      shadeLanes(interpolation, weights, ctx, fs, rgba);
      if (mask == kAllLanesOf<N>) {
        storeWholeRow<N>(rgba, x, y, t.primitiveId, fb, job.writePrimitiveIds);
      } else {
        storePacket<N>(rgba, t.primitiveId, ctx, fb, job.writePrimitiveIds);
      }
      shaded += std::uint64_t(std::popcount(mask));
    }
  }
  if (job.depthBoundOut != nullptr && writeDepth) {
    float highest = depthHighest[0];
    for (int l = 1; l < N; ++l) highest = lanesMax(depthHighest[l], highest);
    *job.depthBoundOut = highest;
  }
  return shaded;
}

// Deferred order, pass 2 of a tile with one triangle (coverDeferredBody):
// coverage, depth test and write as pass 1 does them, and each depth-passing
// block row shaded at once, kRuns rows (with their own masks) per packet.
template <class FS, int N>
std::uint64_t shadeSingleTriangle(const TileJob& job, const TileScratch::Slot& slot, const FS& fs, Framebuffer& fb) {
  constexpr int kVaryings = kVaryingFloats<typename FS::template Varyings<float>>;
  constexpr int kRuns = N / kLanes;
  using L = BasicFloatLanes<N>;
  const SetupChunk& chunk = *slot.chunk;
  const SetupTriangle& t = chunk.triangles[slot.triangle];
  if (job.depthPassesEverywhere) return shadeCoveredTile<FS, N, true>(job, chunk, slot.triangle, fs, fb);
  if (job.coveredTilePath && (job.rect.x1 - job.rect.x0) % N == 0 && triangleCoversRect(t, job.rect)) {
    return shadeCoveredTile<FS, N, false>(job, chunk, slot.triangle, fs, fb);
  }
  const TriangleVaryings<N, kVaryings> interpolation(chunk, slot.triangle);
  BasicFragmentContext<N> packet;  // lanes written before each shade
  packet.primitiveId = t.primitiveId;
  packet.frontFacing = t.frontFacing;
  packet.mask = 0;
  FloatLanes runWeights[3][kRuns];
  int runCount = 0;
  std::uint64_t shaded = 0;
  auto flush = [&] {
    for (int r = runCount; r < kRuns; ++r) {  // unused runs repeat the first: finite, never written
      repeatFirstRun(packet, r * kLanes);
      for (int k = 0; k < 3; ++k) runWeights[k][r] = runWeights[k][0];
    }
    const L weights[3] = {concatLanes<N>(runWeights[0]), concatLanes<N>(runWeights[1]), concatLanes<N>(runWeights[2])};
    shadePacket<N, kVaryings, FS>(interpolation, weights, packet, fs, fb, job.writePrimitiveIds);
    packet.mask = 0;
    runCount = 0;
  };
  coverTriangle<true>(t, job.rect, job.depth, fb, [&](int xs, int y, const BoolLanes&, LaneMask bits, const FloatLanes (&w)[3]) {
    setRunCoordinates(packet, runCount * kLanes, xs, y);
    for (int k = 0; k < 3; ++k) runWeights[k][runCount] = w[k];  // 1/3 in the lanes that are off
    packet.mask |= bits << (runCount * kLanes);
    shaded += std::uint64_t(std::popcount(bits));
    if (++runCount == kRuns) flush();
  });
  if (runCount > 0) flush();
  return shaded;
}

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

// Where pass 2 scans a triangle's box [x0, x1] of a tile: a box at most 8
// pixels wide is one run of 8 per row from x0 (moved left to end at the
// tile's right edge), as in pass 1's small path, so a triangle that straddles
// two blocks (most of a dense mesh's) is not visited, weighted and
// interpolated as two partial block rows per row; otherwise block rows from
// x0 rounded down to a block. Tiles narrower than 8 take block rows.
inline int firstRunColumn(const TileRect& rect, int x0, int x1) {
  if (x1 - x0 < kLanes && rect.x1 - rect.x0 >= kLanes) return x0 < rect.x1 - kLanes ? x0 : rect.x1 - kLanes;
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

// Deferred pass 2 for shaders with kPacketsMayMixTriangles (shader_api.h):
// the visible pixels of a tile's small triangles of one facing, interpolated
// 8 at a time with each triangle's own constants and queued until they fill
// a packet of N, so that triangles of a few pixels do not each shade a packet
// of mostly unused lanes. A pixel's colour is the shader's function of its
// own varyings (interpolated exactly as in a packet of its triangle alone),
// its pixel and the facing, so the bits are those of the per-triangle path.
template <int N, int kVaryings>
struct MixedPacketQueue {
  static constexpr int kCapacity = N + kLanes;  // 8 appended lanes land past the count
  static constexpr int kArrays = kVaryings > 0 ? kVaryings : 1;
  alignas(64) float varyings[kArrays][kCapacity];
  alignas(64) int x[kCapacity];
  alignas(64) int y[kCapacity];
  alignas(64) std::uint32_t primitiveIds[kCapacity];
  int count = 0;

  // Appends the first `lanes` (1 .. 8) of 8 pixels of one triangle, given
  // in order (x, y and the varyings lane by lane).
  void appendPixels(int lanes, const FloatLanes (&vary)[kArrays], const int* px, const int* py,
                    std::uint32_t primitiveId) {
    for (int j = 0; j < kVaryings; ++j) std::memcpy(varyings[j] + count, &vary[j].v, sizeof vary[j].v);
    const MaskVector ids = MaskVector{} + std::int32_t(primitiveId);
    std::memcpy(x + count, px, kLanes * sizeof(int));
    std::memcpy(y + count, py, kLanes * sizeof(int));
    std::memcpy(primitiveIds + count, &ids, sizeof ids);
    count += lanes;
  }

  // Moves lanes [N, count) (fewer than 8) to the front after a packet.
  void dropPacket() {
    for (int j = 0; j < kVaryings; ++j) std::memcpy(varyings[j], varyings[j] + N, kLanes * sizeof(float));
    std::memcpy(x, x + N, kLanes * sizeof(int));
    std::memcpy(y, y + N, kLanes * sizeof(int));
    std::memcpy(primitiveIds, primitiveIds + N, kLanes * sizeof(std::uint32_t));
    count -= N;
  }
};

// Shades the first `lanes` (1 .. N) queued pixels as one packet and writes
// them. The unused lanes repeat the first pixel: finite, never written.
template <class FS, int N, int kVaryings>
std::uint64_t shadeQueuedPacket(MixedPacketQueue<N, kVaryings>& q, int lanes, bool frontFacing, const FS& fs,
                                Framebuffer& fb, bool writePrimitiveIds) {
  using L = BasicFloatLanes<N>;
  for (int l = lanes; l < N; ++l) {
    for (int j = 0; j < kVaryings; ++j) q.varyings[j][l] = q.varyings[j][0];
    q.x[l] = q.x[0];
    q.y[l] = q.y[0];
    q.primitiveIds[l] = q.primitiveIds[0];
  }
  BasicFragmentContext<N> ctx;
  ctx.primitiveId = q.primitiveIds[0];  // such shaders do not read it (shader_api.h)
  ctx.frontFacing = frontFacing;
  ctx.mask = kAllLanesOf<N> >> (N - lanes);
  std::memcpy(ctx.x, q.x, sizeof ctx.x);
  std::memcpy(ctx.y, q.y, sizeof ctx.y);
  typename FS::template Varyings<L> packet;
  if constexpr (kVaryings > 0) {
    L soa[kVaryings];
    for (int j = 0; j < kVaryings; ++j) std::memcpy(&soa[j].v, q.varyings[j], sizeof soa[j].v);
    static_assert(sizeof(packet) == sizeof(soa));
    std::memcpy(&packet, soa, sizeof(soa));
  }
  const LaneVec4<L> shaded = fs.shadeFragments(packet, ctx);
  const L rgba[4] = {clampUnit(shaded.x), clampUnit(shaded.y), clampUnit(shaded.z), clampUnit(shaded.w)};
  storePacket<N>(rgba, ctx.primitiveId, ctx, fb, writePrimitiveIds, q.primitiveIds);
  return std::uint64_t(lanes);
}

// Triangles whose pixel box inside the tile has at most this many pixels go
// through the queues (at most 5 x 5 block rows' worth of candidates); larger
// ones fill packets of their own, with whole block rows as contiguous runs.
inline constexpr int kMixedPacketBoxPixels = 128;

// Deferred order, pass 2: shades each visible pixel once, in packets of N
// pixels of one triangle (N = 8, or 16 where the target has 16-lane
// registers and the shader takes WideFloatLanes): per triangle, its box's
// block rows are scanned for the pixels it owns; block rows owned whole
// become runs of contiguous lanes (N / 8 runs per packet), the rest are
// gathered N at a time (a pixel's result does not depend on its packet, its
// lane or N). Weights are recomputed exactly (weightsOfRow /
// weightsOfPixels). Returns the number of fragments shaded.
template <class FS, int N = kLanes>
std::uint64_t shadeDeferredBody(const TileJob& job, const TileScratch& scratch, const FS& fs, Framebuffer& fb) {
  static_assert(N == kLanes || N == 2 * kLanes);
  constexpr int kVaryings = kVaryingFloats<typename FS::template Varyings<float>>;
  constexpr int kRuns = N / kLanes;
  using L = BasicFloatLanes<N>;
  if (scratch.singleTriangle) return shadeSingleTriangle<FS, N>(job, scratch.slots.front(), fs, fb);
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
    const int bx0 = x0 - x0 % kBlockSize;
    const MaskVector slotLanes = MaskVector{} + std::int32_t(s);
    if constexpr (kPacketsMayMixTriangles<FS>) {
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
            shaded += shadeQueuedPacket<FS>(q, N, t.frontFacing, fs, fb, job.writePrimitiveIds);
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
      shadePacket<N, kVaryings, FS>(interpolation, weights, runs, fs, fb, job.writePrimitiveIds);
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
      shadePacket<N, kVaryings, FS>(interpolation, weights, pending, fs, fb, job.writePrimitiveIds);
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

    forEachOwnedBlockRow(scratch, rect, shift, bx0, x1, y0, y1, slotLanes,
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
  if constexpr (kPacketsMayMixTriangles<FS>) {
    for (int facing = 0; facing < 2; ++facing) {
      if (queues[facing].count > 0) {
        shaded += shadeQueuedPacket<FS>(queues[facing], queues[facing].count, facing == 1, fs, fb, job.writePrimitiveIds);
      }
    }
  }
  return shaded;
}

// Immediate order: every depth-passing fragment of every triangle binned to
// the tile is shaded as it is rasterized, in submission order.
template <class FS>
std::uint64_t rasterizeImmediateBody(const TileJob& job, const FS& fs, Framebuffer& fb) {
  constexpr int kVaryings = kVaryingFloats<typename FS::template Varyings<float>>;
  std::uint64_t shaded = 0;
  for (const SetupChunk& chunk : job.chunks) {
    for (std::uint32_t triangle : chunk.bin(job.tile)) {
      const SetupTriangle& t = chunk.triangles[triangle];
      const TriangleVaryings<kLanes, kVaryings> interpolation(chunk, triangle);
      coverTriangle<true>(t, job.rect, job.depth, fb, [&](int xs, int y, const BoolLanes&, LaneMask mask, const FloatLanes (&weights)[3]) {
        FragmentContext ctx{t.primitiveId, t.frontFacing, mask, {}, {}};
        setRunCoordinates(ctx, 0, xs, y);
        shadePacket<kLanes, kVaryings, FS>(interpolation, weights, ctx, fs, fb, job.writePrimitiveIds);
        shaded += std::uint64_t(std::popcount(mask));
      });
    }
  }
  return shaded;
}

}  // namespace tessera::raster
