// rasterize.h — the back end for one tile: coverage of 8-pixel packets from
// exact integer edge functions, window depth and the early depth test,
// perspective-correct interpolation of the declared varyings, the fragment
// shader, and the framebuffer write (colour clamped to [0, 1], NaN -> 0).
//
// Two shading orders, chosen per fragment shader (shader_api.h):
// - deferred (default): the tile's triangles are first all rasterized for
//   coverage and depth in submission order, recording for each pixel the last
//   triangle that wrote it; then every visible pixel is shaded exactly once,
//   in packets filled with pixels of one triangle. Because shading has no side
//   effects and nothing blends, a pixel's colour is the shader's function of
//   the last fragment written there either way, so this equals shading every
//   fragment bit for bit, while it shades no hidden fragment and fills packets
//   even for triangles a few pixels wide.
// - immediate: every fragment that passes the depth test is shaded at once,
//   packets being runs of 8 adjacent pixels of one row.
// Every value of a pixel is computed from that pixel's exact edge values, so
// it depends neither on the tile size, nor on the packet the pixel lands in,
// nor on the order tiles run in: the output is bit-identical for any thread
// count and tile size.
// Does not: blend, or evaluate coverage hierarchically (a later SIMD issue).
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>
#include <span>
#include <vector>

#include "raster/bin.h"
#include "raster/framebuffer.h"
#include "raster/raster_state.h"
#include "raster/setup.h"
#include "raster/shader_api.h"

namespace tessera::raster {

// Clamp to [0, 1] for the framebuffer write; NaN maps to 0 (both comparisons
// are false), so nothing in the framebuffer is ever NaN.
inline float clampUnit(float v) { return v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f; }

// Exact edge values of pixel (x, y)'s centre.
inline void edgeValuesAt(const SetupTriangle& t, int x, int y, std::int64_t e[3]) {
  const std::int64_t xFixed = std::int64_t(x) * kSubpixelOne + kSubpixelHalf;
  const std::int64_t yFixed = std::int64_t(y) * kSubpixelOne + kSubpixelHalf;
  for (int k = 0; k < 3; ++k) e[k] = t.edge[k].at(xFixed, yFixed);
}

// Screen-space barycentric weight of vertex k from its edge value. The same
// expression serves depth and varyings in both shading orders, so a pixel's
// values never depend on which path computed them.
inline float screenWeight(const SetupTriangle& t, std::int64_t edgeValue) {
  return float(edgeValue) * t.invDoubleArea;
}

// Interpolates the triangle's varyings at the packet's lanes (screen weights
// in `bary`), runs the fragment shader and writes the masked lanes.
template <int kVaryings, class FS>
void shadePacket(const SetupChunk& chunk, std::size_t triangle, const float (&bary)[3][kLanes],
                 const FragmentContext& ctx, const FS& fs, Framebuffer& fb) {
  const SetupTriangle& t = chunk.triangles[triangle];
  typename FS::template Varyings<FloatLanes> packet;
  if constexpr (kVaryings > 0) {
    const float* vary[3] = {chunk.vertexVaryings(triangle, 0), chunk.vertexVaryings(triangle, 1),
                            chunk.vertexVaryings(triangle, 2)};
    // Perspective-correct weights: b_k = (l_k / w_k) / sum_j (l_j / w_j).
    float weight[3][kLanes];
    for (int l = 0; l < kLanes; ++l) {
      const float f0 = bary[0][l] * t.invW[0], f1 = bary[1][l] * t.invW[1], f2 = bary[2][l] * t.invW[2];
      const float inv = 1.0f / (f0 + f1 + f2);  // > 0: weights are >= 0, not all 0, and every 1/w > 0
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
  const LaneVec4<FloatLanes> color = fs.shadeFragments(packet, ctx);
  for (int l = 0; l < kLanes; ++l) {
    if (!((ctx.mask >> l) & 1u)) continue;
    fb.color(ctx.x[l], ctx.y[l]) =
        glm::vec4(clampUnit(color.x[l]), clampUnit(color.y[l]), clampUnit(color.z[l]), clampUnit(color.w[l]));
    fb.primitiveId(ctx.x[l], ctx.y[l]) = t.primitiveId;
  }
}

// Calls visit(xs, y, mask, bary) for every packet of 8 adjacent pixels of a
// row (xs a multiple of kLanes) in which some pixel of the triangle, inside
// `rect`, is covered and passes the depth test; writes depth where enabled.
// bary holds screen weights for the masked lanes and the centroid elsewhere,
// so nothing downstream sees an infinity or NaN from outside the triangle.
template <class Visit>
void coverTriangle(const SetupTriangle& t, const TileRect& rect, const DepthState& depth, Framebuffer& fb,
                   Visit&& visit) {
  const int x0 = t.minX > rect.x0 ? t.minX : rect.x0;
  const int x1 = t.maxX < rect.x1 - 1 ? t.maxX : rect.x1 - 1;  // inclusive
  const int y0 = t.minY > rect.y0 ? t.minY : rect.y0;
  const int y1 = t.maxY < rect.y1 - 1 ? t.maxY : rect.y1 - 1;
  if (x0 > x1 || y0 > y1) return;
  const bool writeDepth = depth.test && depth.write;
  // Tiles are kLanes-aligned, so a packet never straddles two tiles.
  const int packetStart = x0 - (x0 % kLanes);

  for (int y = y0; y <= y1; ++y) {
    float* depthRow = &fb.depth(0, y);
    for (int xs = packetStart; xs <= x1; xs += kLanes) {
      // Exact edge values of the 8 centres, in integer steps of a * 256.
      std::int64_t e[3];
      edgeValuesAt(t, xs, y, e);
      std::int64_t lane[3][kLanes];
      for (int k = 0; k < 3; ++k) {
        const std::int64_t step = t.edge[k].a * kSubpixelOne;
        for (int l = 0; l < kLanes; ++l) lane[k][l] = e[k] + step * l;
      }
      LaneMask mask = 0;
      for (int l = 0; l < kLanes; ++l) {
        const int x = xs + l;
        const bool inside = x >= x0 && x <= x1 && lane[0][l] > t.edge[0].threshold &&
                            lane[1][l] > t.edge[1].threshold && lane[2][l] > t.edge[2].threshold;
        mask |= LaneMask(inside) << l;
      }
      if (mask == 0) continue;

      float bary[3][kLanes];
      for (int l = 0; l < kLanes; ++l) {
        const bool on = (mask >> l) & 1u;
        for (int k = 0; k < 3; ++k) bary[k][l] = on ? screenWeight(t, lane[k][l]) : 1.0f / 3.0f;
      }
      if (depth.test) {
        // Depth, linear in screen space (D3D/Vulkan; OpenGL's window z is too).
        float z[kLanes];
        for (int l = 0; l < kLanes; ++l) {
          z[l] = bary[0][l] * t.zWindow[0] + bary[1][l] * t.zWindow[1] + bary[2][l] * t.zWindow[2];
        }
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
      visit(xs, y, mask, bary);
    }
  }
}

// Per-task working memory of the deferred order, reused across tiles.
struct TileScratch {
  struct Slot {
    const SetupChunk* chunk;
    std::uint32_t triangle;
  };
  std::vector<Slot> slots;            // the tile's triangles in submission order
  std::vector<std::uint32_t> owner;   // per tile pixel: slot of the last fragment written, or kNone
  std::vector<std::uint32_t> start;   // per slot: first entry in `pixels`
  std::vector<std::uint32_t> pixels;  // tile pixel indices grouped by slot, row-major within a slot
  static constexpr std::uint32_t kNone = 0xFFFFFFFFu;
};

// Rasterizes and shades every triangle binned to `tile`, in submission
// order. Returns the number of fragments shaded.
template <int kVaryings, class FS>
std::uint64_t rasterizeTile(const TileRect& rect, std::size_t tile, std::span<const SetupChunk> chunks,
                            const DepthState& depth, const FS& fs, Framebuffer& fb, TileScratch& scratch) {
  std::uint64_t shaded = 0;
  if constexpr (kShadesEveryFragment<FS>) {
    (void)scratch;
    for (const SetupChunk& chunk : chunks) {
      for (std::uint32_t triangle : chunk.bin(tile)) {
        const SetupTriangle& t = chunk.triangles[triangle];
        coverTriangle(t, rect, depth, fb, [&](int xs, int y, LaneMask mask, const float (&bary)[3][kLanes]) {
          FragmentContext ctx{t.primitiveId, t.frontFacing, mask, {}, {}};
          for (int l = 0; l < kLanes; ++l) {
            ctx.x[l] = xs + l;
            ctx.y[l] = y;
          }
          shadePacket<kVaryings, FS>(chunk, triangle, bary, ctx, fs, fb);
          shaded += std::uint64_t(std::popcount(mask));
        });
      }
    }
    return shaded;
  } else {
    // Pass 1: coverage and depth, remembering the last writer of each pixel.
    const int tileWidth = rect.x1 - rect.x0;
    const std::size_t pixelCount = std::size_t(tileWidth) * std::size_t(rect.y1 - rect.y0);
    scratch.slots.clear();
    scratch.owner.assign(pixelCount, TileScratch::kNone);
    for (const SetupChunk& chunk : chunks) {
      for (std::uint32_t triangle : chunk.bin(tile)) {
        const std::uint32_t slot = std::uint32_t(scratch.slots.size());
        scratch.slots.push_back({&chunk, triangle});
        coverTriangle(chunk.triangles[triangle], rect, depth, fb,
                      [&](int xs, int y, LaneMask mask, const float (&)[3][kLanes]) {
                        std::uint32_t* row = scratch.owner.data() + std::size_t(y - rect.y0) * std::size_t(tileWidth);
                        for (int l = 0; l < kLanes; ++l) {
                          if ((mask >> l) & 1u) row[xs + l - rect.x0] = slot;
                        }
                      });
      }
    }
    if (scratch.slots.empty()) return 0;

    // Group visible pixels by slot (counting sort, row-major within a slot).
    const std::size_t slotCount = scratch.slots.size();
    scratch.start.assign(slotCount + 1, 0);
    for (std::uint32_t s : scratch.owner) {
      if (s != TileScratch::kNone) ++scratch.start[s + 1];
    }
    for (std::size_t s = 0; s < slotCount; ++s) scratch.start[s + 1] += scratch.start[s];
    scratch.pixels.resize(scratch.start[slotCount]);
    {
      std::vector<std::uint32_t>& cursor = scratch.start;  // advanced while filling, restored below
      for (std::size_t p = 0; p < pixelCount; ++p) {
        const std::uint32_t s = scratch.owner[p];
        if (s != TileScratch::kNone) scratch.pixels[cursor[s]++] = std::uint32_t(p);
      }
      // cursor[s] now equals the old start[s + 1]: shift back by one slot.
      for (std::size_t s = slotCount; s > 0; --s) scratch.start[s] = scratch.start[s - 1];
      scratch.start[0] = 0;
    }

    // Pass 2: shade each visible pixel once, 8 pixels of one triangle at a time.
    for (std::size_t s = 0; s < slotCount; ++s) {
      const std::uint32_t begin = scratch.start[s], end = scratch.start[s + 1];
      if (begin == end) continue;
      const SetupChunk& chunk = *scratch.slots[s].chunk;
      const std::uint32_t triangle = scratch.slots[s].triangle;
      const SetupTriangle& t = chunk.triangles[triangle];
      for (std::uint32_t i = begin; i < end; i += kLanes) {
        const int lanes = int(end - i < std::uint32_t(kLanes) ? end - i : std::uint32_t(kLanes));
        FragmentContext ctx{t.primitiveId, t.frontFacing, LaneMask((1u << lanes) - 1u), {}, {}};
        float bary[3][kLanes];
        for (int l = 0; l < kLanes; ++l) {
          // Unused lanes repeat the first pixel: finite values, never written.
          const std::uint32_t p = scratch.pixels[i + std::uint32_t(l < lanes ? l : 0)];
          ctx.x[l] = rect.x0 + int(p % std::uint32_t(tileWidth));
          ctx.y[l] = rect.y0 + int(p / std::uint32_t(tileWidth));
          std::int64_t e[3];
          edgeValuesAt(t, ctx.x[l], ctx.y[l], e);
          for (int k = 0; k < 3; ++k) bary[k][l] = screenWeight(t, e[k]);
        }
        shadePacket<kVaryings, FS>(chunk, triangle, bary, ctx, fs, fb);
        shaded += std::uint64_t(lanes);
      }
    }
    return shaded;
  }
}

}  // namespace tessera::raster
