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
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "compare/depth_ties.h"
#include "compare/float_compare.h"
#include "glsl/cross_check.h"
#include "glsl/osmesa_renderer.h"
#include "raster/framebuffer.h"
#include "raster/renderer.h"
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

  // The depth-tie rule's default (compare/depth_ties.h, 32 ULPs): every pixel
  // covered in both by different triangles is explained, near an edge
  // (crossCheck) or a tie, the two stored depths within 32 ULPs.
  const std::vector<float> glDepth = gl->readDepth();
  std::size_t differentPixels = 0, ties = 0;
  std::uint64_t farthestTie = 0;
  for (std::size_t i = 0; i < glIds.size(); ++i) {
    const std::uint32_t a = fb.primitiveIds()[i], b = glIds[i];
    if (a == raster::kNoPrimitive || b == raster::kNoPrimitive || a == b) continue;
    ++differentPixels;
    const std::uint64_t ulps = compare::ulpDistance(fb.depths()[i], glDepth[i]);
    if (ulps <= compare::kDefaultTieUlps) {
      ++ties;
      farthestTie = std::max(farthestTie, ulps);
    }
  }
  EXPECT_EQ(differentPixels, ids.different.count);
  EXPECT_GE(ties + check.differentNearEdge, differentPixels)
      << ties << " ties (farthest " << farthestTie << " ULPs) and " << check.differentNearEdge << " near an edge";
  std::printf("%-32s different-triangle pixels %zu: ties within %u ULPs %zu (farthest %llu), near an edge %zu\n",
              GetParam().c_str(), differentPixels, compare::kDefaultTieUlps, ties,
              (unsigned long long)farthestTie, check.differentNearEdge);
}

// Every shading path, both specular models and two-sided lighting on one
// inline scene (the reference scenes use flat_constant nowhere): a sphere and
// a two-sided panel turned away from the camera, culling off, a point light
// with attenuation and a spot light.
struct PathCase {
  const char* shading;
  const char* specularModel;
};

class LlvmpipeCrossCheckPaths : public ::testing::TestWithParam<PathCase> {};

TEST_P(LlvmpipeCrossCheckPaths, MatchesTessera) {
#if defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "llvmpipe runs uninstrumented Mesa threads; not run under ThreadSanitizer";
#endif
  const PathCase c = GetParam();
  const std::string text = std::string(R"({"image": {"width": 160, "height": 120, "background": [0.1, 0.1, 0.1]},
    "camera": {"type": "perspective", "eye": [0, 0.5, 4], "target": [0, 0, 0], "fovy": 45},
    "cull": "none", "shading": ")") + c.shading + R"(", "specular_model": ")" + c.specularModel + R"(",
    "lights": [{"position": [1, 2, 3, 1], "ambient": [0.05, 0.05, 0.05], "attenuation": [1, 0.05, 0.01]},
               {"position": [-1, 3, 1, 1], "frame": "world", "diffuse": [0.5, 0.9, 0.5],
                "spot": {"direction": [0.3, -1, -0.3], "cutoff": 25, "exponent": 8}}],
    "materials": {"m": {"diffuse": [0.9, 0.6, 0.2], "specular": [1, 1, 1], "shininess": 30},
                  "b": {"diffuse": [0.2, 0.3, 0.9], "specular": [0.5, 0.5, 0.5], "shininess": 10}},
    "objects": [{"mesh": {"sphere": {"stacks": 24, "slices": 48}}, "material": "m",
                 "transform": {"translate": [0.6, 0, 0], "rotate": {"axis": [1, 0, 0], "degrees": -90}}},
                {"mesh": {"plane": {"size": 1.5, "subdivisions": 4}}, "material": "m", "back_material": "b",
                 "transform": {"translate": [-1.2, 0, 0], "rotate": {"axis": [0, 1, 0], "degrees": 150}}}]})";
  scenes::Scene scene = scenes::parseScene(text, "paths.json");
  std::string why;
  OsmesaRenderer* gl = sharedRenderer(why);
  if (gl == nullptr) GTEST_SKIP() << "no OSMesa/llvmpipe context: " << why;
  raster::Renderer renderer({.threads = 2});
  raster::Framebuffer fb(scene.image.width, scene.image.height, raster::PrimitiveIdPlane::Yes);
  scenes::renderScene(scene, renderer, fb);
  gl->prepare(scene);
  gl->renderFrame();
  const CrossCheck check =
      crossCheck(scene, interleave(fb.colors()), fb.primitiveIds(), gl->readColor(), gl->readPrimitiveIds(), kEdgeTolerance);
  std::printf("%-14s %-6s PSNR %7.2f dB  max abs %.6f  only-tessera %zu only-llvmpipe %zu different %zu\n", c.shading,
              c.specularModel, check.color.overall.psnr, check.color.overall.maxAbs, check.ids.onlyA.count,
              check.ids.onlyB.count, check.ids.different.count);
  EXPECT_GT(check.ids.sameTriangle, std::size_t(1000));
  EXPECT_GE(check.color.overall.psnr, kMinPsnr);
  EXPECT_EQ(check.coverageFar, 0u);
}

INSTANTIATE_TEST_SUITE_P(Paths, LlvmpipeCrossCheckPaths,
                         ::testing::Values(PathCase{"flat", "blinn"}, PathCase{"flat_constant", "blinn"},
                                           PathCase{"gouraud", "blinn"}, PathCase{"phong", "blinn"},
                                           PathCase{"gouraud", "phong"}, PathCase{"phong", "phong"}),
                         [](const ::testing::TestParamInfo<PathCase>& info) {
                           return std::string(info.param.shading) + "_" + info.param.specularModel;
                         });

// The depth conventions (camera clip_depth and reversed_z, FORMAT.md): a
// sphere in front of a plane, so that depth decides the overlap, in each
// convention; OSMesa draws with glClipControl, the convention's clear value
// and depth test. The last case is the issue's near/far 1e-4/1e6, which only
// reversed depth in [0, w] accepts.
struct DepthCase {
  const char* camera;
  const char* name;
};

class LlvmpipeCrossCheckDepth : public ::testing::TestWithParam<DepthCase> {};

TEST_P(LlvmpipeCrossCheckDepth, MatchesTessera) {
#if defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "llvmpipe runs uninstrumented Mesa threads; not run under ThreadSanitizer";
#endif
  const DepthCase c = GetParam();
  const std::string text = std::string(R"({"image": {"width": 160, "height": 120, "background": [0.1, 0.1, 0.1]},
    "camera": {"type": "perspective", "eye": [0, 0.5, 4], "target": [0, 0, 0], "fovy": 45)") + c.camera + R"(},
    "lights": [{"position": [1, 2, 3, 1], "ambient": [0.05, 0.05, 0.05]}],
    "materials": {"m": {"diffuse": [0.9, 0.6, 0.2], "specular": [1, 1, 1], "shininess": 30}},
    "objects": [{"mesh": {"plane": {"size": 3, "subdivisions": 4}}, "material": "m",
                 "transform": {"translate": [0, 0, -0.5]}},
                {"mesh": {"sphere": {"stacks": 24, "slices": 48}}, "material": "m",
                 "transform": {"rotate": {"axis": [1, 0, 0], "degrees": -90}}}]})";
  scenes::Scene scene = scenes::parseScene(text, "depth.json");
  std::string why;
  OsmesaRenderer* gl = sharedRenderer(why);
  if (gl == nullptr) GTEST_SKIP() << "no OSMesa/llvmpipe context: " << why;
  raster::Renderer renderer({.threads = 2});
  raster::Framebuffer fb(scene.image.width, scene.image.height, raster::PrimitiveIdPlane::Yes);
  scenes::renderScene(scene, renderer, fb);
  gl->prepare(scene);
  gl->renderFrame();
  const CrossCheck check =
      crossCheck(scene, interleave(fb.colors()), fb.primitiveIds(), gl->readColor(), gl->readPrimitiveIds(), kEdgeTolerance);
  std::printf("%-28s PSNR %7.2f dB  max abs %.6f  only-tessera %zu only-llvmpipe %zu different %zu\n", c.name,
              check.color.overall.psnr, check.color.overall.maxAbs, check.ids.onlyA.count, check.ids.onlyB.count,
              check.ids.different.count);
  EXPECT_GT(check.ids.sameTriangle, std::size_t(5000));
  EXPECT_GE(check.color.overall.psnr, kMinPsnr);
  EXPECT_EQ(check.coverageFar, 0u);
}

INSTANTIATE_TEST_SUITE_P(
    Conventions, LlvmpipeCrossCheckDepth,
    ::testing::Values(DepthCase{"", "default"}, DepthCase{R"(, "clip_depth": "zero_to_one")", "zero_to_one"},
                      DepthCase{R"(, "reversed_z": true)", "reversed"},
                      DepthCase{R"(, "clip_depth": "zero_to_one", "reversed_z": true)", "zero_to_one_reversed"},
                      DepthCase{R"(, "clip_depth": "zero_to_one", "reversed_z": true, "near": 1e-4, "far": 1e6)",
                                "zero_to_one_reversed_1e4_1e6"}),
    [](const ::testing::TestParamInfo<DepthCase>& info) { return std::string(info.param.name); });

// crossCheck's edge rule on a hand-made case: one triangle; a pixel covered
// in one image only counts as near when its centre is within the tolerance
// of the triangle's projected edge, and as far otherwise.
TEST(CrossCheck, CoverageDifferencesAreMeasuredFromTheTrianglesEdges) {
  scenes::Scene scene = scenes::parseScene(R"({"image": {"width": 8, "height": 8},
    "camera": {"type": "orthographic", "eye": [0, 0, 1], "target": [0, 0, 0],
               "left": 0, "right": 8, "bottom": 0, "top": 8, "near": 0.1, "far": 10},
    "cull": "none", "objects": [{"mesh": {"plane": {"size": 1}}}]})", "edge.json");
  // One triangle, model (0,0) (8,0) (0,8) = window (y down) (0,8) (8,8) (0,0):
  // edges y = 8, x = 0 and the diagonal y = x.
  shading::Mesh& mesh = scene.objects[0].mesh;
  mesh.positions = {{0, 0, 0}, {8, 0, 0}, {0, 8, 0}};
  mesh.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  mesh.indices = {0, 1, 2};
  scene.objects[0].worldFromModel = glm::mat4(1.0f);
  const std::size_t n = 64;
  std::vector<float> color(4 * n, 0.5f);
  std::vector<std::uint32_t> a(n, compare::kNoId), b(n, compare::kNoId);
  a[2 * 8 + 5] = 0;  // pixel (5, 2), centre (5.5, 2.5): 3/sqrt(2) from the diagonal, farther from the others
  b[0] = 0;          // pixel (0, 0), centre (0.5, 0.5): on the diagonal
  a[63] = b[63] = 0;
  const CrossCheck strict = crossCheck(scene, color, a, color, b, 1.0 / 256.0);
  EXPECT_EQ(strict.coverageChecked, 2u);
  EXPECT_EQ(strict.coverageFar, 1u);
  EXPECT_NEAR(strict.maxCoverageEdgeDistance, 3.0 / std::sqrt(2.0), 1e-6);
  EXPECT_EQ(crossCheck(scene, color, a, color, b, 2.2).coverageFar, 0u);
  EXPECT_EQ(strict.ids.sameTriangle, 1u);
  EXPECT_EQ(strict.ids.onlyA.count, 1u);
  EXPECT_EQ(strict.ids.onlyB.count, 1u);
  EXPECT_EQ(strict.color.comparedPixels, 1u);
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
