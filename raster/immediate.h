// immediate.h — the immediate shading order (fragment shaders with
// kShadeEveryFragment, shader_api.h): every fragment that passes the depth
// test is shaded at once, packets being the covered pixels of one 8-pixel
// block row, in submission order.
#pragma once

#include <bit>
#include <cstdint>

#include "raster/coverage.h"
#include "raster/fragment_store.h"
#include "raster/interpolation.h"
#include "raster/shader_api.h"
#include "raster/tile_job.h"

namespace tessera::raster {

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
