// coverage.h — hierarchical coverage of one triangle inside a tile from
// exact integer edge functions, with window depth, the early depth test and
// the screen weights of the covered pixels.
//
// A tile is walked in blocks of 8x8 pixels aligned to multiples of 8 in
// window coordinates (tiles are multiples of 8, so a block never straddles
// two tiles). Per block and edge, the edge value at the block's first pixel
// centre is computed exactly in int64; its minimum and maximum over the
// block's 64 centres follow from the signs of the steps. A block outside
// some edge is rejected; a block inside all three is fully covered and runs
// no per-pixel edge test; otherwise only the edges that cross the block are
// tested per pixel, one block row (8 lanes) at a time.
// Bit budget of the per-pixel test (the llvmpipe idea of block-relative
// values): an edge crosses a block only when its value v at the block origin
// satisfies |v - threshold| <= 7 (|a| + |b|) * 256, and a pixel of the block
// adds at most the same again. When |a| + |b| < 2^19 for every edge
// (SetupTriangle::blockEdges32: edges shorter than 2048 pixels in |dx|+|dy|)
// both are below 7 * 2^27 < 2^30, so v - threshold and every pixel's value
// fit in int32 with a factor 2 to spare; larger triangles take the same code
// in int64 (setup.h bounds every edge value below 2^49). The covered set is
// exactly the pixels with E > threshold for all three edges.
//
// Screen weights. A covered pixel's weight of vertex k is float(E_k) / (2
// area) with E_k its exact edge value; E_k is evaluated in double, where it
// is exact (an integer below 2^49 < 2^53), so float(E_k) is the one correct
// rounding on every target. Depth and the varyings use these weights.
#pragma once

#include <cstdint>
#include <cstring>
#include <type_traits>

#include "raster/framebuffer.h"
#include "raster/lane_masks.h"
#include "raster/lanes.h"
#include "raster/raster_state.h"
#include "raster/setup.h"
#include "raster/tile_job.h"

namespace tessera::raster {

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

}  // namespace tessera::raster
