// output_bench.cpp — the output stage: encoding and writing a 1920x1080
// framebuffer (colour, primitive IDs) through scenes/image_io, temporary
// file and rename included. Items are pixels.
// BM_Output_Image: a fixed gradient. BM_Output_RenderedPng: a rendered
// frame of a bench scene at each --png-compression level, with the file's
// size as the counter "bytes" (docs/performance.md, "PNG output").
#include <unistd.h>

#include <filesystem>
#include <map>
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include "raster/framebuffer.h"
#include "raster/renderer.h"
#include "image/image_io.h"
#include "scenes/render.h"
#include "scenes/scene_file.h"

namespace {

using namespace tessera;

raster::Framebuffer gradient(int width, int height) {
  raster::Framebuffer fb(width, height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      fb.color(x, y) = glm::vec4(float(x) / float(width), float(y) / float(height), 0.5f, 1.0f);
      fb.primitiveId(x, y) = std::uint32_t(y * width + x) / 97u;
    }
  return fb;
}

std::filesystem::path benchFile(const std::string& ext) {
  return std::filesystem::temp_directory_path() / ("tessera_bench_" + std::to_string(::getpid()) + ext);
}

void BM_Output_Image(benchmark::State& state, const std::string& ext, image::ColorEncoding encoding) {
  const raster::Framebuffer fb = gradient(1920, 1080);
  const std::filesystem::path file = benchFile(ext);
  for (auto _ : state) image::writeImage(fb, file, encoding);
  std::filesystem::remove(file);
  state.SetItemsProcessed(state.iterations() * std::int64_t(fb.width()) * fb.height());
}
BENCHMARK_CAPTURE(BM_Output_Image, png_linear, ".png", image::ColorEncoding::Linear)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Output_Image, png_srgb, ".png", image::ColorEncoding::Srgb)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Output_Image, exr_float, ".exr", image::ColorEncoding::Linear)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Output_Image, tiff_float, ".tif", image::ColorEncoding::Linear)->Unit(benchmark::kMillisecond);

void BM_Output_PrimitiveIds(benchmark::State& state, const std::string& ext) {
  const raster::Framebuffer fb = gradient(1920, 1080);
  const std::filesystem::path file = benchFile(ext);
  for (auto _ : state) image::writePrimitiveIds(fb, file);
  std::filesystem::remove(file);
  state.SetItemsProcessed(state.iterations() * std::int64_t(fb.width()) * fb.height());
}
BENCHMARK_CAPTURE(BM_Output_PrimitiveIds, tiff, ".tif")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Output_PrimitiveIds, exr, ".exr")->Unit(benchmark::kMillisecond);

// One rendered frame per bench scene, rendered on first use and kept.
const raster::Framebuffer& renderedFrame(const std::string& scene) {
  static std::map<std::string, std::unique_ptr<raster::Framebuffer>> frames;
  std::unique_ptr<raster::Framebuffer>& fb = frames[scene];
  if (!fb) {
    scenes::Scene s = scenes::loadSceneFile(std::string(TESSERA_SOURCE_DIR) + "/bench/scenes/" + scene + ".json");
    scenes::prepareObjects(s);
    raster::Renderer renderer;
    fb = std::make_unique<raster::Framebuffer>(s.image.width, s.image.height, raster::PrimitiveIdPlane::No);
    scenes::renderScene(s, renderer, *fb);
  }
  return *fb;
}

void BM_Output_RenderedPng(benchmark::State& state, const std::string& scene) {
  const int level = int(state.range(0));
  const raster::Framebuffer* fb = nullptr;
  try {
    fb = &renderedFrame(scene);
  } catch (const std::exception& e) {  // the bunny needs glmark2-data
    state.SkipWithError(e.what());
    return;
  }
  const std::filesystem::path file = benchFile("_" + scene + ".png");
  for (auto _ : state) image::writeImage(*fb, file, image::ColorEncoding::Linear, level);
  state.counters["bytes"] = double(std::filesystem::file_size(file));
  std::filesystem::remove(file);
  state.SetItemsProcessed(state.iterations() * std::int64_t(fb->width()) * fb->height());
}
BENCHMARK_CAPTURE(BM_Output_RenderedPng, bunny_phong, "bunny-phong")
    ->ArgName("level")->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Arg(6)->Arg(9)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Output_RenderedPng, fullscreen_phong, "fullscreen-phong-1080p")
    ->ArgName("level")->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Arg(6)->Arg(9)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Output_RenderedPng, sphere_phong, "sphere-256x512-phong")
    ->ArgName("level")->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Arg(6)->Arg(9)->Unit(benchmark::kMillisecond);

}  // namespace
