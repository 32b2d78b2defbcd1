// renderer.h — the public API of the pipeline: a Renderer draws triangles
// through pluggable vertex and fragment shaders (shader_api.h) into a
// Framebuffer. One draw: vertex shading (vertex_stage.h) -> primitive
// assembly, culling, clipping and triangle setup, in batches of chunks
// (front_end.h) -> binning into screen tiles (bin.h) -> per-tile
// rasterization, depth test and fragment shading (tile_pass.h and the back
// end it calls, tile_job.h); clears in clear.cpp.
//
// Memory: the draw runs in batches of chunks (RenderOptions::chunksPerBatch),
// each shaded, set up, binned and rasterized before the next, so the front
// end's memory is bounded by a batch, not by the mesh.
// Determinism: the front end splits the triangle list into fixed-size chunks
// whose results are concatenated in chunk order; each tile is rasterized by
// exactly one task, walking chunks and their triangles in submission order;
// every pixel's value is a function of exact integer edge values only. So the
// framebuffer is bit-identical for any thread count, tile size and batch size
// (at each RenderOptions::subpixelBits: the snap depends on the vertex alone).
// Ownership: the pipeline never keeps the vertices, indices or shaders passed
// to draw() beyond the call.
// Does not: blend, stencil, or draw lines and points.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <utility>
#include <vector>

#include <glm/vec4.hpp>

#include "raster/bin.h"
#include "raster/clip.h"
#include "raster/framebuffer.h"
#include "raster/index_validation.h"
#include "raster/isa.h"
#include "raster/parallel.h"
#include "raster/pixel_box.h"
#include "raster/raster_state.h"
#include "raster/setup.h"
#include "raster/shader_api.h"
#include "raster/stage_timer.h"

namespace tessera::raster {

struct TileScratch;  // tile_job.h: complete in the draw (tile_pass.h) and renderer.cpp only

// Default tile edge in pixels; chosen by measurement (docs/performance.md).
inline constexpr int kDefaultTileSize = 64;
// 32 chunks: 131,072 triangles per batch, at most ~26 MB of setup records,
// varyings and bins (docs/performance.md, "Memory"); chosen by measurement.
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
  // The vertex grid, kMinSubpixelBits..kSubpixelBits (4..8) fractional bits
  // of window x and y (setup.h, snapVertex): the GPU being emulated, whose
  // subPixelPrecisionBits (Vulkan) or SUBPIXEL_BITS (GL) it is. Unlike the
  // options above, it changes the bytes (at edges), so it is the device's
  // property, fixed for the renderer's life as the device's limit is, not a
  // per-draw RasterState. The default, 8, is Tessera's own grid.
  int subpixelBits = kSubpixelBits;
};

// Counters and per-stage wall times, accumulated over draws until reset.
struct FrameStats {
  std::uint64_t trianglesIn = 0;          // triangles submitted
  std::uint64_t verticesShaded = 0;       // vertex-shader runs: each chunk's vertex range (a vertex in two
                                          // chunks' ranges runs twice), or every vertex once
  std::uint64_t trianglesRasterized = 0;  // after culling, clipping (a clipped triangle may become several), snapping, and dropping small ones between pixel centres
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
  // Application-side work: timed by the caller (addApplicationMs), and the
  // per-triangle inputs a draw computes on demand (TriangleFill).
  double msApplication = 0;
                                          // (the flat paths' per-face lighting, vertex-array preparation)
};

class Renderer {
 public:
  // Throws std::invalid_argument for a bad thread count or tile size, or
  // an instruction set this CPU lacks (or a bad TESSERA_ISA when unset).
  explicit Renderer(RenderOptions options = {});
  ~Renderer();  // out of line: TileScratch is complete only in renderer.cpp
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  int threads() const { return arena_.threads(); }
  int tileSize() const { return tileSize_; }
  int chunksPerBatch() const { return chunksPerBatch_; }
  Isa isa() const { return isa_; }
  int subpixelBits() const { return subpixelBits_; }

  // The draws are templates on the shaders, defined in raster/draw.h:
  // include that header where a draw is called.
  //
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

  // Per-triangle inputs computed on demand (the flat paths' lighting in the
  // application): for each chunk of triangles, after its vertex stage and
  // before its setup, the draw calls fill(triangles) with the ascending
  // draw-relative indices of the chunk's triangles that setup reads (those
  // the snapped-corner tests of snappedTriangleKept keep, and those that
  // need clipping); every triangle that can write a fragment is among them.
  // The others (back faces, and triangles whose box holds no pixel centre:
  // three quarters of a closed dense mesh's) are never read, so what they
  // would need is never computed. fill runs on the renderer's threads,
  // concurrently for disjoint sets, and a triangle's inputs must not depend
  // on which set holds it; its time is reported as msApplication.
  using TriangleFill = std::function<void(std::span<const std::uint32_t> triangles)>;

  // draw() with per-triangle inputs on demand: fill writes the data of the
  // listed triangles that the fragment shader reads by primitive ID (the
  // flat-constant path's face colours), before they are set up and so
  // before any of their fragments is shaded.
  template <VertexShader VS, FragmentShader FS>
    requires ShaderPair<VS, FS>
  void draw(Framebuffer& fb, const RasterState& state, std::span<const typename VS::Vertex> vertices,
            const ValidatedIndices& indices, const TriangleFill& fill, const VS& vs, const FS& fs,
            std::uint32_t firstPrimitiveId = 0);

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

  // The corner varyings on demand: fill writes the listed triangles' corners
  // into cornerVaryings. The bytes are those of the eager draw above.
  template <VertexShader VS, FragmentShader FS>
    requires(kVaryingFloats<typename VS::template Varyings<float>> == 0)
  void drawWithCornerVaryings(Framebuffer& fb, const RasterState& state, std::span<const typename VS::Vertex> vertices,
                              const ValidatedIndices& indices, std::span<const float> cornerVaryings,
                              const TriangleFill& fill, const VS& vs, const FS& fs,
                              std::uint32_t firstPrimitiveId = 0);

  // Colour, depth and primitive IDs to their clear values, on the
  // renderer's threads (timed as msClear): where the framebuffer's dirty
  // boxes are known for these values only the pixels the frames since the
  // last such clear may have written (Framebuffer::dirtyBoxesForClear),
  // else every row in one streaming pass.
  void clear(Framebuffer& fb, const glm::vec4& background, float depth = 1.0f);

  // The same clear, deferred (Framebuffer::setPendingClear): the next draw
  // into `fb` clears each tile just before rasterizing it, so every pixel is
  // written once while its tile is in cache, instead of being streamed out
  // by a clear pass and read back by the draw. The bytes are those of
  // clear() followed by the draw. Call applyPendingClear(fb) before reading
  // `fb` when no draw may have followed (it does nothing otherwise).
  void clearAtNextDraw(Framebuffer& fb, const glm::vec4& background, float depth = 1.0f);
  void applyPendingClear(Framebuffer& fb);

  // The renderer's threads for application-side work (a mesh's window depth
  // interval for the draw order, shading/lit_draw.cpp windowDepthInterval):
  // body(begin, end) on disjoint sub-ranges.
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
  int subpixelBits_;
  Isa isa_;
  FrameStats stats_;
  // Both drawWithCornerVaryings: the array's size checked, fill null for the eager one.
  template <VertexShader VS, FragmentShader FS>
  void drawCornerVaryings(Framebuffer& fb, const RasterState& state, std::span<const typename VS::Vertex> vertices,
                          const ValidatedIndices& indices, std::span<const float> cornerVaryings,
                          const TriangleFill* fill, const VS& vs, const FS& fs, std::uint32_t firstPrimitiveId);
  // chunkRanges: the vertices each chunk of kTrianglesPerChunk triangles
  // indexes (validateTriangleIndices). cornerVaryings: null for per-vertex
  // varyings (VS's, the same as FS's), else drawWithCornerVaryings' array
  // (VS has none). fill: null, or the per-triangle inputs on demand.
  template <VertexShader VS, FragmentShader FS>
  void drawValidated(Framebuffer& fb, const RasterState& state, std::span<const typename VS::Vertex> vertices,
                     std::span<const std::uint32_t> indices, std::span<const IndexRange> chunkRanges, const VS& vs,
                     const FS& fs, std::uint32_t firstPrimitiveId, const float* cornerVaryings = nullptr,
                     const TriangleFill* fill = nullptr);
  // Where the vertex stage runs (front_end.cpp, planVertexStage): per
  // chunk, per batch, or every vertex once before the first batch.
  enum class VertexGrain { Chunk, Batch, All };
  struct VertexPlan {
    VertexGrain grain;
    std::size_t chunkTotal, chunkLargest;  // vertices the chunks index: summed, the most of one chunk
    std::size_t batchLargest;              // the most one batch indexes
  };
  // The grain of a draw whose chunks index `chunkRanges` of `vertexCount`
  // vertices; fills batchRanges_ (one range per batch of chunksPerBatch_).
  VertexPlan planVertexStage(std::span<const IndexRange> chunkRanges, std::size_t vertexCount);
  // A setup section's wall time, split between msVertex, msApplication (the
  // per-triangle inputs on demand, TriangleFill) and msSetup in the ratio of
  // the per-worker task times (vertexTaskMs_, fillTaskMs_, setupTaskMs_).
  void addSetupSectionMs(double sectionMs);
  // The vertex stage's outputs a chunk's triangles read: vertex i at index
  // i - base of each array.
  struct ChunkVertices {
    const float* outputs;
    const SnappedVertex* snapped;
    const std::uint8_t* inside;
    std::size_t base;
  };
  // The triangles of [t0, t1) that setupChunkTriangles reads the corner
  // varyings of, into `out` (cleared first): its tests, in its order.
  static void trianglesReachingSetup(const ChunkVertices& v, std::span<const std::uint32_t> indices, std::size_t t0,
                                     std::size_t t1, const Viewport& viewport, CullMode cull,
                                     std::vector<std::uint32_t>& out);
  // Assembly, clipping and setup of triangles [t0, t1) into `chunk`; of
  // those in `reaching` only, where it is set (trianglesReachingSetup's list).
  template <std::size_t kStride, int kVaryings>
  static void setupChunkTriangles(const ChunkVertices& v, std::span<const std::uint32_t> indices, std::size_t t0,
                                  std::size_t t1, const std::vector<std::uint32_t>* reaching,
                                  const float* cornerVaryings, const Viewport& viewport, CullMode cull,
                                  std::uint32_t firstPrimitiveId, ClipScratch& scratch, SetupChunk& chunk);
  // The vertex stage's output for a range of vertices: vertex i at index
  // i - first of each array.
  struct alignas(64) VertexStageBuffers {  // one cache line per worker's (TileScratch, tile_job.h)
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

  // Clears, row of tiles by row of tiles on the renderer's threads, the
  // part of each selected tile (selected[tile] != 0; every tile where
  // `selected` is null) that `dirty` marks (every pixel where `dirty` is
  // empty, i.e. not tracked), then empties those boxes; consecutive selected
  // tiles dirty whole are cleared as one rectangle (long contiguous row
  // segments, whole rows where a tile row is all selected). Returns the
  // number of selected tiles left unwritten (FrameStats::tilesClean).
  std::uint64_t clearTiles(Framebuffer& fb, const TileGrid& grid, const ClearValues& values, std::span<PixelBox> dirty,
                           const std::uint8_t* selected);

  // Reused across draws and frames: no allocation per frame once warm
  // (vectors only grow; clear() keeps their capacity). Per-thread scratch is
  // indexed by TaskArena::parallelForWorkers' worker index.
  std::vector<IndexRange> chunkRanges_;  // draw()'s, from its validation
  std::vector<IndexRange> batchRanges_;             // per batch: the vertices it indexes
  VertexStageBuffers sharedVertices_;              // a batch's or every vertex, when chunks do not shade their own
  std::vector<VertexStageBuffers> chunkVertices_;  // per worker: the chunk it is setting up
  std::vector<double> vertexTaskMs_, fillTaskMs_, setupTaskMs_;  // per worker, summed over a section's tasks
  std::vector<std::vector<std::uint32_t>> fillTriangles_;         // per worker: trianglesReachingSetup's list
  std::vector<SetupChunk> chunks_;  // one batch's
  std::vector<ClipScratch> clipScratch_;      // per worker
  std::vector<TileScratch> tileScratch_;      // per worker
  std::vector<std::uint64_t> fragmentsPerTile_;
  std::vector<std::uint8_t> tileEmpty_;  // per tile: no triangle of the batch is binned to it
  std::vector<std::uint32_t> busyTiles_;  // the others, in increasing order
  std::vector<std::uint64_t> tilesBehindPerWorker_;  // FrameStats::tilesBehind of one batch, per worker
  std::vector<std::uint64_t> tilesCleanPerWorker_;   // FrameStats::tilesClean of one batch's busy tiles, per worker
};

}  // namespace tessera::raster
