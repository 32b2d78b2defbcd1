// scene_file_bench.cpp — scene-file parsing time against the number of
// lights, materials and objects, scenes generated in memory and parsed with
// scenes::parseScene. Items are array or object members, bytes the scene's
// text: time per item must stay flat from 1e4 to 1e6 (linear parsing).
//   lights:    parsed in full, then rejected by the 8-light limit (the time
//              to refuse a huge file)
//   materials: named materials, each parsed and validated
//   objects:   objects with the smallest procedural shape (a 2-triangle plane)
// Does not: read files or load meshes.
#include <cstdint>
#include <string>

#include <benchmark/benchmark.h>

#include "scenes/scene.h"
#include "scenes/scene_file.h"

namespace {

using namespace tessera;

constexpr const char* kCamera = R"("camera": {"type": "perspective", "eye": [0, 0, 4], "target": [0, 0, 0]})";

std::string lightsScene(std::int64_t n) {
  std::string s = std::string("{") + kCamera + R"(, "lights": [)";
  for (std::int64_t i = 0; i < n; ++i) {
    s += i == 0 ? "" : ", ";
    s += R"({"position": [1, 2, 3, 1], "diffuse": [1, 1, 1], "attenuation": [1, 0.5, 0]})";
  }
  return s + "]}";
}

std::string materialsScene(std::int64_t n) {
  std::string s = std::string("{") + kCamera + R"(, "materials": {)";
  for (std::int64_t i = 0; i < n; ++i) {
    s += i == 0 ? "\"m" : ", \"m";
    s += std::to_string(i);
    s += R"(": {"diffuse": [1, 0.8, 0], "specular": [1, 1, 1], "shininess": 100})";
  }
  return s + "}}";
}

std::string objectsScene(std::int64_t n) {
  std::string s = std::string("{") + kCamera + R"(, "materials": {"m": {}}, "objects": [)";
  for (std::int64_t i = 0; i < n; ++i) {
    s += i == 0 ? "" : ", ";
    s += R"({"mesh": {"plane": {}}, "material": "m", "transform": {"translate": [0, 0, -1]}})";
  }
  return s + "]}";
}

template <std::string (*Generate)(std::int64_t)>
void BM_ParseScene(benchmark::State& state) {
  const std::string text = Generate(state.range(0));
  for (auto _ : state) {
    try {
      scenes::Scene scene = scenes::parseScene(text, "bench.json");
      benchmark::DoNotOptimize(scene.objects.data());
    } catch (const scenes::InputError& e) {
      benchmark::DoNotOptimize(e.what());  // the lights case: refused after the parse
    }
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.SetBytesProcessed(state.iterations() * std::int64_t(text.size()));
}

void counts(benchmark::internal::Benchmark* b) {
  b->ArgNames({"count"})->Arg(10'000)->Arg(100'000)->Arg(1'000'000)->Unit(benchmark::kMillisecond);
}

void BM_ParseScene_Lights(benchmark::State& state) { BM_ParseScene<lightsScene>(state); }
void BM_ParseScene_Materials(benchmark::State& state) { BM_ParseScene<materialsScene>(state); }
void BM_ParseScene_Objects(benchmark::State& state) { BM_ParseScene<objectsScene>(state); }
BENCHMARK(BM_ParseScene_Lights)->Apply(counts);
BENCHMARK(BM_ParseScene_Materials)->Apply(counts);
BENCHMARK(BM_ParseScene_Objects)->Apply(counts);

}  // namespace
