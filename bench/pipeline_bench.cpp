// pipeline_bench.cpp — whole frames of real scenes through the `tessera
// render` path (scenes::renderScene), and the per-stage share of those
// frames as reported by raster::FrameStats.
// Items are pixels for whole frames and triangles for the stage benchmarks,
// so the results print as rates. Threaded cases use real (wall) time.
// Does not: write images (output_bench.cpp) or use synthetic geometry
// (raster_bench.cpp).
#include <filesystem>
#include <limits>
#include <optional>

#include <benchmark/benchmark.h>
#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include "raster/framebuffer.h"
#include "raster/renderer.h"
#include "scenes/default_scene.h"
#include "scenes/mesh_loader.h"
#include "scenes/render.h"
#include "scenes/scene_file.h"
#include "shading/normals.h"

namespace {

using namespace tessera;

constexpr const char* kBunnyObj = "/usr/share/glmark2/models/bunny.obj";

// Height for a benchmark width: the 16:9 sizes (1280x720, 1920x1080) and
// 4:3 otherwise (800x600).
int heightFor(int width) { return width % 16 == 0 && width >= 1280 ? width * 9 / 16 : width * 3 / 4; }

scenes::Scene defaultSceneAt(int width, int height) {
  scenes::Scene scene = scenes::defaultScene();
  scenes::setImageSize(scene, width, height);
  return scene;
}

// The glmark2 bunny, lit and shaded like the default sphere (its lights and
// material), Phong path, with the camera framing the mesh's bounding box.
std::optional<scenes::Scene> bunnyScene(int width, int height) {
  if (!std::filesystem::exists(kBunnyObj)) return std::nullopt;
  scenes::Scene scene = scenes::defaultScene();
  scenes::SceneObject bunny = scene.objects.front();
  bunny.name = kBunnyObj;
  bunny.mesh = scenes::loadMesh(kBunnyObj, "<bench>", "objects[0].mesh");
  // As the scene loader does: smooth normals once, not inside every frame.
  bunny.mesh.normals = shading::smoothNormals(bunny.mesh.positions, bunny.mesh.indices);
  bunny.worldFromModel = glm::mat4(1.0f);
  bunny.surface.path = shading::ShadingPath::Phong;
  scene.objects = {bunny};
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const glm::vec3& p : bunny.mesh.positions) {
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  const glm::vec3 centre = 0.5f * (lo + hi);
  const float radius = 0.5f * glm::length(hi - lo);
  scenes::CameraSettings& cam = scene.cameraSettings;
  cam.type = scenes::ProjectionType::Perspective;
  cam.fovyDegrees = 40.0f;
  cam.target = centre;
  cam.up = glm::vec3(0.0f, 1.0f, 0.0f);
  cam.eye = centre + glm::vec3(0.0f, 0.0f, 3.0f * radius);  // radius / sin(20 deg) ~ 2.9 radii fills the height
  cam.zNear = 0.5f * radius;
  cam.zFar = 6.0f * radius;
  scene.image.width = width;
  scene.image.height = height;
  scene.camera = scenes::cameraMatrices(cam, width, height);
  return scene;
}

void renderFrames(benchmark::State& state, const scenes::Scene& scene, int threads,
                  scenes::DrawOrder order = scenes::DrawOrder::FrontToBack) {
  raster::Renderer renderer(raster::RenderOptions{threads, raster::kDefaultTileSize});
  raster::Framebuffer fb(scene.image.width, scene.image.height);
  for (auto _ : state) {
    scenes::RenderResult r = scenes::renderScene(scene, renderer, fb, order);
    benchmark::DoNotOptimize(r);
    benchmark::DoNotOptimize(fb.colors().data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(fb.width()) * fb.height());
  state.counters["triangles"] = double(scenes::triangleCount(scene));
  state.counters["threads_used"] = renderer.threads();
}

// Args: threads (0 = all hardware threads), image width.
void BM_Render_DefaultScene(benchmark::State& state) {
  const int width = int(state.range(1));
  renderFrames(state, defaultSceneAt(width, heightFor(width)), int(state.range(0)));
}
BENCHMARK(BM_Render_DefaultScene)
    ->ArgNames({"threads", "width"})
    ->ArgsProduct({{1, 2, 4, 0}, {800, 1920}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// Args: threads. 1920x1080, Phong path.
void BM_Render_Bunny(benchmark::State& state) {
  std::optional<scenes::Scene> scene = bunnyScene(1920, 1080);
  if (!scene) {
    state.SkipWithError("bunny.obj not installed (Debian package glmark2-data)");
    return;
  }
  renderFrames(state, *scene, int(state.range(0)));
}
BENCHMARK(BM_Render_Bunny)->ArgNames({"threads"})->Arg(1)->Arg(2)->Arg(4)->Arg(0)->UseRealTime()->Unit(
    benchmark::kMillisecond);

// Args: threads, scene (0: bench/scenes/layers8-back-to-front.json drawn as
// written, 1: the same in the default order, nearest first, 2:
// layers8-front-to-back.json). Eight full-screen Phong layers at 1920x1080:
// what the tile depth bounds and the draw order leave out (docs/performance.md, "Layers and clears").
void BM_Render_Layers(benchmark::State& state) {
  const char* file = state.range(1) == 2 ? "layers8-front-to-back.json" : "layers8-back-to-front.json";
  scenes::Scene scene = scenes::loadSceneFile(std::filesystem::path(TESSERA_SOURCE_DIR) / "bench" / "scenes" / file);
  scenes::prepareObjects(scene);
  renderFrames(state, scene, int(state.range(0)),
               state.range(1) == 0 ? scenes::DrawOrder::File : scenes::DrawOrder::FrontToBack);
}
BENCHMARK(BM_Render_Layers)
    ->ArgNames({"threads", "scene"})
    ->ArgsProduct({{1, 0}, {0, 1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// One stage's wall time per frame, taken from the pipeline's own stage
// timers (manual time), for the default scene at 1920x1080. Args: threads.
enum class Stage { Vertex, Setup, Raster };

void stageBenchmark(benchmark::State& state, Stage stage) {
  const scenes::Scene scene = defaultSceneAt(1920, 1080);
  raster::Renderer renderer(raster::RenderOptions{int(state.range(0)), raster::kDefaultTileSize});
  raster::Framebuffer fb(scene.image.width, scene.image.height);
  for (auto _ : state) {
    const scenes::RenderResult r = scenes::renderScene(scene, renderer, fb);
    const double ms = stage == Stage::Vertex ? r.stats.msVertex : stage == Stage::Setup ? r.stats.msSetup
                                                                                        : r.stats.msRaster;
    state.SetIterationTime(ms / 1000.0);
    benchmark::DoNotOptimize(fb.colors().data());
  }
  state.SetItemsProcessed(state.iterations() * std::int64_t(scenes::triangleCount(scene)));
}

void BM_Stage_Vertex(benchmark::State& state) { stageBenchmark(state, Stage::Vertex); }
void BM_Stage_Setup(benchmark::State& state) { stageBenchmark(state, Stage::Setup); }
void BM_Stage_Raster(benchmark::State& state) { stageBenchmark(state, Stage::Raster); }
BENCHMARK(BM_Stage_Vertex)->ArgNames({"threads"})->Arg(1)->Arg(0)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Stage_Setup)->ArgNames({"threads"})->Arg(1)->Arg(0)->UseManualTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Stage_Raster)->ArgNames({"threads"})->Arg(1)->Arg(0)->UseManualTime()->Unit(benchmark::kMillisecond);

}  // namespace
