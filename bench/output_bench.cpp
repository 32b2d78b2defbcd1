// output_bench.cpp — the output stage: encoding and writing a 1920x1080
// framebuffer (colour, primitive IDs) through scenes/image_io, temporary
// file and rename included. Items are pixels.
// Does not: render (the framebuffer holds a fixed gradient).
#include <unistd.h>

#include <filesystem>
#include <string>

#include <benchmark/benchmark.h>

#include "raster/framebuffer.h"
#include "scenes/image_io.h"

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

void BM_Output_Image(benchmark::State& state, const std::string& ext, scenes::ColorEncoding encoding) {
  const raster::Framebuffer fb = gradient(1920, 1080);
  const std::filesystem::path file = benchFile(ext);
  for (auto _ : state) scenes::writeImage(fb, file, encoding);
  std::filesystem::remove(file);
  state.SetItemsProcessed(state.iterations() * std::int64_t(fb.width()) * fb.height());
}
BENCHMARK_CAPTURE(BM_Output_Image, png_linear, ".png", scenes::ColorEncoding::Linear)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Output_Image, png_srgb, ".png", scenes::ColorEncoding::Srgb)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Output_Image, exr_float, ".exr", scenes::ColorEncoding::Linear)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Output_Image, tiff_float, ".tif", scenes::ColorEncoding::Linear)->Unit(benchmark::kMillisecond);

void BM_Output_PrimitiveIds(benchmark::State& state, const std::string& ext) {
  const raster::Framebuffer fb = gradient(1920, 1080);
  const std::filesystem::path file = benchFile(ext);
  for (auto _ : state) scenes::writePrimitiveIds(fb, file);
  std::filesystem::remove(file);
  state.SetItemsProcessed(state.iterations() * std::int64_t(fb.width()) * fb.height());
}
BENCHMARK_CAPTURE(BM_Output_PrimitiveIds, tiff, ".tif")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Output_PrimitiveIds, exr, ".exr")->Unit(benchmark::kMillisecond);

}  // namespace
