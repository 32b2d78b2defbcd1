// Every reference scene (scenes/*.json) rendered twice at a small size: by
// Tessera, and by Mesa's llvmpipe through OSMesa running the GLSL 330
// shaders `tessera glsl` emits (RGBA32F colour, 32-bit float depth, an
// R32UI primitive-ID attachment). Over the pixels covered in both the
// images agree to at least 60 dB PSNR; where coverage differs, the pixel's
// centre lies within 1/256 pixel (one sub-pixel step of both rasterizers)
// of an edge of the triangle that covers it (llvmpipe's bottom-edge rule,
// its re-snapped clipping and float rounding of vertex positions move edges
// by less; tests/raster/llvmpipe_coverage_test.cpp pins the rules).
#include <algorithm>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "glsl/cross_check.h"
#include "glsl/osmesa_renderer.h"
#include "raster/framebuffer.h"
#include "raster/pipeline.h"
#include "scenes/render.h"
#include "scenes/scene_file.h"

#if defined(__SANITIZE_ADDRESS__)
// Mesa's OSMesa keeps small allocations it never frees (see
// tests/raster/llvmpipe_coverage_test.cpp); suppress leaks inside it only.
extern "C" const char* __lsan_default_suppressions() { return "leak:libOSMesa.so\nleak:libLLVM\nleak:libgallium\n"; }
#endif

namespace tessera::glsl {
namespace {

namespace fs = std::filesystem;

constexpr int kWidth = 192, kHeight = 144;
constexpr double kEdgeTolerance = 1.0 / 256.0;
constexpr double kMinPsnr = 60.0;

OsmesaRenderer* sharedRenderer(std::string& why) {
  static std::string reason;
  static OsmesaRenderer* const renderer = OsmesaRenderer::create(2, reason).release();  // kept for the process
  why = reason;
  return renderer;
}

class LlvmpipeCrossCheck : public ::testing::TestWithParam<std::string> {};

TEST_P(LlvmpipeCrossCheck, MatchesTessera) {
#if defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "llvmpipe runs uninstrumented Mesa threads; not run under ThreadSanitizer";
#endif
  const fs::path file = fs::path(TESSERA_SOURCE_DIR) / "scenes" / GetParam();
  scenes::Scene scene;
  try {
    scene = scenes::loadSceneFile(file);
  } catch (const scenes::InputError& e) {
    if (GetParam() == "bunny.json") GTEST_SKIP() << "bunny mesh missing (glmark2-data): " << e.what();
    FAIL() << e.what();
  }
  std::string why;
  OsmesaRenderer* gl = sharedRenderer(why);
  if (gl == nullptr) GTEST_SKIP() << "no OSMesa/llvmpipe context: " << why;
  scenes::setImageSize(scene, kWidth, kHeight);

  raster::Renderer renderer({.threads = 2});
  raster::Framebuffer fb(kWidth, kHeight, raster::PrimitiveIdPlane::Yes);
  scenes::renderScene(scene, renderer, fb);

  gl->prepare(scene, OsmesaTarget{.floatColor = true, .depthBits = 32, .primitiveIds = true});
  gl->renderFrame();
  const std::vector<float> glColor = gl->readColor();
  const std::vector<std::uint32_t> glIds = gl->readPrimitiveIds();

  const CrossCheck check = crossCheck(scene, interleave(fb.colors()), fb.primitiveIds(), glColor, glIds, kEdgeTolerance);
  const compare::IdCompareResult& ids = check.ids;
  RecordProperty("psnr", std::to_string(check.color.overall.psnr));
  std::printf("%-32s PSNR %7.2f dB  max abs %.6f  covered %zu/%zu  only-tessera %zu only-llvmpipe %zu  different %zu "
              "(near edge %zu)  max edge distance of coverage differences %.5f px\n",
              GetParam().c_str(), check.color.overall.psnr, check.color.overall.maxAbs, ids.coveredA, ids.coveredB,
              ids.onlyA.count, ids.onlyB.count, ids.different.count, check.differentNearEdge,
              check.maxCoverageEdgeDistance);
  EXPECT_GT(ids.sameTriangle, std::size_t(kWidth * kHeight / 50)) << "the scene should cover part of the image";
  EXPECT_GE(check.color.overall.psnr, kMinPsnr) << "worst pixel (" << check.color.overall.worstX << ", "
                                                << check.color.overall.worstY << ")";
  EXPECT_EQ(check.coverageFar, 0u) << check.coverageChecked << " coverage differences checked, farthest "
                                   << check.maxCoverageEdgeDistance << " px from an edge";
  EXPECT_EQ(check.coverageChecked, ids.onlyA.count + ids.onlyB.count) << "every coverage difference is checked";
}

std::vector<std::string> referenceScenes() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(fs::path(TESSERA_SOURCE_DIR) / "scenes")) {
    if (entry.path().extension() == ".json") names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

INSTANTIATE_TEST_SUITE_P(ReferenceScenes, LlvmpipeCrossCheck, ::testing::ValuesIn(referenceScenes()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           std::string name = fs::path(info.param).stem().string();
                           for (char& c : name)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return name;
                         });

}  // namespace
}  // namespace tessera::glsl
