// pipeline.h — orchestration of one draw: vertex shading -> primitive
// assembly, culling, clipping and triangle setup -> binning into screen tiles
// -> per-tile rasterization, depth test and fragment shading.
//
// Determinism: the front end splits the triangle list into fixed-size chunks
// whose results are concatenated in chunk order; each tile is rasterized by
// exactly one task, walking chunks and their triangles in submission order;
// every pixel's value is a function of exact integer edge values only. So the
// framebuffer is bit-identical for any thread count and any tile size.
// Ownership: the pipeline never keeps the vertices, indices or shaders passed
// to draw() beyond the call.
// Does not: blend, stencil, or draw lines and points.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "raster/bin.h"
#include "raster/clip.h"
#include "raster/framebuffer.h"
#include "raster/index_validation.h"
#include "raster/isa.h"
#include "raster/parallel.h"
#include "raster/raster_state.h"
#include "raster/rasterize.h"
#include "raster/setup.h"
#include "raster/shader_api.h"
#include "raster/stage_timer.h"
#include "raster/tile_kernels.h"

namespace tessera::raster {

// Default tile edge in pixels; chosen by measurement (see README, "Performance").
inline constexpr int kDefaultTileSize = 64;

struct RenderOptions {
  int threads = 0;                   // 0 = all hardware threads
  int tileSize = kDefaultTileSize;   // a multiple of kLanes, 8..1024
  std::optional<Isa> isa = std::nullopt;  // back-end target; unset = defaultIsa() (TESSERA_ISA or the best)
};

// Counters and per-stage wall times, accumulated over draws until reset.
struct FrameStats {
  std::uint64_t trianglesIn = 0;          // triangles submitted
  std::uint64_t trianglesRasterized = 0;  // after culling, clipping (a clipped triangle may become several) and snapping
  std::uint64_t fragmentsShaded = 0;      // fragment-shader lanes run on real pixels: the visible pixels
                                          // (deferred order), or every depth-passing fragment (immediate)
  double msVertex = 0;                    // vertex stage
  double msSetup = 0;                     // assembly + clip + setup + binning
  double msRaster = 0;                    // rasterization + depth + shading
};

class Renderer {
 public:
  // Throws std::invalid_argument for a bad thread count or tile size, or
  // an instruction set this CPU lacks (or a bad TESSERA_ISA when unset).
  explicit Renderer(RenderOptions options = {});

  int threads() const { return arena_.threads(); }
  int tileSize() const { return tileSize_; }
  Isa isa() const { return isa_; }

  // Draws indexed triangles (three indices each) into `fb`. Primitive IDs
  // written are firstPrimitiveId + triangle index. Throws
  // std::invalid_argument if indices.size() is not a multiple of 3 or an
  // index is out of range. Triangles with a non-finite clip position are
  // dropped (and not counted as rasterized).
  template <VertexShader VS, FragmentShader FS>
    requires ShaderPair<VS, FS>
  void draw(Framebuffer& fb, const RasterState& state, std::span<const typename VS::Vertex> vertices,
            std::span<const std::uint32_t> indices, const VS& vs, const FS& fs,
            std::uint32_t firstPrimitiveId = 0);

  const FrameStats& stats() const { return stats_; }
  void resetStats() { stats_ = {}; }

 private:
  TaskArena arena_;
  int tileSize_;
  Isa isa_;
  FrameStats stats_;
  // Reused across draws and frames: no allocation per frame once warm.
  std::vector<float> vertexOutputs_;
  std::vector<SetupChunk> chunks_;
};

// ---------------------------------------------------------------------------
// Implementation of the draw template.

// Triangles per front-end task. Fixed (never derived from the thread count)
// so the chunk boundaries, and with them the output, do not depend on it.
inline constexpr std::size_t kTrianglesPerChunk = 4096;

template <VertexShader VS, FragmentShader FS>
  requires ShaderPair<VS, FS>
void Renderer::draw(Framebuffer& fb, const RasterState& state, std::span<const typename VS::Vertex> vertices,
                    std::span<const std::uint32_t> indices, const VS& vs, const FS& fs,
                    std::uint32_t firstPrimitiveId) {
  using Varyings = typename VS::template Varyings<float>;
  constexpr int kVaryings = kVaryingFloats<Varyings>;

  // Validate at the API boundary; nothing below checks again.
  validateTriangleIndices(indices, vertices.size());
  const std::size_t triangleCount = indices.size() / 3;
  stats_.trianglesIn += triangleCount;
  if (triangleCount == 0) return;

  // 1. Vertex stage, into packed floats [x, y, z, w, varyings...] per vertex.
  StageTimer timer;
  constexpr std::size_t kStride = 4 + std::size_t(kVaryings);
  vertexOutputs_.resize(vertices.size() * kStride);
  float* const outputs = vertexOutputs_.data();
  arena_.parallelFor(vertices.size(), 1024, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      const ShadedVertex<Varyings> v = vs.shadeVertex(vertices[i]);
      float* out = outputs + i * kStride;
      out[0] = v.posClip.x;
      out[1] = v.posClip.y;
      out[2] = v.posClip.z;
      out[3] = v.posClip.w;
      if constexpr (kVaryings > 0) std::memcpy(out + 4, &v.varyings, sizeof(float) * std::size_t(kVaryings));
    }
  });
  stats_.msVertex += timer.lapMs();

  // 2. Assembly, clipping, setup and binning, per chunk of triangles.
  const TileGrid grid(fb.width(), fb.height(), tileSize_);
  const std::size_t chunkCount = (triangleCount + kTrianglesPerChunk - 1) / kTrianglesPerChunk;
  if (chunks_.size() < chunkCount) chunks_.resize(chunkCount);
  const Viewport viewport{fb.width(), fb.height()};
  arena_.parallelFor(chunkCount, 1, [&](std::size_t begin, std::size_t end) {
    ClipScratch scratch(kVaryings);
    for (std::size_t c = begin; c < end; ++c) {
      SetupChunk& chunk = chunks_[c];
      chunk.reset(kVaryings);
      const std::size_t t0 = c * kTrianglesPerChunk;
      const std::size_t t1 = std::min(triangleCount, t0 + kTrianglesPerChunk);
      for (std::size_t t = t0; t < t1; ++t) {
        const float* const corners[3] = {outputs + indices[3 * t] * kStride, outputs + indices[3 * t + 1] * kStride,
                                         outputs + indices[3 * t + 2] * kStride};
        const std::uint32_t primitiveId = firstPrimitiveId + std::uint32_t(t);
        clipTriangle(corners, viewport, scratch, [&](const float* a, const float* b, const float* d) {
          setupTriangle(a, b, d, kVaryings, viewport, state.cull, primitiveId, chunk);
        });
      }
      binChunk(grid, chunk);
    }
  });
  for (std::size_t c = 0; c < chunkCount; ++c) stats_.trianglesRasterized += chunks_[c].triangles.size();
  stats_.msSetup += timer.lapMs();

  // 3. Rasterization and shading, one task per tile, on the chosen target.
  std::vector<std::uint64_t> fragmentsPerTile(grid.tileCount(), 0);
  const std::span<const SetupChunk> chunks(chunks_.data(), chunkCount);
  const CoverDeferredFn cover = coverDeferredKernel(isa_);
  const ShadeDeferredFn shade = shadeDeferredKernel<FS>(isa_);
  arena_.parallelFor(grid.tileCount(), 1, [&](std::size_t begin, std::size_t end) {
    TileScratch scratch;
    for (std::size_t tile = begin; tile < end; ++tile) {
      const TileJob job{grid.tileRect(tile), tile, chunks, state.depth, fb.hasPrimitiveIds()};
      if constexpr (kShadesEveryFragment<FS>) {
        fragmentsPerTile[tile] = rasterizeImmediateBody<FS>(job, fs, fb);
      } else {
        cover(job, fb, scratch);
        fragmentsPerTile[tile] = shade(job, scratch, &fs, fb);
      }
    }
  });
  for (std::uint64_t n : fragmentsPerTile) stats_.fragmentsShaded += n;
  stats_.msRaster += timer.lapMs();
}

}  // namespace tessera::raster
