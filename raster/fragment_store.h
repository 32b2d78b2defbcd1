// fragment_store.h — the framebuffer write of shaded packets: colour
// (float RGBA or RGBA8), and primitive IDs where the draw fills them.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>

#include "raster/framebuffer.h"
#include "raster/interpolation.h"
#include "raster/lane_masks.h"
#include "raster/lanes.h"
#include "raster/shader_api.h"

namespace tessera::raster {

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
// primitiveId. kFma: the RGBA8 pack's form (lanesPackUnorm8), true only
// where the target has the FMA.
template <int N, bool kFma = (N == kWideLanes)>
void storePacket(const BasicFloatLanes<N> (&rgba)[4], std::uint32_t primitiveId, const BasicFragmentContext<N>& ctx,
                 Framebuffer& fb, bool writePrimitiveIds, const std::uint32_t* laneIds = nullptr) {
  const bool unorm8 = fb.colorPlane() == ColorPlane::Unorm8;
  std::uint32_t packed[N];  // ColorPlane::Unorm8 pixels
  if (unorm8) {
    const auto lanes = lanesPackUnorm8<N, kFma>(rgba);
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

// Interpolates the triangle's varyings at the packet's N lanes (screen
// weights in `weights`), runs the fragment shader and writes the masked
// lanes, run of 8 by run of 8.
template <int N, int kVaryings, class FS, bool kFma = (N == kWideLanes)>
void shadePacket(const TriangleVaryings<N, kVaryings>& t, const BasicFloatLanes<N> (&weights)[3],
                 const BasicFragmentContext<N>& ctx, const FS& fs, Framebuffer& fb, bool writePrimitiveIds) {
  BasicFloatLanes<N> rgba[4];
  shadeLanes(t, weights, ctx, fs, rgba);
  storePacket<N, kFma>(rgba, t.primitiveId, ctx, fb, writePrimitiveIds);
}

// Writes N shaded pixels (x .. x + N - 1, y), every lane: one contiguous
// store per plane.
template <int N, bool kFma = (N == kWideLanes)>
inline void storeWholeRow(const BasicFloatLanes<N> (&rgba)[4], int x, int y, std::uint32_t primitiveId,
                          Framebuffer& fb, bool writePrimitiveIds) {
  if (fb.colorPlane() == ColorPlane::Unorm8) {
    const auto packed = lanesPackUnorm8<N, kFma>(rgba);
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

}  // namespace tessera::raster
