// front_end_bench.cpp — the front end alone: triangle setup (divide, snap,
// edges, cull, box) in ns per triangle, and binning of setup triangles into
// 64-pixel tiles at 1920x1080, for small, long thin and large triangles.
// Items are triangles. Setup and binning are baseline code, not dispatched
// per instruction set (raster::Isa selects the back end only), so they have
// no per-ISA variants; the whole draw per ISA is BM_Rasterize_* in
// raster_bench.cpp.
#include <cstdint>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "raster/bin.h"
#include "raster/clip.h"
#include "raster/setup.h"

namespace {

using namespace tessera;

constexpr int kWidth = 1920, kHeight = 1080;
constexpr std::size_t kTriangles = 4096;  // one pipeline chunk

enum class Shape { Small, LongThin, Large };

// Clip-space corners [x, y, z, w] (no varyings) of kTriangles triangles of the
// given shape at random places on screen, w = 1..2; both windings.
std::vector<float> randomTriangles(Shape shape) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f), depth(1.0f, 2.0f);
  // Small: right triangles of 8-pixel legs. Long thin: diagonal slivers
  // about 1000 x 500 pixels long and 3 pixels high, whose boxes span many
  // tiles their edges miss. Large: right triangles of legs 0.6 NDC.
  const float size = shape == Shape::Small ? 16.0f / kHeight : 0.6f;
  const float thin = 6.0f / kHeight;
  std::vector<float> v;
  for (std::size_t t = 0; t < kTriangles; ++t) {
    const float w = depth(rng), cx = unit(rng) * 0.3f, cy = unit(rng) * 0.3f;
    const float flip = unit(rng) > 0 ? 1.0f : -1.0f;
    float corners[3][2] = {{cx, cy}, {cx + size, cy}, {cx, cy + flip * size}};
    if (shape == Shape::LongThin) {
      corners[0][0] = cx - 0.5f; corners[0][1] = cy - 0.5f;
      corners[1][0] = cx + 0.5f; corners[1][1] = cy + 0.5f;
      corners[2][0] = cx + 0.5f; corners[2][1] = cy + 0.5f + flip * thin;
    }
    for (const auto& c : corners) v.insert(v.end(), {c[0] * w, c[1] * w, 0.5f * w, w});
  }
  return v;
}

void BM_Setup_Triangles(benchmark::State& state) {
  const Shape shape = Shape(state.range(0));
  const std::vector<float> v = randomTriangles(shape);
  const raster::Viewport viewport{kWidth, kHeight};
  raster::SetupChunk chunk;
  for (auto _ : state) {
    chunk.reset(0);
    for (std::size_t t = 0; t < kTriangles; ++t) {
      const float* p = v.data() + 12 * t;
      raster::setupTriangle(p, p + 4, p + 8, 0, viewport, raster::CullMode::None, std::uint32_t(t), chunk);
    }
    benchmark::DoNotOptimize(chunk.triangles.data());
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(kTriangles));
}
BENCHMARK(BM_Setup_Triangles)->ArgName("shape(0=small,1=long_thin,2=large)")->Arg(0)->Arg(1)->Arg(2);

void BM_Binning_Chunk(benchmark::State& state) {
  const Shape shape = Shape(state.range(0));
  const std::vector<float> v = randomTriangles(shape);
  const raster::Viewport viewport{kWidth, kHeight};
  raster::SetupChunk chunk;
  chunk.reset(0);
  for (std::size_t t = 0; t < kTriangles; ++t) {
    const float* p = v.data() + 12 * t;
    raster::setupTriangle(p, p + 4, p + 8, 0, viewport, raster::CullMode::None, std::uint32_t(t), chunk);
  }
  const raster::TileGrid grid(kWidth, kHeight, 64);
  for (auto _ : state) {
    raster::binChunk(grid, chunk);
    benchmark::DoNotOptimize(chunk.binTriangles.data());
  }
  // What binning by the bounding box alone would store, for comparison.
  double boxTiles = 0;
  for (const raster::SetupTriangle& t : chunk.triangles) {
    boxTiles += double((t.maxX / 64 - t.minX / 64 + 1) * (t.maxY / 64 - t.minY / 64 + 1));
  }
  state.counters["bin_entries_per_triangle"] = double(chunk.binTriangles.size()) / double(chunk.triangles.size());
  state.counters["box_tiles_per_triangle"] = boxTiles / double(chunk.triangles.size());
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(chunk.triangles.size()));
}
BENCHMARK(BM_Binning_Chunk)->ArgName("shape(0=small,1=long_thin,2=large)")->Arg(0)->Arg(1)->Arg(2);

}  // namespace
