// front_end.cpp — the draw's non-template front-end parts: where the vertex
// stage runs, which triangles reach setup (for a draw's on-demand inputs),
// and how a setup section's time is reported.
// Does not: shade, clip or set up anything (front_end.h does, per draw).
#include <algorithm>

#include "raster/renderer.h"

namespace tessera::raster {

// The vertex stage runs, where the index order allows, over the vertices each
// chunk (or else each batch) indexes, so a draw holds those of one chunk per
// worker (or of one batch), not the mesh's. A vertex in two ranges is shaded
// twice, to the same values (shading and snapping depend on the vertex
// alone). The finest grain whose ranges do not shade the vertices more than
// 1.25 times over in all is taken:
// - per chunk: each chunk's task shades its range just before setting up its
//   triangles, so the outputs are read by the core that wrote them (written
//   by one core and read by another they cost a 69k-triangle mesh's setup
//   1.6x its one-thread time at 2 threads);
// - per batch, on all threads, before the batch's setup: a grid mesh whose
//   rows are about a chunk long (a sphere's rings) has chunks overlapping by
//   half, its batches by a thirty-second;
// - else (an index order without locality) every vertex once, before the
//   first batch.
Renderer::VertexPlan Renderer::planVertexStage(std::span<const IndexRange> chunkRanges, std::size_t vertexCount) {
  const std::size_t chunkCount = chunkRanges.size();
  const std::size_t batchChunks = std::size_t(chunksPerBatch_);
  const std::size_t batchCount = (chunkCount + batchChunks - 1) / batchChunks;
  VertexPlan plan{VertexGrain::All, 0, 0, 0};
  for (const IndexRange& range : chunkRanges) {
    plan.chunkTotal += range.end - range.begin;
    plan.chunkLargest = std::max(plan.chunkLargest, range.end - range.begin);
  }
  batchRanges_.resize(batchCount);
  std::size_t batchTotal = 0;
  for (std::size_t b = 0; b < batchCount; ++b) {
    IndexRange range = chunkRanges[b * batchChunks];
    for (std::size_t c = b * batchChunks + 1; c < std::min(chunkCount, (b + 1) * batchChunks); ++c) {
      range.begin = std::min(range.begin, chunkRanges[c].begin);
      range.end = std::max(range.end, chunkRanges[c].end);
    }
    batchRanges_[b] = range;
    batchTotal += range.end - range.begin;
    plan.batchLargest = std::max(plan.batchLargest, range.end - range.begin);
  }
  const std::size_t tolerated = vertexCount + vertexCount / 4;
  plan.grain = plan.chunkTotal <= tolerated ? VertexGrain::Chunk
               : batchTotal <= tolerated    ? VertexGrain::Batch
                                            : VertexGrain::All;
  return plan;
}

void Renderer::trianglesReachingSetup(const ChunkVertices& v, std::span<const std::uint32_t> indices, std::size_t t0,
                                      std::size_t t1, const Viewport& viewport, CullMode cull,
                                      std::vector<std::uint32_t>& out) {
  out.clear();
  for (std::size_t t = t0; t < t1; ++t) {
    const std::size_t i0 = indices[3 * t] - v.base, i1 = indices[3 * t + 1] - v.base, i2 = indices[3 * t + 2] - v.base;
    // setupChunkTriangles: trivially accepted triangles that fail these
    // tests are skipped before their corners are read; all others are
    // clipped, which reads the corners.
    if ((v.inside[i0] & v.inside[i1] & v.inside[i2]) &&
        !snappedTriangleKept(v.snapped[i0], v.snapped[i1], v.snapped[i2], viewport, cull)) {
      continue;
    }
    out.push_back(std::uint32_t(t));
  }
}

void Renderer::addSetupSectionMs(double sectionMs) {
  double vertexSum = 0, fillSum = 0, setupSum = 0;
  for (std::size_t w = 0; w < vertexTaskMs_.size(); ++w) {
    vertexSum += vertexTaskMs_[w];
    fillSum += fillTaskMs_[w];
    setupSum += setupTaskMs_[w];
  }
  const double total = vertexSum + fillSum + setupSum;
  if (!(total > 0)) {
    stats_.msSetup += sectionMs;
    return;
  }
  stats_.msVertex += sectionMs * (vertexSum / total);
  stats_.msApplication += sectionMs * (fillSum / total);
  stats_.msSetup += sectionMs * (setupSum / total);
}

}  // namespace tessera::raster
