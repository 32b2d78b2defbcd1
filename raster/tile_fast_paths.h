// tile_fast_paths.h — pass 2 of a tile that holds one triangle
// (coverDeferredBody leaves it to pass 2): coverage, depth and shading in one
// pass (shadeSingleTriangle), and where the triangle covers the whole tile,
// rows of packets with no coverage test at all (shadeCoveredTile): a
// full-screen layer's tiles. Both give the bytes of the two passes.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>

#include "raster/coverage.h"
#include "raster/depth_bounds.h"
#include "raster/fragment_store.h"
#include "raster/interpolation.h"
#include "raster/lane_masks.h"
#include "raster/shader_api.h"
#include "raster/tile_job.h"

namespace tessera::raster {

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
template <class FS, int N, bool kDepthPassesEverywhere, bool kFma = (N == kWideLanes)>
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
        storeWholeRow<N, kFma>(rgba, x, y, t.primitiveId, fb, job.writePrimitiveIds);
      } else {
        storePacket<N, kFma>(rgba, t.primitiveId, ctx, fb, job.writePrimitiveIds);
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
// Paths: how pass 2 calls its paths (shade_pass.h, Pass2Paths), here
// shadeCoveredTile.
template <class FS, int N, bool kFma, class Paths>
std::uint64_t shadeSingleTriangle(const TileJob& job, const TileScratch::Slot& slot, const FS& fs, Framebuffer& fb,
                                  const TilePaths& paths) {
  constexpr int kVaryings = kVaryingFloats<typename FS::template Varyings<float>>;
  constexpr int kRuns = N / kLanes;
  using L = BasicFloatLanes<N>;
  const SetupChunk& chunk = *slot.chunk;
  const SetupTriangle& t = chunk.triangles[slot.triangle];
  if (job.depthPassesEverywhere) return Paths::template coveredTile<FS, N, true, kFma>(job, chunk, slot.triangle, fs, fb);
  if (paths.coveredTile && (job.rect.x1 - job.rect.x0) % N == 0 && triangleCoversRect(t, job.rect)) {
    return Paths::template coveredTile<FS, N, false, kFma>(job, chunk, slot.triangle, fs, fb);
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
    shadePacket<N, kVaryings, FS, kFma>(interpolation, weights, packet, fs, fb, job.writePrimitiveIds);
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

}  // namespace tessera::raster
