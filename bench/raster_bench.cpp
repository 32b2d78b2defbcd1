// raster_bench.cpp — the raster pipeline alone on synthetic geometry: a
// 1920x1080 screen tiled edge to edge with triangles of a given area, drawn
// with trivial shaders, so the numbers isolate setup, binning, coverage and
// interpolation from lighting. Items are triangles.
// Does not: light anything (pipeline_bench.cpp renders real scenes).
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>
#include <glm/vec4.hpp>

#include "raster/framebuffer.h"
#include "raster/draw.h"
#include "raster/shader_api.h"

namespace {

using namespace tessera;
using raster::FloatLanes;

constexpr int kWidth = 1920, kHeight = 1080;

// No varyings: measures coverage and depth without interpolation.
struct ConstantShader {
  using Vertex = glm::vec4;  // already a clip-space position
  template <class F>
  using Varyings = raster::NoVaryings<F>;
  raster::ShadedVertex<Varyings<float>> shadeVertex(const Vertex& v) const { return {v, {}}; }
  raster::LaneVec4<FloatLanes> shadeFragments(const Varyings<FloatLanes>&, const raster::FragmentContext&) const {
    return {FloatLanes(1.0f), FloatLanes(0.5f), FloatLanes(0.25f), FloatLanes(1.0f)};
  }
};

// Three interpolated floats (a colour), the size of a Gouraud varying.
template <class F>
struct ColorVaryings {
  F r, g, b;
};

struct ColorShader {
  using Vertex = glm::vec4;
  template <class F>
  using Varyings = ColorVaryings<F>;
  raster::ShadedVertex<Varyings<float>> shadeVertex(const Vertex& v) const {
    return {v, {0.5f + 0.5f * v.x, 0.5f + 0.5f * v.y, 0.5f}};
  }
  raster::LaneVec4<FloatLanes> shadeFragments(const Varyings<FloatLanes>& in, const raster::FragmentContext&) const {
    return {in.r, in.g, in.b, FloatLanes(1.0f)};
  }
};

struct Grid {
  std::vector<glm::vec4> vertices;
  std::vector<std::uint32_t> indices;
};

// Square cells of `cell` pixels, each split into two triangles of area
// cell^2 / 2, covering the screen; window (x, y-down) -> NDC (y up).
Grid screenGrid(int cell) {
  Grid g;
  const int nx = kWidth / cell + 1, ny = kHeight / cell + 1;
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      const float x = float(i * cell), y = float(j * cell);
      g.vertices.emplace_back(2.0f * x / kWidth - 1.0f, 1.0f - 2.0f * y / kHeight, 0.5f, 1.0f);
    }
  auto at = [&](int i, int j) { return std::uint32_t(j * (nx + 1) + i); };
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      g.indices.insert(g.indices.end(), {at(i, j), at(i, j + 1), at(i + 1, j + 1)});
      g.indices.insert(g.indices.end(), {at(i, j), at(i + 1, j + 1), at(i + 1, j)});
    }
  return g;
}

// Args: triangle area in pixels (2 * area is a square number), threads.
template <class Shader>
void BM_Raster_ScreenGrid(benchmark::State& state) {
  int cell = 1;
  while (cell * cell < 2 * state.range(0)) ++cell;
  const Grid grid = screenGrid(cell);
  raster::Renderer renderer(raster::RenderOptions{int(state.range(1)), raster::kDefaultTileSize});
  raster::Framebuffer fb(kWidth, kHeight);
  raster::RasterState rs;
  rs.cull = raster::CullMode::None;
  const Shader shader;
  for (auto _ : state) {
    fb.clear(glm::vec4(0.0f));
    renderer.draw(fb, rs, std::span<const glm::vec4>(grid.vertices), std::span<const std::uint32_t>(grid.indices),
                  shader, shader);
    benchmark::DoNotOptimize(fb.colors().data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(grid.indices.size() / 3));
  state.counters["triangles"] = double(grid.indices.size() / 3);
}
BENCHMARK_TEMPLATE(BM_Raster_ScreenGrid, ConstantShader)
    ->ArgNames({"tri_px", "threads"})
    ->ArgsProduct({{2, 32, 512}, {1, 0}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);
BENCHMARK_TEMPLATE(BM_Raster_ScreenGrid, ColorShader)
    ->ArgNames({"tri_px", "threads"})
    ->ArgsProduct({{2, 32, 512}, {1, 0}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
