// rasterize.h — the back end for one tile: coverage of 8-pixel packets from
// exact integer edge functions, window depth and the early depth test,
// perspective-correct interpolation of the declared varyings, the fragment
// shader, and the framebuffer write (colour clamped to [0, 1], NaN -> 0).
//
// Every value of a pixel is computed from that pixel's exact edge values, so
// it does not depend on the tile size, the packet the pixel falls in, or the
// order tiles run in: this is what makes the output bit-identical for any
// thread count and tile size.
// Does not: blend, or evaluate coverage hierarchically (a later SIMD issue).
#pragma once

#include <cstdint>
#include <cstring>
#include <span>

#include "raster/bin.h"
#include "raster/framebuffer.h"
#include "raster/raster_state.h"
#include "raster/setup.h"
#include "raster/shader_api.h"

namespace tessera::raster {

// Clamp to [0, 1] for the framebuffer write; NaN maps to 0 (both comparisons
// are false), so nothing in the framebuffer is ever NaN.
inline float clampUnit(float v) { return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; }

// Rasterizes one setup triangle inside one tile. Returns the number of
// fragments shaded (covered and depth-passed lanes).
template <int kVaryings, class FS>
std::uint64_t rasterizeTriangle(const SetupChunk& chunk, std::size_t triangle, const TileRect& rect,
                                const DepthState& depth, const FS& fs, Framebuffer& fb) {
  const SetupTriangle& t = chunk.triangles[triangle];
  const int x0 = t.minX > rect.x0 ? t.minX : rect.x0;
  const int x1 = t.maxX < rect.x1 - 1 ? t.maxX : rect.x1 - 1;  // inclusive
  const int y0 = t.minY > rect.y0 ? t.minY : rect.y0;
  const int y1 = t.maxY < rect.y1 - 1 ? t.maxY : rect.y1 - 1;
  if (x0 > x1 || y0 > y1) return 0;

  const float* vary[3] = {chunk.vertexVaryings(triangle, 0), chunk.vertexVaryings(triangle, 1),
                          chunk.vertexVaryings(triangle, 2)};
  const bool testDepth = depth.test;
  const bool writeDepth = depth.test && depth.write;
  // Packets start at multiples of kLanes: tiles are kLanes-aligned, so a
  // packet never straddles two tiles.
  const int packetStart = x0 - (x0 % kLanes);
  std::uint64_t shaded = 0;

  for (int y = y0; y <= y1; ++y) {
    const std::int64_t yFixed = std::int64_t(y) * kSubpixelOne + kSubpixelHalf;
    for (int xs = packetStart; xs <= x1; xs += kLanes) {
      const std::int64_t xFixed = std::int64_t(xs) * kSubpixelOne + kSubpixelHalf;
      // Exact edge values of the 8 pixel centres (integer steps of a * 256).
      std::int64_t e[3][kLanes];
      for (int k = 0; k < 3; ++k) {
        const std::int64_t base = t.edge[k].at(xFixed, yFixed);
        const std::int64_t step = t.edge[k].a * kSubpixelOne;
        for (int l = 0; l < kLanes; ++l) e[k][l] = base + step * l;
      }
      LaneMask mask = 0;
      for (int l = 0; l < kLanes; ++l) {
        const int x = xs + l;
        const bool inside = x >= x0 && x <= x1 && e[0][l] > t.edge[0].threshold && e[1][l] > t.edge[1].threshold &&
                            e[2][l] > t.edge[2].threshold;
        mask |= LaneMask(inside) << l;
      }
      if (mask == 0) continue;

      // Screen-space barycentrics. Inactive lanes get the centroid so that
      // nothing downstream sees an infinity or NaN from outside the triangle.
      float bary[3][kLanes];
      for (int l = 0; l < kLanes; ++l) {
        const bool on = (mask >> l) & 1u;
        for (int k = 0; k < 3; ++k) bary[k][l] = on ? float(e[k][l]) * t.invDoubleArea : 1.0f / 3.0f;
      }
      // Depth, linear in screen space (D3D/Vulkan; OpenGL's window z is too).
      float z[kLanes];
      for (int l = 0; l < kLanes; ++l) z[l] = bary[0][l] * t.zWindow[0] + bary[1][l] * t.zWindow[1] + bary[2][l] * t.zWindow[2];
      float* depthRow = &fb.depth(0, y);
      if (testDepth) {
        for (int l = 0; l < kLanes; ++l) {
          if (((mask >> l) & 1u) && !depthPasses(depth.func, z[l], depthRow[xs + l])) mask &= ~(LaneMask(1) << l);
        }
        if (mask == 0) continue;
        if (writeDepth) {
          for (int l = 0; l < kLanes; ++l) {
            if ((mask >> l) & 1u) depthRow[xs + l] = z[l];
          }
        }
      }

      // Perspective-correct weights: b_k = (l_k / w_k) / sum_j (l_j / w_j).
      typename FS::template Varyings<FloatLanes> packet;
      if constexpr (kVaryings > 0) {
        float weight[3][kLanes];
        for (int l = 0; l < kLanes; ++l) {
          const float f0 = bary[0][l] * t.invW[0], f1 = bary[1][l] * t.invW[1], f2 = bary[2][l] * t.invW[2];
          const float inv = 1.0f / (f0 + f1 + f2);
          weight[0][l] = f0 * inv;
          weight[1][l] = f1 * inv;
          weight[2][l] = f2 * inv;
        }
        float soa[kVaryings * kLanes];
        for (int j = 0; j < kVaryings; ++j) {
          for (int l = 0; l < kLanes; ++l) {
            soa[j * kLanes + l] = weight[0][l] * vary[0][j] + weight[1][l] * vary[1][j] + weight[2][l] * vary[2][j];
          }
        }
        static_assert(sizeof(packet) == sizeof(soa));
        std::memcpy(&packet, soa, sizeof(soa));
      }

      const FragmentContext ctx{t.primitiveId, t.frontFacing, xs, y, mask};
      const LaneVec4<FloatLanes> color = fs.shadeFragments(packet, ctx);
      glm::vec4* colorRow = &fb.color(0, y);
      std::uint32_t* idRow = &fb.primitiveId(0, y);
      for (int l = 0; l < kLanes; ++l) {
        if (!((mask >> l) & 1u)) continue;
        colorRow[xs + l] = glm::vec4(clampUnit(color.x[l]), clampUnit(color.y[l]), clampUnit(color.z[l]), clampUnit(color.w[l]));
        idRow[xs + l] = t.primitiveId;
        ++shaded;
      }
    }
  }
  return shaded;
}

// Rasterizes every triangle binned to `tile`, chunk by chunk, in submission order.
template <int kVaryings, class FS>
std::uint64_t rasterizeTile(const TileRect& rect, std::size_t tile, std::span<const SetupChunk> chunks,
                            const DepthState& depth, const FS& fs, Framebuffer& fb) {
  std::uint64_t shaded = 0;
  for (const SetupChunk& chunk : chunks) {
    for (std::uint32_t triangle : chunk.bin(tile)) {
      shaded += rasterizeTriangle<kVaryings, FS>(chunk, triangle, rect, depth, fs, fb);
    }
  }
  return shaded;
}

}  // namespace tessera::raster
