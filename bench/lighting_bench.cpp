// lighting_bench.cpp — the lighting equation on one 8-pixel packet, per
// feature specialization: what a scene without specular, attenuation or
// spot pays. Items are pixels (8 per call).
#include <benchmark/benchmark.h>
#include <glm/vec4.hpp>

#include "raster/lanes.h"
#include "shading/lighting.h"

namespace {

using namespace tessera;
using raster::FloatLanes;

shading::PreparedLighting lightingWith(int lights) {
  shading::LightingEnvironment env;
  for (int i = 0; i < lights; ++i) {
    shading::Light light;
    light.position = glm::vec4(1.0f + float(i), 2.0f, 3.0f, 1.0f);
    light.attenuation = glm::vec3(1.0f, 0.1f, 0.01f);
    env.lights.push_back(light);
  }
  shading::Material material;
  material.specular = glm::vec4(1.0f);
  material.shininess = 60.0f;
  return shading::prepareLighting(env, glm::mat4(1.0f), material, std::nullopt);
}

template <shading::LightingFeatures kF>
void BM_Lighting_Packet(benchmark::State& state) {
  const shading::PreparedLighting lighting = lightingWith(int(state.range(0)));
  raster::LaneVec3<FloatLanes> pos{FloatLanes(0.1f), FloatLanes(0.2f), FloatLanes(-3.0f)};
  raster::LaneVec3<FloatLanes> normal{FloatLanes(0.0f), FloatLanes(0.0f), FloatLanes(1.0f)};
  for (int l = 0; l < raster::kLanes; ++l) pos.x[l] += 0.01f * float(l);
  for (auto _ : state) {
    benchmark::DoNotOptimize(pos);
    auto color = shading::evaluateLighting<kF, FloatLanes>(lighting, lighting.front, pos, normal);
    benchmark::DoNotOptimize(color);
  }
  state.SetItemsProcessed(state.iterations() * raster::kLanes);
}

// Every term compiled in (what a specular, attenuated scene needs).
BENCHMARK_TEMPLATE(BM_Lighting_Packet, shading::LightingFeatures{true, true, true})->ArgName("lights")->Arg(1)->Arg(4);
// Diffuse only, unattenuated, no cone: what a matte scene compiles to.
BENCHMARK_TEMPLATE(BM_Lighting_Packet, shading::LightingFeatures{false, false, false})->ArgName("lights")->Arg(1)->Arg(4);

}  // namespace
