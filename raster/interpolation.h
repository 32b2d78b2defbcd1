// interpolation.h — a triangle's varyings at a packet of pixels,
// perspective-correct from the screen weights, and the fragment shader's
// call on them (its colour clamped to [0, 1], NaN -> 0).
#pragma once

#include <cstdint>
#include <cstring>

#include "raster/framebuffer.h"
#include "raster/lane_masks.h"
#include "raster/lanes.h"
#include "raster/lane_vec.h"
#include "raster/setup.h"
#include "raster/shader_api.h"

namespace tessera::raster {

// clampUnit (framebuffer.h) in every lane: NaN maps to 0.
template <int N>
inline BasicFloatLanes<N> clampUnit(const BasicFloatLanes<N>& v) {
  using L = BasicFloatLanes<N>;
  return lanesSelect(v > L(0.0f), lanesSelect(v < L(1.0f), v, L(1.0f)), L(0.0f));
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

  // Uninitialized: lanes filled one by one (row_order_pass.h, setLane).
  TriangleVaryings() = default;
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
  // Lane `lane` only, with the constants of `triangle` (the others keep theirs).
  void setLane(int lane, const SetupChunk& chunk, std::size_t triangle) {
    if constexpr (kVaryings > 0) {
      const SetupTriangle& t = chunk.triangles[triangle];
      for (int k = 0; k < 3; ++k) {
        invW[k][lane] = t.invW[k];
        const float* v = chunk.vertexVaryings(triangle, k);
        for (int j = 0; j < kVaryings; ++j) vary[k][j][lane] = v[j];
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

}  // namespace tessera::raster
