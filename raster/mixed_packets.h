// mixed_packets.h — packets filled with the visible pixels of several small
// triangles of one facing (fragment shaders with kPacketsMayMixTriangles,
// shader_api.h), for deferred pass 2 (shade_pass.h).
#pragma once

#include <cstdint>
#include <cstring>

#include "raster/fragment_store.h"
#include "raster/interpolation.h"
#include "raster/lanes.h"
#include "raster/shader_api.h"

namespace tessera::raster {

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
template <class FS, int N, int kVaryings, bool kFma = (N == kWideLanes)>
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
  storePacket<N, kFma>(rgba, ctx.primitiveId, ctx, fb, writePrimitiveIds, q.primitiveIds);
  return std::uint64_t(lanes);
}

// Triangles whose pixel box inside the tile has at most this many pixels go
// through the queues; larger ones fill packets of their own, with whole
// owned runs of 8 as contiguous stores. Measured at 1 thread on the AVX-512
// kernels, alternating the binaries: 128 -> 512 took the bunny at 2160p
// (~67-pixel triangles) from 29.5-30.4 to 26.8-28.6 ms a frame, and left the
// bunny at 1080p, the 960- and 261k-triangle spheres and the full-screen
// layer within noise; 2048 was within noise of 512 everywhere. A triangle's
// own packets lose to the queue wherever its last packet of a tile is
// mostly empty.
inline constexpr int kMixedPacketBoxPixels = 512;

}  // namespace tessera::raster
