// pipeline.h — orchestration of one draw: vertex shading -> primitive
// assembly, culling, clipping and triangle setup -> binning into screen tiles
// -> per-tile rasterization, depth test and fragment shading.
//
// Memory: the draw runs in batches of chunks (RenderOptions::chunksPerBatch),
// each shaded, set up, binned and rasterized before the next, so the front
// end's memory is bounded by a batch, not by the mesh.
// Determinism: the front end splits the triangle list into fixed-size chunks
// whose results are concatenated in chunk order; each tile is rasterized by
// exactly one task, walking chunks and their triangles in submission order;
// every pixel's value is a function of exact integer edge values only. So the
// framebuffer is bit-identical for any thread count, tile size and batch size.
// Ownership: the pipeline never keeps the vertices, indices or shaders passed
// to draw() beyond the call.
// Does not: blend, stencil, or draw lines and points.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstring>
#include <limits>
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
// 32 chunks: 131,072 triangles per batch, at most ~26 MB of setup records,
// varyings and bins (README, "Memory"); chosen by measurement (README).
inline constexpr int kDefaultChunksPerBatch = 32;
inline constexpr int kMaxChunksPerBatch = 1 << 20;

struct RenderOptions {
  int threads = 0;                   // 0 = all hardware threads
  int tileSize = kDefaultTileSize;   // a multiple of kLanes, 8..1024
  std::optional<Isa> isa = std::nullopt;  // back-end target; unset = defaultIsa() (TESSERA_ISA or the best)
  // Chunks of kTrianglesPerChunk triangles per front-end batch, 1..kMaxChunksPerBatch:
  // a draw shades the vertices of, sets up, bins and rasterizes one batch
  // before the next, so its memory does not grow with the mesh. Any value
  // gives the same bytes (drawValidated); smaller batches hold less memory
  // and synchronize the threads more often.
  int chunksPerBatch = kDefaultChunksPerBatch;
  // Leaves out a draw's tiles whose triangles all lie behind the tile's depth
  // bound (Framebuffer::tileDepthBounds); false draws every tile (the test
  // that both give the same bytes).
  bool tileDepthBounds = true;
  // A clear (deferred, or Renderer::clear) rewrites only the pixels that
  // may differ from its values (Framebuffer::dirtyBoxesForClear): tiles the
  // last frame left clear are not written again. false writes every pixel (the test that
  // both give the same bytes).
  bool clearOnlyDirtyBoxes = true;
};

// Counters and per-stage wall times, accumulated over draws until reset.
struct FrameStats {
  std::uint64_t trianglesIn = 0;          // triangles submitted
  std::uint64_t verticesShaded = 0;       // vertex-shader runs: each chunk's vertex range (a vertex in two
                                          // chunks' ranges runs twice), or every vertex once
  std::uint64_t trianglesRasterized = 0;  // after culling, clipping (a clipped triangle may become several) and snapping
  std::uint64_t fragmentsShaded = 0;      // fragment-shader lanes run on real pixels: the visible pixels
                                          // (deferred order), or every depth-passing fragment (immediate)
  std::uint64_t tilesBehind = 0;          // tiles a draw (batch) left out, its triangles there all behind
                                          // the tile's depth bound (Framebuffer::tileDepthBounds)
  std::uint64_t tilesClean = 0;           // tiles a clear left unwritten: they held its values
                                          // already (Framebuffer::dirtyBoxesForClear)
  double msVertex = 0;                    // vertex stage
  double msSetup = 0;                     // assembly + clip + setup + binning
  double msRaster = 0;                    // rasterization + depth + shading
  double msClear = 0;                     // Renderer::clear and applyPendingClear (a deferred
                                          // clear that a draw applies is in msRaster)
  double msApplication = 0;               // application-side work timed by the caller through addApplicationMs
                                          // (the flat paths' per-face lighting, vertex-array preparation)
};

// Whether a triangle may skip the clipper: every corner finite, with w > 0,
// between the near and far planes and inside the x/y guard band (clip.h's
// planes, evaluated with the same float expressions). For such a triangle
// clipToPolygon returns the three corners unchanged, so setting it up
// directly gives the same bits; this only saves the call and the copies.
struct TrivialAccept {
  float gx, gy;  // guard-band factors, as clip.cpp computes them
  float nearW;    // the near plane is nearW * w + z >= 0: 1 for z >= -w, 0 for z >= 0 (ClipDepthRange)
  explicit TrivialAccept(const Viewport& viewport)
      : gx(2.0f * float(kGuardBandPixels) / float(viewport.width)),
        gy(2.0f * float(kGuardBandPixels) / float(viewport.height)),
        nearW(viewport.depthRange == ClipDepthRange::ZeroToOne ? 0.0f : 1.0f) {}
  bool inside(const float* v) const {
    const float x = v[0], y = v[1], z = v[2], w = v[3];
    // Non-finite values fail: NaN compares false, and an infinite w or
    // coordinate makes some difference infinite of the wrong sign or NaN;
    // the explicit w < inf check covers the rest (finite x, y, z, w = +inf).
    // nearW * w + z is exactly clip.cpp's w + z (nearW = 1) or z (nearW = 0, w finite).
    return w > 0.0f && w < std::numeric_limits<float>::infinity() && nearW * w + z >= 0.0f && w - z >= 0.0f &&
           gx * w - x >= 0.0f && gx * w + x >= 0.0f && gy * w - y >= 0.0f && gy * w + y >= 0.0f;
  }
  bool operator()(const float* const corners[3]) const {
    return inside(corners[0]) && inside(corners[1]) && inside(corners[2]);
  }
};

// A box holding every pixel of the tile that the job's triangles may write:
// the union of their pixel bounding boxes (SetupTriangle::minX..maxY, which
// hold every covered pixel centre) inside the tile. Past 64 triangles the
// whole tile, so that a tile of a dense mesh costs a bounded walk (such a
// tile is mostly covered anyway).
inline PixelBox boxWrittenInTile(const TileJob& job) {
  const PixelBox& tile = job.rect;
  constexpr int kMaxTriangles = 64;
  PixelBox box = kEmptyBox;
  int visited = 0;
  for (const SetupChunk& chunk : job.chunks) {
    for (const std::uint32_t triangle : chunk.bin(job.tile)) {
      if (++visited > kMaxTriangles) return tile;
      const SetupTriangle& t = chunk.triangles[triangle];
      box = unite(box, intersect(PixelBox{t.minX, t.minY, t.maxX + 1, t.maxY + 1}, tile));
    }
  }
  return box;
}

class Renderer {
 public:
  // Throws std::invalid_argument for a bad thread count or tile size, or
  // an instruction set this CPU lacks (or a bad TESSERA_ISA when unset).
  explicit Renderer(RenderOptions options = {});

  int threads() const { return arena_.threads(); }
  int tileSize() const { return tileSize_; }
  int chunksPerBatch() const { return chunksPerBatch_; }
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

  // Draws with indices checked once by ValidatedIndices (drawn meshes that
  // are prepared once, shading/prepared_mesh.h): only vertices.size() is
  // checked against the validated vertex count.
  template <VertexShader VS, FragmentShader FS>
    requires ShaderPair<VS, FS>
  void draw(Framebuffer& fb, const RasterState& state, std::span<const typename VS::Vertex> vertices,
            const ValidatedIndices& indices, const VS& vs, const FS& fs, std::uint32_t firstPrimitiveId = 0);

  // Draws triangles whose varyings are given per corner instead of per
  // vertex: corner k (0..2, in index order) of triangle t has FS's n =
  // kVaryingFloats varyings at cornerVaryings[(3t + k) n, (3t + k + 1) n).
  // The vertex shader computes positions only (its Varyings hold no
  // floats), once per shared vertex. The lecture's flat path draws this
  // way: the mesh's positions, and a colour per corner of each face lit in
  // the application. A triangle's pixels are those of draw() given the same
  // values as per-vertex varyings of unshared vertices. Throws
  // std::invalid_argument unless cornerVaryings.size() == indices.size() * n.
  template <VertexShader VS, FragmentShader FS>
    requires(kVaryingFloats<typename VS::template Varyings<float>> == 0)
  void drawWithCornerVaryings(Framebuffer& fb, const RasterState& state, std::span<const typename VS::Vertex> vertices,
                              const ValidatedIndices& indices, std::span<const float> cornerVaryings, const VS& vs,
                              const FS& fs, std::uint32_t firstPrimitiveId = 0);

  // Colour, depth and primitive IDs to their clear values in one streaming
  // pass over the rows, on the renderer's threads (timed as msClear).
  void clear(Framebuffer& fb, const glm::vec4& background, float depth = 1.0f);

  // The same clear, deferred (Framebuffer::setPendingClear): the next draw
  // into `fb` clears each tile just before rasterizing it, so every pixel is
  // written once while its tile is in cache, instead of being streamed out
  // by a clear pass and read back by the draw. The bytes are those of
  // clear() followed by the draw. Call applyPendingClear(fb) before reading
  // `fb` when no draw may have followed (it does nothing otherwise).
  void clearAtNextDraw(Framebuffer& fb, const glm::vec4& background, float depth = 1.0f);
  void applyPendingClear(Framebuffer& fb);

  // The renderer's threads for application-side work (the flat paths'
  // per-face lighting): body(begin, end) on disjoint sub-ranges.
  template <class Body>
  void parallelFor(std::size_t count, std::size_t grain, Body&& body) {
    arena_.parallelFor(count, grain, std::forward<Body>(body));
  }
  void addApplicationMs(double ms) { stats_.msApplication += ms; }

  const FrameStats& stats() const { return stats_; }
  void resetStats() { stats_ = {}; }

 private:
  TaskArena arena_;
  int tileSize_;
  int chunksPerBatch_;
  bool tileDepthBounds_;
  bool clearOnlyDirtyBoxes_;
  Isa isa_;
  FrameStats stats_;
  // chunkRanges: the vertices each chunk of kTrianglesPerChunk triangles
  // indexes (validateTriangleIndices). cornerVaryings: null for per-vertex
  // varyings (VS's, the same as FS's), else drawWithCornerVaryings' array
  // (VS has none).
  template <VertexShader VS, FragmentShader FS>
  void drawValidated(Framebuffer& fb, const RasterState& state, std::span<const typename VS::Vertex> vertices,
                     std::span<const std::uint32_t> indices, std::span<const IndexRange> chunkRanges, const VS& vs,
                     const FS& fs, std::uint32_t firstPrimitiveId, const float* cornerVaryings = nullptr);
  // The vertex stage's output for a range of vertices: vertex i at index
  // i - first of each array.
  struct alignas(64) VertexStageBuffers {  // one cache line per worker's (TileScratch, rasterize.h)
    std::vector<float> outputs;  // [x, y, z, w, varyings...] per vertex
    std::vector<SnappedVertex> snapped;  // valid where inside
    std::vector<std::uint8_t> inside;    // TrivialAccept::inside
    void resize(std::size_t vertices, std::size_t stride) {
      outputs.resize(vertices * stride);
      snapped.resize(vertices);
      inside.resize(vertices);
    }
  };
  // The vertex stage of vertices [first, last) on the calling thread, vertex
  // i at index i - first of the three arrays; then each vertex inside the
  // guard band is snapped.
  template <VertexShader VS>
  static void shadeVertexRangeAt(std::span<const typename VS::Vertex> vertices, std::size_t first, std::size_t last,
                                 const VS& vs, const Viewport& viewport, float* outputs, SnappedVertex* snapped,
                                 std::uint8_t* inside);
  // Rasterizes binned chunks into every tile, applying a pending clear;
  // laps `timer` into msClear and msRaster.
  template <FragmentShader FS>
  void rasterizeChunks(Framebuffer& fb, const RasterState& state, const FS& fs, const TileGrid& grid,
                       std::span<const SetupChunk> chunks, bool firstBatch, StageTimer& timer);

  // Reused across draws and frames: no allocation per frame once warm
  // (vectors only grow; clear() keeps their capacity). Per-thread scratch is
  // indexed by TaskArena::parallelForWorkers' worker index.
  std::vector<IndexRange> chunkRanges_;  // draw()'s, from its validation
  std::vector<IndexRange> batchRanges_;             // per batch: the vertices it indexes
  VertexStageBuffers sharedVertices_;              // a batch's or every vertex, when chunks do not shade their own
  std::vector<VertexStageBuffers> chunkVertices_;  // per worker: the chunk it is setting up
  std::vector<double> vertexTaskMs_, setupTaskMs_;  // per worker, summed over a section's tasks
  std::vector<SetupChunk> chunks_;  // one batch's
  std::vector<ClipScratch> clipScratch_;      // per worker
  std::vector<TileScratch> tileScratch_;      // per worker
  std::vector<std::uint64_t> fragmentsPerTile_;
  std::vector<std::uint8_t> tileEmpty_;  // per tile: no triangle of the batch is binned to it
  std::vector<std::uint32_t> busyTiles_;  // the others, in increasing order
  std::vector<std::uint64_t> tilesBehindPerWorker_;  // FrameStats::tilesBehind of one batch, per worker
  std::vector<std::uint64_t> tilesCleanPerWorker_;   // FrameStats::tilesClean of one batch's busy tiles, per worker
};

// ---------------------------------------------------------------------------
// Implementation of the draw template.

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
  requires(kVaryingFloats<typename VS::template Varyings<float>> == 0)
void Renderer::drawWithCornerVaryings(Framebuffer& fb, const RasterState& state,
                                      std::span<const typename VS::Vertex> vertices, const ValidatedIndices& indices,
                                      std::span<const float> cornerVaryings, const VS& vs, const FS& fs,
                                      std::uint32_t firstPrimitiveId) {
  constexpr std::size_t kVaryings = std::size_t(kVaryingFloats<typename FS::template Varyings<float>>);
  indices.checkVertexCount(vertices.size());
  if (cornerVaryings.size() != indices.indices().size() * kVaryings) {
    throw std::invalid_argument(std::to_string(cornerVaryings.size()) + " corner varyings for " +
                                std::to_string(indices.indices().size()) + " corners of " + std::to_string(kVaryings) +
                                " floats each");
  }
  drawValidated(fb, state, vertices, indices.indices(), indices.chunkRanges(), vs, fs, firstPrimitiveId,
                cornerVaryings.data());
}

template <VertexShader VS, FragmentShader FS>
void Renderer::drawValidated(Framebuffer& fb, const RasterState& state, std::span<const typename VS::Vertex> vertices,
                             std::span<const std::uint32_t> indices, std::span<const IndexRange> chunkRanges,
                             const VS& vs, const FS& fs, std::uint32_t firstPrimitiveId, const float* cornerVaryings) {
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
  // submission order (the deferred order shades that fragment, rasterize.h).
  const std::size_t chunkCount = chunkRanges.size();  // ceil(triangleCount / kTrianglesPerChunk)
  const std::size_t batchChunks = std::size_t(chunksPerBatch_);
  const std::size_t batchCount = (chunkCount + batchChunks - 1) / batchChunks;
  // 1. Vertex stage, where the index order allows, over the vertices each
  // chunk (or else each batch) indexes, so a draw holds those of one chunk
  // per worker (or of one batch), not the mesh's. A vertex in two ranges is
  // shaded twice, to the same values (shading and snapping depend on the
  // vertex alone). The finest grain whose ranges do not shade the vertices
  // more than 1.25 times over in all is taken:
  // - per chunk: each chunk's task shades its range just before setting up
  //   its triangles, so the outputs are read by the core that wrote them
  //   (written by one core and read by another they cost a 69k-triangle
  //   mesh's setup 1.6x its one-thread time at 2 threads);
  // - per batch, on all threads, before the batch's setup: a grid mesh whose
  //   rows are about a chunk long (a sphere's rings) has chunks overlapping
  //   by half, its batches by a thirty-second;
  // - else (an index order without locality) every vertex once, before the
  //   first batch.
  std::size_t chunkTotal = 0, chunkLargest = 0;
  for (const IndexRange& range : chunkRanges) {
    chunkTotal += range.end - range.begin;
    chunkLargest = std::max(chunkLargest, range.end - range.begin);
  }
  batchRanges_.resize(batchCount);
  std::size_t batchTotal = 0, batchLargest = 0;
  for (std::size_t b = 0; b < batchCount; ++b) {
    IndexRange range = chunkRanges[b * batchChunks];
    for (std::size_t c = b * batchChunks + 1; c < std::min(chunkCount, (b + 1) * batchChunks); ++c) {
      range.begin = std::min(range.begin, chunkRanges[c].begin);
      range.end = std::max(range.end, chunkRanges[c].end);
    }
    batchRanges_[b] = range;
    batchTotal += range.end - range.begin;
    batchLargest = std::max(batchLargest, range.end - range.begin);
  }
  const std::size_t tolerated = vertices.size() + vertices.size() / 4;
  enum class VertexGrain { Chunk, Batch, All };
  const VertexGrain grain = chunkTotal <= tolerated   ? VertexGrain::Chunk
                            : batchTotal <= tolerated ? VertexGrain::Batch
                                                      : VertexGrain::All;
  StageTimer timer;
  constexpr std::size_t kStride = 4 + std::size_t(kVertexVaryings);
  const Viewport viewport{fb.width(), fb.height(), state.clipDepth};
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
  if (grain == VertexGrain::Chunk) {
    if (chunkVertices_.size() != workers) chunkVertices_.resize(workers);
    for (VertexStageBuffers& buffers : chunkVertices_) buffers.resize(chunkLargest, kStride);
    stats_.verticesShaded += chunkTotal;
  } else if (grain == VertexGrain::Batch) {
    sharedVertices_.resize(batchLargest, kStride);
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
    if (grain == VertexGrain::Batch) shadeShared(batchRanges_[b].begin, batchRanges_[b].end);
    const std::size_t sharedBase = grain == VertexGrain::Batch ? batchRanges_[b].begin : 0;

    // 2. Assembly, clipping, setup and binning, per chunk of triangles (with
    // the chunk's vertex stage first when it has its own). The section's
    // wall time is split between msVertex and msSetup in the ratio of the
    // two parts' summed task times.
    vertexTaskMs_.assign(workers, 0.0);
    setupTaskMs_.assign(workers, 0.0);
    arena_.parallelForWorkers(batchChunkCount, 1, [&](std::size_t worker, std::size_t begin, std::size_t end) {
      ClipScratch& scratch = clipScratch_[worker];
      double rangeVertexMs = 0, rangeSetupMs = 0;  // added to the per-worker sums once, at the end
      for (std::size_t c = begin; c < end; ++c) {
        SetupChunk& chunk = chunks_[c];
        chunk.reset(kVaryings);
        StageTimer taskTimer;
        const float* outputs = sharedVertices_.outputs.data();
        const SnappedVertex* snapped = sharedVertices_.snapped.data();
        const std::uint8_t* inside = sharedVertices_.inside.data();
        std::size_t base = sharedBase;  // vertex i is at i - base
        if (grain == VertexGrain::Chunk) {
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
        for (std::size_t t = t0; t < t1; ++t) {
          const std::size_t i0 = indices[3 * t] - base, i1 = indices[3 * t + 1] - base, i2 = indices[3 * t + 2] - base;
          const float* const corners[3] = {outputs + i0 * kStride, outputs + i1 * kStride, outputs + i2 * kStride};
          const std::uint32_t primitiveId = firstPrimitiveId + std::uint32_t(t);
          const float* const cornerOwn = cornerVaryings ? cornerVaryings + 3 * t * std::size_t(kVaryings) : nullptr;
          if (inside[i0] & inside[i1] & inside[i2]) {
            // Trivially accepted: the clipper would return the corners
            // unchanged. Setup's own rejection first, on the snapped corners
            // in place: most triangles of a dense mesh are back faces or fall
            // between pixel centres, and need no corner records.
            if (!snappedTriangleKept(snapped[i0], snapped[i1], snapped[i2], viewport, state.cull)) continue;
            const SnappedVertex corner[3] = {snapped[i0], snapped[i1], snapped[i2]};
            const float* const varyings[3] = {
                cornerOwn ? cornerOwn : corners[0] + 4, cornerOwn ? cornerOwn + kVaryings : corners[1] + 4,
                cornerOwn ? cornerOwn + 2 * kVaryings : corners[2] + 4};
            setupSnappedTriangle(corner, varyings, kVaryings, viewport, state.cull, primitiveId, chunk);
            continue;
          }
          auto setup = [&](const float* a, const float* b, const float* d) {
            setupTriangle(a, b, d, kVaryings, viewport, state.cull, primitiveId, chunk);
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
        }
        binChunk(grid, chunk);
        rangeSetupMs += taskTimer.lapMs();
      }
      vertexTaskMs_[worker] += rangeVertexMs;
      setupTaskMs_[worker] += rangeSetupMs;
    });
    for (std::size_t c = 0; c < batchChunkCount; ++c) stats_.trianglesRasterized += chunks_[c].triangles.size();
    const double sectionMs = timer.lapMs();
    double vertexSum = 0, setupSum = 0;
    for (std::size_t w = 0; w < workers; ++w) {
      vertexSum += vertexTaskMs_[w];
      setupSum += setupTaskMs_[w];
    }
    const double vertexShare = vertexSum + setupSum > 0 ? vertexSum / (vertexSum + setupSum) : 0.0;
    stats_.msVertex += sectionMs * vertexShare;
    stats_.msSetup += sectionMs * (1.0 - vertexShare);

    // 3. Rasterization and shading of the batch.
    rasterizeChunks(fb, state, fs, grid, std::span<const SetupChunk>(chunks_.data(), batchChunkCount), b == 0,
                    timer);
  }
}

template <VertexShader VS>
void Renderer::shadeVertexRangeAt(std::span<const typename VS::Vertex> vertices, std::size_t first,
                                  std::size_t last, const VS& vs, const Viewport& viewport, float* outputs,
                                  SnappedVertex* snapped, std::uint8_t* inside) {
  using Varyings = typename VS::template Varyings<float>;
  constexpr int kVertexVaryings = kVaryingFloats<Varyings>;
  constexpr std::size_t kStride = 4 + std::size_t(kVertexVaryings);
  // Into packed floats [x, y, z, w, varyings...] per vertex; then each vertex
  // inside the guard band (TrivialAccept) is snapped once (snapVertex depends
  // on the vertex alone, so this equals snapping it in every triangle that
  // uses it).
  const std::size_t count = last - first;
  if constexpr (BatchVertexShader<VS>) {
    vs.shadeVertices(vertices.subspan(first, count), outputs);
  } else {
    for (std::size_t i = 0; i < count; ++i) {
      const ShadedVertex<Varyings> v = vs.shadeVertex(vertices[first + i]);
      float* out = outputs + i * kStride;
      out[0] = v.posClip.x;
      out[1] = v.posClip.y;
      out[2] = v.posClip.z;
      out[3] = v.posClip.w;
      if constexpr (kVertexVaryings > 0) {
        std::memcpy(out + 4, &v.varyings, sizeof(float) * std::size_t(kVertexVaryings));
      }
    }
  }
  const TrivialAccept triviallyInside(viewport);
  for (std::size_t i = 0; i < count; ++i) {
    const float* out = outputs + i * kStride;
    inside[i] = triviallyInside.inside(out);
    if (inside[i]) snapped[i] = snapVertex(out, viewport);
  }
}

template <FragmentShader FS>
void Renderer::rasterizeChunks(Framebuffer& fb, const RasterState& state, const FS& fs, const TileGrid& grid,
                               std::span<const SetupChunk> chunks, bool firstBatch, StageTimer& timer) {
  const std::size_t workers = std::size_t(arena_.threads());
  fragmentsPerTile_.assign(grid.tileCount(), 0);  // within capacity once warm
  std::uint64_t* const fragmentsPerTile = fragmentsPerTile_.data();
  if (tileScratch_.size() != workers) tileScratch_.resize(workers);
  // A deferred clear (applied by the first batch of the draw after it): the
  // tiles no triangle touches first, in one pass over tile rows that clears
  // each run of consecutive empty tiles as one rectangle (long contiguous row
  // segments, whole rows where a tile row is empty), timed as msClear; every
  // other tile is cleared by its own task just before it is drawn.
  const std::optional<ClearValues> pendingClear = fb.pendingClear();
  tileEmpty_.assign(grid.tileCount(), 1);
  std::uint8_t* const tileEmpty = tileEmpty_.data();
  busyTiles_.clear();
  for (std::size_t tile = 0; tile < grid.tileCount(); ++tile) {
    for (const SetupChunk& c : chunks) {
      if (!c.bin(tile).empty()) {
        tileEmpty[tile] = 0;
        busyTiles_.push_back(std::uint32_t(tile));
        break;
      }
    }
  }
  // Tile depth bounds (Framebuffer::tileDepthBounds): a tile whose binned
  // chunks all lie behind its bound for sure is left out of this draw (its
  // fragments would all fail a Less or LEqual test), without reading its
  // depths: a layer under others drawn before it.
  std::span<float> depthBounds = fb.tileDepthBounds(grid.tileSize(), grid.tileCount());
  if (pendingClear) std::fill(depthBounds.begin(), depthBounds.end(), depthBoundOfUniform(pendingClear->depth));
  const bool rejectsBehind = tileDepthBounds_ && state.depth.test &&
                             (state.depth.func == DepthFunc::Less || state.depth.func == DepthFunc::LEqual);
  const bool writesDepth = state.depth.test && state.depth.write;
  // Dirty boxes (Framebuffer::dirtyBoxesForClear): a deferred clear writes
  // only each tile's box, then empties it; every tile this draw works on
  // widens its box by what it may write. Empty span: not tracked (every
  // clear writes whole tiles).
  std::span<PixelBox> dirty;
  if (!clearOnlyDirtyBoxes_) {
    fb.forgetDirtyBoxes();
  } else if (pendingClear) {
    dirty = fb.dirtyBoxesForClear(grid.tileSize(), grid.tileCount(), *pendingClear);
  } else {
    dirty = fb.dirtyBoxesForDraw(grid.tileSize(), grid.tileCount());
  }
  // The part of tile `tile` that a clear must write.
  auto boxToClear = [&](std::size_t tile) {
    const TileRect whole = grid.tileRect(tile);
    return dirty.empty() ? whole : intersect(dirty[tile], whole);
  };
  if (pendingClear) {
    std::atomic<std::uint64_t> tilesClean{0};
    arena_.parallelFor(std::size_t(grid.tilesY()), 1, [&](std::size_t begin, std::size_t end) {
      const std::size_t tilesX = std::size_t(grid.tilesX());
      std::uint64_t clean = 0;
      auto dirtyWhole = [&](std::size_t tile) { return boxToClear(tile) == grid.tileRect(tile); };
      for (std::size_t ty = begin; ty < end; ++ty) {
        const std::size_t row = ty * tilesX;  // the tile row's first tile
        for (std::size_t tx = 0; tx < tilesX;) {
          const std::size_t tile = row + tx;
          if (!tileEmpty[tile]) {
            ++tx;
            continue;
          }
          // Consecutive empty tiles dirty whole (every tile of a first
          // frame) are cleared as one rectangle: long contiguous row
          // segments, whole rows where a tile row is empty.
          std::size_t last = tx;
          if (dirtyWhole(tile)) {
            while (last + 1 < tilesX && tileEmpty[row + last + 1] && dirtyWhole(row + last + 1)) ++last;
            const TileRect first = grid.tileRect(tile), final = grid.tileRect(row + last);
            fb.clearRectStreaming(first.x0, first.y0, final.x1, final.y1, *pendingClear);
          } else if (const PixelBox box = boxToClear(tile); !box.empty()) {
            fb.clearRectStreaming(box.x0, box.y0, box.x1, box.y1, *pendingClear);
          } else {
            ++clean;
          }
          if (!dirty.empty()) {
            std::fill(dirty.begin() + std::ptrdiff_t(tile), dirty.begin() + std::ptrdiff_t(row + last + 1), kEmptyBox);
          }
          tx = last + 1;
        }
      }
      tilesClean += clean;
    });
    stats_.tilesClean += tilesClean.load();
    stats_.msClear += timer.lapMs();
  }
  // One task per tile that some triangle of the chunks touches: the only
  // ones with work (a batch of a large mesh touches a band of the screen;
  // tasks over every tile would leave the work of the band to whichever
  // thread's share of the range it fell in).
  const CoverDeferredFn cover = coverDeferredKernel(isa_);
  const ShadeDeferredFn shade = shadeDeferredKernel<FS>(isa_);
  const std::uint32_t* const busy = busyTiles_.data();
  tilesBehindPerWorker_.assign(workers, 0);
  tilesCleanPerWorker_.assign(workers, 0);
  arena_.parallelForWorkers(busyTiles_.size(), 1, [&](std::size_t worker, std::size_t begin, std::size_t end) {
    TileScratch& scratch = tileScratch_[worker];
    std::uint64_t tilesBehind = 0, tilesClean = 0;
    for (std::size_t b = begin; b < end; ++b) {
      const std::size_t tile = busy[b];
      TileJob job{grid.tileRect(tile), tile, chunks, state.depth, fb.hasPrimitiveIds()};
      if (pendingClear) {
        // A tile the draw writes whole is not cleared first (rasterize.h
        // tileWrittenWhole): its planes are written once instead of twice.
        if constexpr (!kShadesEveryFragment<FS>) job.depthPassesEverywhere = tileWrittenWhole(job, *pendingClear);
        if (!job.depthPassesEverywhere) {
          if (const PixelBox box = boxToClear(tile); !box.empty()) {
            fb.clearRect(box.x0, box.y0, box.x1, box.y1, *pendingClear);
          } else {
            ++tilesClean;
          }
        }
        if (!dirty.empty()) dirty[tile] = kEmptyBox;
      }
      if (rejectsBehind) {
        float& bound = depthBounds[tile];
        // Unknown after an earlier draw wrote the tile: one pass over its
        // depths, which the kernels would read anyway, and known for the
        // draws after this one as long as none writes the tile. Not in a
        // draw's later batches: a mesh's next band of triangles is rarely
        // behind the last one (the 4.2M-triangle sphere's 32 batches would
        // read their tiles' depths for nothing).
        if (bound != bound && firstBatch) bound = storedDepthMax(fb, job.rect);
        job.storedDepthBound = bound;
        if (chunksBehindInTile(job, bound)) {
          fragmentsPerTile[tile] = 0;
          ++tilesBehind;
          continue;
        }
      }
      if (writesDepth) {
        depthBounds[tile] = std::numeric_limits<float>::quiet_NaN();  // written: unknown, unless the kernel knows
        job.depthBoundOut = &depthBounds[tile];
      }
      if (!dirty.empty()) dirty[tile] = unite(dirty[tile], boxWrittenInTile(job));
      if constexpr (kShadesEveryFragment<FS>) {
        fragmentsPerTile[tile] = rasterizeImmediateBody<FS>(job, fs, fb);
      } else {
        cover(job, fb, scratch);
        fragmentsPerTile[tile] = shade(job, scratch, &fs, fb);
      }
    }
    tilesBehindPerWorker_[worker] += tilesBehind;
    tilesCleanPerWorker_[worker] += tilesClean;
  });
  for (std::uint64_t n : tilesBehindPerWorker_) stats_.tilesBehind += n;
  for (std::uint64_t n : tilesCleanPerWorker_) stats_.tilesClean += n;
  fb.dropPendingClear();
  for (std::size_t tile = 0; tile < grid.tileCount(); ++tile) stats_.fragmentsShaded += fragmentsPerTile[tile];
  stats_.msRaster += timer.lapMs();
}

}  // namespace tessera::raster
