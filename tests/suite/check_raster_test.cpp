// check_raster_test.cpp — the scene-level rasterization check
// (reference/raster_triangles.h + compare/raster_verify.h) on Tessera's own
// output, and `tessera suite check-raster`: Tessera's 8-bit IDs pass strict
// at 8 bits; Tessera at --subpixel-bits 4 passes the weak check at 4 bits on
// corpus scenes whose exact IDs (`tessera diff --ids`) differ from the 8-bit
// reference; a drawing shifted by a pixel fails; depth that empties pixels
// (func never) is handled; a folded silhouette edge asks for no pixel
// beyond it; the command's outputs and usage errors.
#include "suite/check_raster_command.h"
#include "suite/export_command.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "compare/image_compare.h"
#include "compare/image_files.h"
#include "compare/raster_verify.h"
#include "image/image_io.h"
#include "raster/framebuffer.h"
#include "raster/renderer.h"
#include "reference/raster_triangles.h"
#include "scenes/render.h"
#include "scenes/scene_file.h"
#include "suite/corpus.h"
#include "suite/random_scenes.h"
#include "tests/support/cli_process.h"
#include "tests/support/in_process.h"
#include "tests/support/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using tessera::compare::RasterVerifyMode;
using tessera::compare::RasterVerifyResult;
using tessera::testing::readWholeFile;
using tessera::testing::runInProcess;
using tessera::testing::TempDir;

constexpr int kWidth = 96, kHeight = 72;

// The corpus tests these checks use: a mesh scene, culling with a mirrored
// transform, a depth convention, overlapping layers, random scenes.
const std::vector<std::string>& checkedTests() {
  static const std::vector<std::string> names = {
      "scene.multi_object", "raster.cull.back.mirrored", "depth.zero_one.reversed.multi_object",
      "depth.minus_one_one.standard.layers_back_to_front", "random.s42.0001", "random.s42.0002"};
  return names;
}

tessera::scenes::Scene corpusScene(const std::string& name) {
  static const std::vector<tessera::suite::TestSpec> corpus = tessera::suite::builtinCorpus({.generate = 4});
  const auto it = std::find_if(corpus.begin(), corpus.end(), [&](const auto& t) { return t.name == name; });
  if (it == corpus.end()) throw std::runtime_error("no corpus test " + name);
  tessera::scenes::Scene scene = tessera::scenes::parseScene(it->sceneJson, name + ".json");
  tessera::scenes::setImageSize(scene, kWidth, kHeight);
  tessera::scenes::prepareObjects(scene);
  return scene;
}

tessera::compare::IdImage renderIds(const tessera::scenes::Scene& scene, int subpixelBits) {
  tessera::raster::Renderer renderer({.threads = 2, .subpixelBits = subpixelBits});
  tessera::raster::Framebuffer fb(scene.image.width, scene.image.height, tessera::raster::PrimitiveIdPlane::Yes);
  tessera::scenes::renderScene(scene, renderer, fb);
  return {fb.width(), fb.height(), fb.primitiveIds()};
}

RasterVerifyResult check(const tessera::scenes::Scene& scene, const tessera::compare::IdImage& ids, int bits,
                         RasterVerifyMode mode) {
  const auto triangles = tessera::reference::sceneRasterTriangles(scene, bits);
  return tessera::compare::verifyRasterization(triangles.triangles, tessera::compare::drawnMask(ids), bits, mode);
}

std::string counts(const RasterVerifyResult& r) {
  return std::to_string(r.missing) + " missing, " + std::to_string(r.unexpected) + " unexpected, " +
         std::to_string(r.fullPixels) + " full, " + std::to_string(r.partialPixels) + " partial";
}

TEST(CheckRaster, TesseraAtEightBitsPassesStrictAtEight) {
  for (const std::string& name : checkedTests()) {
    const tessera::scenes::Scene scene = corpusScene(name);
    const RasterVerifyResult r = check(scene, renderIds(scene, 8), 8, RasterVerifyMode::Strict);
    EXPECT_TRUE(r.passed) << name << ": " << counts(r);
    EXPECT_GT(r.fullPixels, 50u) << name;  // the scene covers something: the check means something
    EXPECT_GT(r.sharedEdgePixels + r.partialPixels, 0u) << name;
  }
}

// The requirement: at 4 bits Tessera's IDs are not the 8-bit
// reference's (the exact compare fails) and pass dEQP's weak check at 4 bits.
TEST(CheckRaster, TesseraAtFourBitsPassesWeakAtFourWhereExactIdsDiffer) {
  int differing = 0, failingAtEight = 0;
  for (const std::string& name : checkedTests()) {
    const tessera::scenes::Scene scene = corpusScene(name);
    const tessera::compare::IdImage at4 = renderIds(scene, 4), at8 = renderIds(scene, 8);
    const tessera::compare::IdCompareResult exact = tessera::compare::compareIds(at8, at4);
    differing += exact.mismatching() > 0;
    const RasterVerifyResult weak = check(scene, at4, 4, RasterVerifyMode::Weak);
    EXPECT_TRUE(weak.passed) << name << ": " << counts(weak);
    // The 8-bit IDs pass the 4-bit check too (a finer grid's vertex lies
    // between the 4-bit floor and ceiling).
    EXPECT_TRUE(check(scene, at8, 4, RasterVerifyMode::Weak).passed) << name;
    // The check depends on the grid it is told: the 4-bit drawing is not
    // one an 8-bit GPU may make, and strict at 8 bits catches that somewhere.
    failingAtEight += !check(scene, at4, 8, RasterVerifyMode::Strict).passed;
  }
  EXPECT_GE(differing, 3) << "the 4-bit grid changed too few scenes' IDs to show anything";
  EXPECT_GE(failingAtEight, 1);
}

// A wrong pixel-centre convention (everything one pixel to the right) fails
// even the weak check at the coarsest grid, on scenes of large triangles
// (where the triangles are about a pixel, 4 bits leave nearly every pixel
// PARTIAL: random.s42.0001 has 1 FULL pixel at 96 x 72).
TEST(CheckRaster, ADrawingShiftedByOnePixelFails) {
  for (const char* name : {"scene.multi_object", "depth.minus_one_one.standard.layers_back_to_front"}) {
    const tessera::scenes::Scene scene = corpusScene(name);
    tessera::compare::IdImage ids = renderIds(scene, 8);
    for (int y = 0; y < ids.height; ++y) {
      std::uint32_t* row = ids.ids.data() + std::size_t(y) * std::size_t(ids.width);
      std::rotate(row, row + ids.width - 1, row + ids.width);
      row[0] = tessera::compare::kNoId;
    }
    const RasterVerifyResult r = check(scene, ids, 4, RasterVerifyMode::Weak);
    EXPECT_FALSE(r.passed) << name;
    EXPECT_GT(r.missing, 0u) << name;
    EXPECT_GT(r.unexpected, 0u) << name;
  }
}

// Depth func never: Tessera draws nothing; nothing is required, so that
// passes, and drawing the geometry anyway is unexpected.
TEST(CheckRaster, DepthThatEmptiesPixelsIsNotRequired) {
  const tessera::scenes::Scene scene = corpusScene("depth.func.never");
  const tessera::compare::IdImage none = renderIds(scene, 8);
  ASSERT_TRUE(std::all_of(none.ids.begin(), none.ids.end(), [](std::uint32_t id) { return id == tessera::compare::kNoId; }));
  const auto triangles = tessera::reference::sceneRasterTriangles(scene, 8);
  EXPECT_GT(triangles.depthLeftOut, 0u);
  EXPECT_TRUE(triangles.triangles.empty());
  EXPECT_TRUE(check(scene, none, 8, RasterVerifyMode::Strict).passed);
  tessera::scenes::Scene always = scene;
  always.raster.depth.func = tessera::raster::DepthFunc::Always;
  const tessera::compare::IdImage drawn = renderIds(always, 8);
  const RasterVerifyResult r = check(scene, drawn, 8, RasterVerifyMode::Weak);
  EXPECT_FALSE(r.passed);
  EXPECT_GT(r.unexpected, 100u);
  EXPECT_TRUE(check(always, drawn, 8, RasterVerifyMode::Strict).passed);
}

// random.s42.0012 at its corpus size, 192 x 144: a cube drawn with culling
// off, whose front and back faces meet at silhouette edges. The centre of
// pixel (171, 138) lies 4.2e-4 px beyond the edge that triangles 1737 and
// 1738 share, both lying on its other side (Tessera's snapped edge value
// there is -4585 in each, in 1/256 px units with |(a, b)| = 24408), so
// neither covers it and Tessera leaves it empty; the centre of (170, 137)
// lies 1.16 px inside both, where Tessera (as lavapipe and llvmpipe) draws
// the nearer, 1738. The verifier must leave (171, 138)
// PARTIAL: counting that folded edge as shared made it, and 3 more such
// pixels, FULL and missing.
TEST(CheckRaster, AFoldedSilhouetteEdgeIsNotRequiredBeyondIt) {
  tessera::scenes::Scene scene =
      tessera::scenes::parseScene(tessera::suite::randomSceneJson(42, 12), "random.s42.0012.json");
  ASSERT_EQ(scene.image.width, 192);
  ASSERT_EQ(scene.image.height, 144);
  tessera::scenes::prepareObjects(scene);
  const tessera::compare::IdImage ids = renderIds(scene, 8);
  EXPECT_EQ(ids.ids[138 * 192 + 171], tessera::compare::kNoId);
  EXPECT_EQ(ids.ids[137 * 192 + 170], 1738u);
  const RasterVerifyResult r = check(scene, ids, 8, RasterVerifyMode::Strict);
  EXPECT_TRUE(r.passed) << counts(r);
  EXPECT_EQ(r.coverage[138 * 192 + 171], tessera::compare::Coverage::Partial);
}

// Culling at the candidate's grid: back faces are left out (the mirrored
// cull test draws only its front faces), and drawing the culled side fails.
TEST(CheckRaster, CulledTrianglesMayNotBeDrawn) {
  const tessera::scenes::Scene scene = corpusScene("raster.cull.back.plain");
  const auto triangles = tessera::reference::sceneRasterTriangles(scene, 8);
  EXPECT_GT(triangles.culled, 0u);
  tessera::scenes::Scene front = scene;
  front.raster.cull = tessera::raster::CullMode::Front;
  const RasterVerifyResult r = check(scene, renderIds(front, 8), 8, RasterVerifyMode::Weak);
  EXPECT_FALSE(r.passed) << counts(r);
}

// --- The command ------------------------------------------------------------

tessera::testing::CommandResult suite(std::vector<std::string> args) {
  return runInProcess(tessera::suite::runSuiteCommand, args);
}

// An ID image as `tessera render --primitive-ids` writes it.
void writeIds(const fs::path& file, const tessera::compare::IdImage& ids) {
  tessera::raster::Framebuffer fb(ids.width, ids.height, tessera::raster::PrimitiveIdPlane::Yes);
  for (int y = 0; y < ids.height; ++y) {
    for (int x = 0; x < ids.width; ++x) fb.primitiveId(x, y) = ids.at(x, y);
  }
  tessera::image::writePrimitiveIds(fb, file);
}

// Writes a corpus test's scene into `dir` as scene.json.
fs::path writeScene(const TempDir& dir, const std::string& name) {
  static const std::vector<tessera::suite::TestSpec> corpus = tessera::suite::builtinCorpus({.generate = 4});
  const auto it = std::find_if(corpus.begin(), corpus.end(), [&](const auto& t) { return t.name == name; });
  const fs::path scene = dir / "scene.json";
  std::ofstream(scene) << it->sceneJson;
  return scene;
}

TEST(CheckRasterCommand, EndToEndAgainstTheBinary) {
  TempDir tmp("check_raster_cli");
  const fs::path scene = writeScene(tmp, "scene.multi_object");
  const std::string size = std::to_string(kWidth) + "x" + std::to_string(kHeight);
  for (const char* bits : {"4", "8"}) {
    const auto r = tessera::testing::runCli(tmp, {"render", scene.string(), "-o", (tmp / "c.png").string(), "--size", size,
                                                  "--subpixel-bits", bits, "--primitive-ids",
                                                  (tmp / ("ids" + std::string(bits) + ".exr")).string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  // The exact compare fails on the 4-bit IDs ...
  const auto diff = tessera::testing::runCli(tmp, {"diff", (tmp / "ids8.exr").string(), (tmp / "ids4.exr").string(), "--ids"});
  EXPECT_EQ(diff.exitCode, 1) << diff.out << diff.err;
  // ... and the weak check at 4 bits passes them, with its JSON and picture.
  const auto ok = tessera::testing::runCli(
      tmp, {"suite", "check-raster", scene.string(), (tmp / "ids4.exr").string(), "--subpixel-bits", "4", "--mode",
            "weak", "--json", (tmp / "r.json").string(), "--error-image", (tmp / "e.png").string()});
  EXPECT_EQ(ok.exitCode, 0) << ok.out << ok.err;
  EXPECT_NE(ok.out.find("PASS (weak, 4 subpixel bits)"), std::string::npos) << ok.out;
  const auto json = nlohmann::ordered_json::parse(readWholeFile(tmp / "r.json"));
  EXPECT_EQ(json["passed"], true);
  EXPECT_EQ(json["subpixel_bits"], 4);
  EXPECT_EQ(json["mode"], "weak");
  EXPECT_EQ(json["size"], nlohmann::ordered_json::array({kWidth, kHeight}));
  EXPECT_LE(json["missing"].get<int>() + json["unexpected"].get<int>(), 10);
  EXPECT_GT(json["full_pixels"].get<int>(), 200);
  EXPECT_EQ(json["failing"].size(), json["failing_total"].get<std::size_t>());
  const tessera::compare::ImageFile picture = tessera::compare::readImageFile(tmp / "e.png");
  EXPECT_EQ(picture.color.width, kWidth);
  EXPECT_EQ(picture.color.height, kHeight);
}

TEST(CheckRasterCommand, FailsWithExitOneAndListsThePixels) {
  TempDir tmp("check_raster_fail");
  const fs::path scene = writeScene(tmp, "scene.multi_object");
  const tessera::scenes::Scene parsed = corpusScene("scene.multi_object");
  tessera::compare::IdImage ids = renderIds(parsed, 8);
  // One pixel FULL in the reference left undrawn: the first in row-major order.
  const RasterVerifyResult exact = check(parsed, ids, 8, RasterVerifyMode::Strict);
  const auto full = std::find(exact.coverage.begin(), exact.coverage.end(), tessera::compare::Coverage::Full);
  ASSERT_NE(full, exact.coverage.end());
  const std::size_t hole = std::size_t(full - exact.coverage.begin());
  ids.ids[hole] = tessera::compare::kNoId;
  const fs::path idFile = tmp / "ids.exr";
  writeIds(idFile, ids);
  const auto r = suite({"check-raster", scene.string(), idFile.string(), "--subpixel-bits", "8", "--json", "-"});
  EXPECT_EQ(r.status, 1) << r.err;
  const auto json = nlohmann::ordered_json::parse(r.out);
  EXPECT_EQ(json["passed"], false);
  EXPECT_EQ(json["missing"], 1);
  EXPECT_EQ(json["failing"][0], nlohmann::ordered_json::array({int(hole % kWidth), int(hole / kWidth), "missing"}));
  EXPECT_NE(r.err.find("FAIL (strict, 8 subpixel bits): 1 missing"), std::string::npos) << r.err;
}

TEST(CheckRasterCommand, UsageAndInputErrorsExitTwo) {
  TempDir tmp("check_raster_usage");
  const fs::path scene = writeScene(tmp, "scene.multi_object");
  const fs::path idFile = tmp / "ids.exr";
  writeIds(idFile, renderIds(corpusScene("scene.multi_object"), 8));
  const std::string s = scene.string(), i = idFile.string();
  const struct {
    std::vector<std::string> args;
    std::string message;
  } cases[] = {
      {{"check-raster", s, i, "--subpixel-bits", "17"}, "--subpixel-bits"},
      {{"check-raster", s, i, "--subpixel-bits", "x"}, "--subpixel-bits"},
      {{"check-raster", s, i, "--mode", "lenient"}, "--mode: 'lenient' is not strict or weak"},
      {{"check-raster", s}, "CANDIDATE_IDS"},
      {{"check-raster", s, i, "--size", "64x48"}, "--size is 64x48"},
      {{"check-raster", s, (tmp / "absent.exr").string()}, "absent.exr"},
      {{"check-raster", (tmp / "absent.json").string(), i}, "absent.json"},
      {{"check-raster", s, i, "--json", s}, "SCENE.json"},
  };
  for (const auto& c : cases) {
    const auto r = suite(c.args);
    EXPECT_EQ(r.status, 2) << c.args.back() << ": " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("tessera suite check-raster: "), std::string::npos) << r.err;
  }
  const auto help = suite({"check-raster", "--help"});
  EXPECT_EQ(help.status, 0);
  for (const char* option : {"--size", "--subpixel-bits", "--mode", "--json", "--error-image"}) {
    EXPECT_NE(help.out.find(option), std::string::npos) << option;
  }
  EXPECT_NE(suite({"--help"}).out.find("check-raster"), std::string::npos);
}

}  // namespace
