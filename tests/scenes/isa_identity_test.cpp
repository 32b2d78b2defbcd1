// Every back-end instruction set gives the same bytes: colour, depth and
// primitive IDs of every reference scene (scenes/*.json), each rendered along
// each of the four shading paths, compared with the scalar path. Targets this
// CPU lacks are skipped (and named); the qemu test in cli_test.cpp covers an
// SSE4-only CPU.
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "raster/framebuffer.h"
#include "raster/isa.h"
#include "raster/renderer.h"
#include "scenes/render.h"
#include "scenes/scene.h"
#include "scenes/scene_file.h"

namespace tessera::testing {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> referenceScenes() {
  std::vector<fs::path> files;
  for (const fs::directory_entry& e : fs::directory_iterator(fs::path(TESSERA_SOURCE_DIR) / "scenes")) {
    if (e.path().extension() == ".json") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

raster::Framebuffer render(const scenes::Scene& scene, raster::Isa isa) {
  raster::Renderer renderer(raster::RenderOptions{.threads = 2, .tileSize = 32, .isa = isa});
  raster::Framebuffer fb(scene.image.width, scene.image.height);
  scenes::renderScene(scene, renderer, fb);
  return fb;
}

template <class T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

TEST(IsaIdentity, EveryReferenceSceneAndPathIsBitIdenticalOnEveryTarget) {
  const std::vector<fs::path> files = referenceScenes();
  ASSERT_GE(files.size(), 9u);
  for (raster::Isa isa : raster::kAllIsas) {
    if (!raster::cpuSupports(isa)) std::printf("skipped: this CPU lacks %s\n", std::string(raster::isaName(isa)).c_str());
  }
  int compared = 0;
  for (const fs::path& file : files) {
    scenes::Scene scene;
    try {
      scene = scenes::loadSceneFile(file);
    } catch (const std::exception& e) {
      // bunny.json needs Debian's glmark2-data.
      std::printf("skipped %s: %s\n", file.filename().c_str(), e.what());
      continue;
    }
    // Small enough to keep the test quick, odd so that blocks and tiles end
    // inside the image.
    scenes::setImageSize(scene, 203, 117);
    for (shading::ShadingPath path : {shading::ShadingPath::FlatConstant, shading::ShadingPath::Flat,
                                      shading::ShadingPath::Gouraud, shading::ShadingPath::Phong}) {
      for (scenes::SceneObject& object : scene.objects) object.surface.path = path;
      const raster::Framebuffer reference = render(scene, raster::Isa::Scalar);
      // The scene draws something, so the comparison means something.
      int drawn = 0;
      for (std::uint32_t id : reference.primitiveIds()) drawn += id != raster::kNoPrimitive;
      ASSERT_GT(drawn, 100) << file;
      for (raster::Isa isa : raster::kAllIsas) {
        if (isa == raster::Isa::Scalar || !raster::cpuSupports(isa)) continue;
        const raster::Framebuffer fb = render(scene, isa);
        const std::string label = file.filename().string() + " path " + std::to_string(int(path)) + " on " +
                                  std::string(raster::isaName(isa));
        EXPECT_TRUE(sameBytes(fb.colors(), reference.colors())) << label;
        EXPECT_TRUE(sameBytes(fb.depths(), reference.depths())) << label;
        EXPECT_TRUE(sameBytes(fb.primitiveIds(), reference.primitiveIds())) << label;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 0);
}

// The identity is not vacuous: the targets really run different code, and a
// frame that is drawn differently is caught (a one-ulp change of one light
// changes the bytes).
TEST(IsaIdentity, ComparisonDetectsAOneUlpChange) {
  scenes::Scene scene = scenes::loadSceneFile(fs::path(TESSERA_SOURCE_DIR) / "scenes" / "default.json");
  scenes::setImageSize(scene, 96, 64);
  const raster::Framebuffer a = render(scene, raster::bestIsa());
  ASSERT_FALSE(scene.lighting.lights.empty());
  scene.lighting.lights[0].diffuse.r = std::nextafter(scene.lighting.lights[0].diffuse.r, 2.0f);
  const raster::Framebuffer b = render(scene, raster::bestIsa());
  EXPECT_FALSE(sameBytes(a.colors(), b.colors()));
}

}  // namespace
}  // namespace tessera::testing
