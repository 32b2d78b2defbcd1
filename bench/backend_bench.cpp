// backend_bench.cpp — the per-tile back end on every instruction set this
// CPU has (raster/isa.h), one thread, items = pixels:
//   BM_Coverage/tri_px:N/isa:I  deferred pass 1 (coverage and the owner of
//                               each pixel) of a 1920x1080 screen tiled with
//                               triangles of N pixels, depth test off
//   BM_Depth/tri_px:N/isa:I     the same with the depth test and write on
//   BM_Shade/path:P/isa:I       the raster stage (coverage, depth,
//                               interpolation, shading, write) of one
//                               full-screen 1080p layer (bench/scenes/
//                               fullscreen-phong-1080p.json: one point light
//                               with attenuation, Blinn, shininess 64) along
//                               shading path P; flat_constant interpolates
//                               nothing, flat and gouraud one colour, phong
//                               position and normal
// Pow per lane: pow_bench.cpp.
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "raster/bin.h"
#include "raster/framebuffer.h"
#include "raster/isa.h"
#include "raster/renderer.h"
#include "raster/setup.h"
#include "raster/tile_kernels.h"
#include "scenes/render.h"
#include "scenes/scene_file.h"

namespace {

using namespace tessera;

constexpr int kWidth = 1920, kHeight = 1080, kTile = raster::kDefaultTileSize;

// The screen covered edge to edge by right triangles of `pixels` pixels
// (square cells of side sqrt(2 * pixels), each cut along a diagonal).
raster::SetupChunk screenOfTriangles(double pixels) {
  const double side = std::sqrt(2.0 * pixels);
  const raster::Viewport viewport{kWidth, kHeight};
  raster::SetupChunk chunk;
  chunk.reset(0);
  auto vertex = [](double x, double y) {
    return std::vector<float>{float(x / kWidth * 2.0 - 1.0), float(1.0 - y / kHeight * 2.0), 0.5f, 1.0f};
  };
  std::uint32_t id = 0;
  for (double y = 0; y < kHeight; y += side) {
    for (double x = 0; x < kWidth; x += side) {
      const std::vector<float> a = vertex(x, y), b = vertex(x + side, y), c = vertex(x + side, y + side),
                               d = vertex(x, y + side);
      // Counter-clockwise in NDC (front-facing).
      raster::setupTriangle(a.data(), d.data(), c.data(), 0, viewport, raster::CullMode::None, id++, chunk);
      raster::setupTriangle(a.data(), c.data(), b.data(), 0, viewport, raster::CullMode::None, id++, chunk);
    }
  }
  raster::binChunk(raster::TileGrid(kWidth, kHeight, kTile), chunk);
  return chunk;
}

void coverScreen(benchmark::State& state, raster::Isa isa, double pixels, bool depthTest) {
  const raster::SetupChunk chunk = screenOfTriangles(pixels);
  const raster::TileGrid grid(kWidth, kHeight, kTile);
  raster::Framebuffer fb(kWidth, kHeight, raster::PrimitiveIdPlane::No);
  raster::TileScratch scratch;
  const raster::CoverDeferredFn cover = raster::coverDeferredKernel(isa);
  raster::DepthState depth;
  depth.test = depthTest;
  for (auto _ : state) {
    fb.clear(glm::vec4(0.0f));
    for (std::size_t tile = 0; tile < grid.tileCount(); ++tile) {
      // Both passes on every tile: a tile with one triangle would otherwise
      // leave its coverage to pass 2 (cover_pass.h coverDeferredBody).
      const raster::TileJob job{grid.tileRect(tile), tile, {&chunk, 1}, depth, false};
      cover(job, fb, scratch, raster::TilePaths{.fuseSingleTriangle = false});
    }
    benchmark::DoNotOptimize(scratch.owner.data());
  }
  state.counters["triangles"] = double(chunk.triangles.size());
  // The triangles tile the screen: every pixel is covered once.
  state.SetItemsProcessed(std::int64_t(state.iterations()) * kWidth * kHeight);
}

void shadeLayer(benchmark::State& state, raster::Isa isa, shading::ShadingPath path) {
  const std::filesystem::path file = std::filesystem::path(TESSERA_SOURCE_DIR) / "bench/scenes/fullscreen-phong-1080p.json";
  scenes::Scene scene = scenes::loadSceneFile(file);
  for (scenes::SceneObject& o : scene.objects) o.surface.path = path;
  raster::Renderer renderer(raster::RenderOptions{.threads = 1, .tileSize = kTile, .isa = isa});
  raster::Framebuffer fb(scene.image.width, scene.image.height, raster::PrimitiveIdPlane::No);
  std::uint64_t fragments = 0;
  for (auto _ : state) {
    const scenes::RenderResult r = scenes::renderScene(scene, renderer, fb);
    state.SetIterationTime(r.stats.msRaster / 1000.0);
    fragments = r.stats.fragmentsShaded;
  }
  state.SetItemsProcessed(std::int64_t(state.iterations()) * std::int64_t(fragments));
}

const bool kRegistered = [] {
  for (raster::Isa isa : raster::kAllIsas) {
    if (!raster::cpuSupports(isa)) continue;
    const std::string suffix = "/isa:" + std::string(raster::isaName(isa));
    for (int pixels : {1, 16, 64, 256, 65536}) {
      benchmark::RegisterBenchmark(("BM_Coverage/tri_px:" + std::to_string(pixels) + suffix).c_str(),
                                   [=](benchmark::State& s) { coverScreen(s, isa, pixels, false); })
          ->Unit(benchmark::kMillisecond);
    }
    for (int pixels : {64, 256}) {
      benchmark::RegisterBenchmark(("BM_Depth/tri_px:" + std::to_string(pixels) + suffix).c_str(),
                                   [=](benchmark::State& s) { coverScreen(s, isa, pixels, true); })
          ->Unit(benchmark::kMillisecond);
    }
    const std::pair<const char*, shading::ShadingPath> paths[] = {{"flat_constant", shading::ShadingPath::FlatConstant},
                                                                  {"flat", shading::ShadingPath::Flat},
                                                                  {"gouraud", shading::ShadingPath::Gouraud},
                                                                  {"phong", shading::ShadingPath::Phong}};
    for (const auto& [name, path] : paths) {
      benchmark::RegisterBenchmark(("BM_Shade/path:" + std::string(name) + suffix).c_str(),
                                   [=](benchmark::State& s) { shadeLayer(s, isa, path); })
          ->UseManualTime()
          ->Unit(benchmark::kMillisecond);
    }
  }
  return true;
}();

}  // namespace
