// front_end.h — the draw calls and their front end (Renderer::draw,
// drawWithCornerVaryings, drawValidated): index validation, the choice of
// the vertex stage's grain, and per batch of chunks the primitive assembly,
// culling, clipping, triangle setup and binning of each chunk on the
// renderer's threads, before the batch's tile pass (tile_pass.h).
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "raster/bin.h"
#include "raster/clip.h"
#include "raster/index_validation.h"
#include "raster/renderer.h"
#include "raster/setup.h"
#include "raster/shader_api.h"
#include "raster/stage_timer.h"
#include "raster/tile_pass.h"
#include "raster/vertex_stage.h"

namespace tessera::raster {

template <VertexShader VS, FragmentShader FS>
  requires ShaderPair<VS, FS>
void Renderer::draw(Framebuffer& fb, const RasterState& state, std::span<const typename VS::Vertex> vertices,
                    std::span<const std::uint32_t> indices, const VS& vs, const FS& fs,
                    std::uint32_t firstPrimitiveId) {
  // Validate at the API boundary; nothing below checks again.
  validateTriangleIndices(indices, vertices.size(), chunkRanges_);
  drawValidated(fb, state, vertices, indices, chunkRanges_, vs, fs, firstPrimitiveId);
}

template <VertexShader VS, FragmentShader FS>
  requires ShaderPair<VS, FS>
void Renderer::draw(Framebuffer& fb, const RasterState& state, std::span<const typename VS::Vertex> vertices,
                    const ValidatedIndices& indices, const VS& vs, const FS& fs, std::uint32_t firstPrimitiveId) {
  indices.checkVertexCount(vertices.size());
  drawValidated(fb, state, vertices, indices.indices(), indices.chunkRanges(), vs, fs, firstPrimitiveId);
}

template <VertexShader VS, FragmentShader FS>
  requires ShaderPair<VS, FS>
void Renderer::draw(Framebuffer& fb, const RasterState& state, std::span<const typename VS::Vertex> vertices,
                    const ValidatedIndices& indices, const TriangleFill& fill, const VS& vs, const FS& fs,
                    std::uint32_t firstPrimitiveId) {
  indices.checkVertexCount(vertices.size());
  drawValidated(fb, state, vertices, indices.indices(), indices.chunkRanges(), vs, fs, firstPrimitiveId, nullptr,
                &fill);
}

template <VertexShader VS, FragmentShader FS>
  requires(kVaryingFloats<typename VS::template Varyings<float>> == 0)
void Renderer::drawWithCornerVaryings(Framebuffer& fb, const RasterState& state,
                                      std::span<const typename VS::Vertex> vertices, const ValidatedIndices& indices,
                                      std::span<const float> cornerVaryings, const VS& vs, const FS& fs,
                                      std::uint32_t firstPrimitiveId) {
  drawCornerVaryings(fb, state, vertices, indices, cornerVaryings, nullptr, vs, fs, firstPrimitiveId);
}

template <VertexShader VS, FragmentShader FS>
  requires(kVaryingFloats<typename VS::template Varyings<float>> == 0)
void Renderer::drawWithCornerVaryings(Framebuffer& fb, const RasterState& state,
                                      std::span<const typename VS::Vertex> vertices, const ValidatedIndices& indices,
                                      std::span<const float> cornerVaryings, const TriangleFill& fill,
                                      const VS& vs, const FS& fs, std::uint32_t firstPrimitiveId) {
  drawCornerVaryings(fb, state, vertices, indices, cornerVaryings, &fill, vs, fs, firstPrimitiveId);
}

template <VertexShader VS, FragmentShader FS>
void Renderer::drawCornerVaryings(Framebuffer& fb, const RasterState& state,
                                  std::span<const typename VS::Vertex> vertices, const ValidatedIndices& indices,
                                  std::span<const float> cornerVaryings, const TriangleFill* fill, const VS& vs,
                                  const FS& fs, std::uint32_t firstPrimitiveId) {
  constexpr std::size_t kVaryings = std::size_t(kVaryingFloats<typename FS::template Varyings<float>>);
  indices.checkVertexCount(vertices.size());
  if (cornerVaryings.size() != indices.indices().size() * kVaryings) {
    throw std::invalid_argument(std::to_string(cornerVaryings.size()) + " corner varyings for " +
                                std::to_string(indices.indices().size()) + " corners of " + std::to_string(kVaryings) +
                                " floats each");
  }
  drawValidated(fb, state, vertices, indices.indices(), indices.chunkRanges(), vs, fs, firstPrimitiveId,
                cornerVaryings.data(), fill);
}

template <VertexShader VS, FragmentShader FS>
void Renderer::drawValidated(Framebuffer& fb, const RasterState& state, std::span<const typename VS::Vertex> vertices,
                             std::span<const std::uint32_t> indices, std::span<const IndexRange> chunkRanges,
                             const VS& vs, const FS& fs, std::uint32_t firstPrimitiveId, const float* cornerVaryings,
                             const TriangleFill* fill) {
  // The vertex stage writes the vertex shader's varyings (none for a draw
  // with corner varyings); setup and shading use the fragment shader's.
  constexpr int kVertexVaryings = kVaryingFloats<typename VS::template Varyings<float>>;
  constexpr int kVaryings = kVaryingFloats<typename FS::template Varyings<float>>;
  static_assert(kVertexVaryings == kVaryings || kVertexVaryings == 0);

  const std::size_t triangleCount = indices.size() / 3;
  stats_.trianglesIn += triangleCount;
  if (triangleCount == 0) {
    applyPendingClear(fb);  // no tile pass to fold it into
    return;
  }

  // Batches of chunksPerBatch_ chunks: each batch's triangles are set up and
  // binned, and the batch is rasterized before the next batch starts, so the
  // front end holds one batch's triangles, not the mesh's. The bytes do not
  // depend on the batching: a batch draws over the earlier ones through the
  // depth (and ID) planes exactly as its triangles would in one pass, each
  // pixel keeping the values of the last fragment that passed the test in
  // submission order (the deferred order shades that fragment, shade_pass.h).
  const std::size_t chunkCount = chunkRanges.size();  // ceil(triangleCount / kTrianglesPerChunk)
  const std::size_t batchChunks = std::size_t(chunksPerBatch_);
  const std::size_t batchCount = (chunkCount + batchChunks - 1) / batchChunks;
  // 1. Vertex stage, per chunk, per batch or for all vertices (planVertexStage).
  const VertexPlan plan = planVertexStage(chunkRanges, vertices.size());
  StageTimer timer;
  constexpr std::size_t kStride = 4 + std::size_t(kVertexVaryings);
  const Viewport viewport{fb.width(), fb.height(), state.clipDepth, subpixelBits_};
  const std::size_t workers = std::size_t(arena_.threads());
  // The vertex stage of [first, last) on all threads, into sharedVertices_.
  auto shadeShared = [&](std::size_t first, std::size_t last) {
    arena_.parallelFor(last - first, 1024, [&](std::size_t begin, std::size_t end) {
      shadeVertexRangeAt(vertices, first + begin, first + end, vs, viewport,
                         sharedVertices_.outputs.data() + begin * kStride, sharedVertices_.snapped.data() + begin,
                         sharedVertices_.inside.data() + begin);
    });
    stats_.verticesShaded += last - first;
    stats_.msVertex += timer.lapMs();
  };
  if (plan.grain == VertexGrain::Chunk) {
    if (chunkVertices_.size() != workers) chunkVertices_.resize(workers);
    for (VertexStageBuffers& buffers : chunkVertices_) buffers.resize(plan.chunkLargest, kStride);
    stats_.verticesShaded += plan.chunkTotal;
  } else if (plan.grain == VertexGrain::Batch) {
    sharedVertices_.resize(plan.batchLargest, kStride);
  } else {
    sharedVertices_.resize(vertices.size(), kStride);
    shadeShared(0, vertices.size());
  }

  const TileGrid grid(fb.width(), fb.height(), tileSize_);
  if (chunks_.size() < std::min(batchChunks, chunkCount)) chunks_.resize(std::min(batchChunks, chunkCount));
  constexpr std::size_t kClipStride = 4 + std::size_t(kVaryings);  // a clipper corner: position, then FS's varyings
  if (clipScratch_.size() != workers || clipScratch_.front().stride() != int(kClipStride)) {
    clipScratch_.assign(workers, ClipScratch(kVaryings));
  }
  for (std::size_t b = 0; b < batchCount; ++b) {
    const std::size_t firstChunk = b * batchChunks, batchChunkCount = std::min(chunkCount - firstChunk, batchChunks);
    if (plan.grain == VertexGrain::Batch) shadeShared(batchRanges_[b].begin, batchRanges_[b].end);
    const std::size_t sharedBase = plan.grain == VertexGrain::Batch ? batchRanges_[b].begin : 0;

    // 2. Assembly, clipping, setup and binning, per chunk of triangles (with
    // the chunk's vertex stage first when it has its own, and the
    // on-demand inputs of the triangles that reach setup when the draw has
    // a fill). The section's wall time is split between msVertex,
    // msApplication and msSetup in the ratio of the parts' summed task times.
    vertexTaskMs_.assign(workers, 0.0);
    fillTaskMs_.assign(workers, 0.0);
    setupTaskMs_.assign(workers, 0.0);
    if (fill && fillTriangles_.size() != workers) fillTriangles_.resize(workers);
    arena_.parallelForWorkers(batchChunkCount, 1, [&](std::size_t worker, std::size_t begin, std::size_t end) {
      ClipScratch& scratch = clipScratch_[worker];
      double rangeVertexMs = 0, rangeFillMs = 0, rangeSetupMs = 0;  // added to the per-worker sums once, at the end
      for (std::size_t c = begin; c < end; ++c) {
        SetupChunk& chunk = chunks_[c];
        chunk.reset(kVaryings);
        StageTimer taskTimer;
        const float* outputs = sharedVertices_.outputs.data();
        const SnappedVertex* snapped = sharedVertices_.snapped.data();
        const std::uint8_t* inside = sharedVertices_.inside.data();
        std::size_t base = sharedBase;  // vertex i is at i - base
        if (plan.grain == VertexGrain::Chunk) {
          const IndexRange range = chunkRanges[firstChunk + c];
          VertexStageBuffers& own = chunkVertices_[worker];
          shadeVertexRangeAt(vertices, range.begin, range.end, vs, viewport, own.outputs.data(), own.snapped.data(),
                             own.inside.data());
          outputs = own.outputs.data();
          snapped = own.snapped.data();
          inside = own.inside.data();
          base = range.begin;
          rangeVertexMs += taskTimer.lapMs();
        }
        const std::size_t t0 = (firstChunk + c) * kTrianglesPerChunk;
        const std::size_t t1 = std::min(triangleCount, t0 + kTrianglesPerChunk);
        const ChunkVertices chunkVertices{outputs, snapped, inside, base};
        const std::vector<std::uint32_t>* reaching = nullptr;
        if (fill) {
          reaching = &fillTriangles_[worker];
          trianglesReachingSetup(chunkVertices, indices, t0, t1, viewport, state.cull, fillTriangles_[worker]);
          (*fill)(*reaching);
          rangeFillMs += taskTimer.lapMs();
        }
        setupChunkTriangles<kStride, kVaryings>(chunkVertices, indices, t0, t1, reaching,
                                                 cornerVaryings, viewport, state.cull, firstPrimitiveId, scratch,
                                                 chunk);
        binChunk(grid, chunk);
        rangeSetupMs += taskTimer.lapMs();
      }
      vertexTaskMs_[worker] += rangeVertexMs;
      fillTaskMs_[worker] += rangeFillMs;
      setupTaskMs_[worker] += rangeSetupMs;
    });
    for (std::size_t c = 0; c < batchChunkCount; ++c) stats_.trianglesRasterized += chunks_[c].triangles.size();
    addSetupSectionMs(timer.lapMs());

    // 3. Rasterization and shading of the batch.
    rasterizeChunks(fb, state, fs, grid, std::span<const SetupChunk>(chunks_.data(), batchChunkCount), b == 0,
                    timer);
  }
}

template <std::size_t kStride, int kVaryings>
void Renderer::setupChunkTriangles(const ChunkVertices& v, std::span<const std::uint32_t> indices, std::size_t t0,
                                   std::size_t t1, const std::vector<std::uint32_t>* reaching,
                                   const float* cornerVaryings, const Viewport& viewport, CullMode cull,
                                   std::uint32_t firstPrimitiveId, ClipScratch& scratch, SetupChunk& chunk) {
  constexpr std::size_t kClipStride = 4 + std::size_t(kVaryings);  // a clipper corner: position, then FS's varyings
  // Triangle t, whose snapped-corner tests have already passed if `tested`.
  auto setupOne = [&](std::size_t t, bool tested) [[gnu::always_inline]] {
    const std::size_t i0 = indices[3 * t] - v.base, i1 = indices[3 * t + 1] - v.base, i2 = indices[3 * t + 2] - v.base;
    const float* const corners[3] = {v.outputs + i0 * kStride, v.outputs + i1 * kStride, v.outputs + i2 * kStride};
    const std::uint32_t primitiveId = firstPrimitiveId + std::uint32_t(t);
    const float* const cornerOwn = cornerVaryings ? cornerVaryings + 3 * t * std::size_t(kVaryings) : nullptr;
    if (v.inside[i0] & v.inside[i1] & v.inside[i2]) {
      // Trivially accepted: the clipper would return the corners
      // unchanged. Setup's own rejection first, on the snapped corners
      // in place: most triangles of a dense mesh are back faces or fall
      // between pixel centres, and need no corner records.
      if (!tested && !snappedTriangleKept(v.snapped[i0], v.snapped[i1], v.snapped[i2], viewport, cull)) return;
      const SnappedVertex corner[3] = {v.snapped[i0], v.snapped[i1], v.snapped[i2]};
      const float* const varyings[3] = {
          cornerOwn ? cornerOwn : corners[0] + 4, cornerOwn ? cornerOwn + kVaryings : corners[1] + 4,
          cornerOwn ? cornerOwn + 2 * kVaryings : corners[2] + 4};
      setupSnappedTriangle(corner, varyings, kVaryings, viewport, cull, primitiveId, chunk);
      return;
    }
    auto setup = [&](const float* a, const float* b, const float* d) {
      setupTriangle(a, b, d, kVaryings, viewport, cull, primitiveId, chunk);
    };
    if (cornerOwn) {
      // The clipper takes [x, y, z, w, varyings...] per corner: assembled
      // from the shared position and the corner's own varyings.
      float assembled[3][kClipStride];
      const float* const assembledCorners[3] = {assembled[0], assembled[1], assembled[2]};
      for (int k = 0; k < 3; ++k) {
        std::memcpy(assembled[k], corners[k], 4 * sizeof(float));
        std::memcpy(assembled[k] + 4, cornerOwn + std::size_t(k) * kVaryings,
                    sizeof(float) * std::size_t(kVaryings));
      }
      clipTriangle(assembledCorners, viewport, scratch, setup);
    } else {
      clipTriangle(corners, viewport, scratch, setup);
    }
  };
  if (reaching) {
    for (const std::uint32_t t : *reaching) setupOne(t, true);
  } else {
    for (std::size_t t = t0; t < t1; ++t) setupOne(t, false);
  }
}

}  // namespace tessera::raster
