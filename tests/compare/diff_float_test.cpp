// `tessera diff` in-process on float files written here: the float tests
// (float:, relative:, ulp:) on depth images where the 8-bit threshold sees
// nothing, their summary, JSON and heat map; the depth-tie-aware ID compare
// (--depth, --tie-depth, --ties) on a planted tie; and their usage errors.
// Every expected figure is worked out in the comments.
#include <bit>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "compare/diff_command.h"
#include "tests/support/contains.h"
#include "tests/support/in_process.h"
#include "tests/support/temp_dir.h"

namespace tessera::compare {
namespace {

namespace fs = std::filesystem;
using tessera::testing::contains;
using tessera::testing::TempDir;

void writeFile(const fs::path& file, int w, int h, std::vector<std::string> names, OIIO::TypeDesc type,
               const void* data) {
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(file.string());
  ASSERT_TRUE(out) << OIIO::geterror();
  OIIO::ImageSpec spec(w, h, int(names.size()), type);
  spec.channelnames = std::move(names);
  ASSERT_TRUE(out->open(file.string(), spec)) << out->geterror();
  ASSERT_TRUE(out->write_image(type, data)) << out->geterror();
  ASSERT_TRUE(out->close());
}
void writeDepth(const fs::path& file, int w, int h, const std::vector<float>& z) {
  writeFile(file, w, h, {"Z"}, OIIO::TypeDesc::FLOAT, z.data());
}
void writeIds(const fs::path& file, int w, int h, const std::vector<std::uint32_t>& ids) {
  writeFile(file, w, h, {"id"}, OIIO::TypeDesc::UINT32, ids.data());
}

float plusUlps(float x, int n) { return std::bit_cast<float>(std::bit_cast<std::uint32_t>(x) + std::uint32_t(n)); }

using DiffRun = tessera::testing::CommandResult;
DiffRun diff(const std::vector<std::string>& args) { return tessera::testing::runInProcess(runDiff, args); }

nlohmann::json readJson(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

std::vector<int> heatPixel(const fs::path& map, int x, int y, int width) {
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(map.string());
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {};
  std::vector<std::uint8_t> px(std::size_t(in->spec().width * in->spec().height * 3));
  EXPECT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data()));
  const std::size_t i = (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3;
  return {px[i], px[i + 1], px[i + 2]};
}

// 4x2 depth: A all 0.8 (in [0.5, 1): floats 2^-24 apart); B the same but
// (1, 0) 15 floats up and (3, 1) one float up. Every value is 204 as an
// 8-bit level (0.8f * 255 = 204.000003, 15 floats up 204.00023), so
// threshold:0 passes.
struct DepthPair : ::testing::Test {
  TempDir dir{"diff_float"};
  std::string a = (dir / "a_z.exr").string(), b = (dir / "b_z.exr").string();
  void SetUp() override {
    std::vector<float> za(8, 0.8f), zb = za;
    zb[1] = plusUlps(0.8f, 15);
    zb[7] = plusUlps(0.8f, 1);
    writeDepth(a, 4, 2, za);
    writeDepth(b, 4, 2, zb);
  }
};

TEST_F(DepthPair, EightBitThresholdSeesNothingTheFloatTestsSeeEveryUlp) {
  const DiffRun t = diff({a, b, "--test", "threshold:0"});
  EXPECT_EQ(t.status, kDiffPass) << t.out << t.err;
  EXPECT_TRUE(contains(t.out, "note: threshold:0 compares 8-bit levels")) << t.out;
  EXPECT_EQ(diff({a, b, "--test", "exact"}).status, kDiffFail);
  EXPECT_EQ(diff({a, b, "--test", "ulp:15"}).status, kDiffPass);
  EXPECT_EQ(diff({a, b, "--test", "ulp:14"}).status, kDiffFail);
  EXPECT_EQ(diff({a, b, "--test", "float:0"}).status, kDiffFail);
  // 15 floats of 2^-24: 15/16777216 = 8.94069671630859375e-07, representable in decimal exactly.
  EXPECT_EQ(diff({a, b, "--test", "float:15/16777216"}).status, kDiffPass);
  EXPECT_EQ(diff({a, b, "--test", "float:14/16777216"}).status, kDiffFail);
  // Relative: 8.94e-7 / 0.8000009 = 1.1176e-6.
  EXPECT_EQ(diff({a, b, "--test", "relative:1.2e-6"}).status, kDiffPass);
  EXPECT_EQ(diff({a, b, "--test", "relative:1.1e-6"}).status, kDiffFail);
  const DiffRun u = diff({a, b, "--test", "ulp:0"});
  EXPECT_FALSE(contains(u.out, "note:")) << u.out;
  EXPECT_TRUE(contains(u.out, "test ulp:0 (dEQP floatUlpThresholdCompare: every channel within 0 ULP(s)")) << u.out;
  EXPECT_TRUE(contains(u.out, "2 pixel(s) fail (25%), the first at (1, 0); max ULP distance 15 at (1, 0), channel Z"))
      << u.out;
}

TEST_F(DepthPair, JsonReportsTheMaximumAndTheFailingPixels) {
  const fs::path json = dir / "u.json";
  ASSERT_EQ(diff({a, b, "--test", "ulp:1", "--json", json.string()}).status, kDiffFail);
  const nlohmann::json j = readJson(json);
  EXPECT_EQ(j["channels"], nlohmann::json::array({"Z"}));
  EXPECT_EQ(j["test"]["spec"], "ulp:1");
  EXPECT_EQ(j["test"]["failing_pixels"], 1);  // (1, 0); (3, 1) is exactly 1 ULP off
  EXPECT_EQ(j["test"]["first_failing"]["x"], 1);
  EXPECT_EQ(j["test"]["threshold"], nlohmann::json::array({1}));
  EXPECT_EQ(j["test"]["max_ulp"], 15);
  EXPECT_EQ(j["test"]["max_ulp_per_channel"]["Z"], 15);
  EXPECT_EQ(j["test"]["worst"]["x"], 1);
  EXPECT_EQ(j["test"]["worst"]["y"], 0);
  EXPECT_EQ(j["test"]["worst"]["b"][0].get<float>(), plusUlps(0.8f, 15));
  EXPECT_EQ(j["passed"], false);
  ASSERT_EQ(diff({a, b, "--test", "float:1e-6", "--json", json.string()}).status, kDiffPass);
  const nlohmann::json f = readJson(json);
  EXPECT_EQ(f["test"]["failing_pixels"], 0);
  EXPECT_EQ(f["test"]["max_abs_error"].get<double>(), 15.0 / 16777216);
  ASSERT_EQ(diff({a, b, "--test", "relative:1", "--json", json.string()}).status, kDiffPass);
  EXPECT_EQ(readJson(json)["test"]["max_relative_error"].get<double>(),
            (15.0 / 16777216) / double(plusUlps(0.8f, 15)));
}

// The float tests' heat map ramps ULPs: 15 at 1/4 (viridis's second stop),
// 1 at 1/16 (a quarter of the way from the first stop #440154 to the second
// #3b528b: 65.75, 21.25, 97.75); failing pixels red; equal grey 16 + 48 * 0.8.
TEST_F(DepthPair, HeatMapRampsUlps) {
  const fs::path map = dir / "map.png";
  ASSERT_EQ(diff({a, b, "--test", "ulp:15", "--diff-image", map.string()}).status, kDiffPass);
  EXPECT_EQ(heatPixel(map, 1, 0, 4), (std::vector<int>{59, 82, 139}));
  EXPECT_EQ(heatPixel(map, 3, 1, 4), (std::vector<int>{66, 21, 98}));
  EXPECT_EQ(heatPixel(map, 0, 0, 4), (std::vector<int>{54, 54, 54}));  // 54.4
  ASSERT_EQ(diff({a, b, "--test", "ulp:14", "--diff-image", map.string()}).status, kDiffFail);
  EXPECT_EQ(heatPixel(map, 1, 0, 4), (std::vector<int>{255, 0, 0}));
}

TEST(DiffFloat, EightBitImagesCompareTheirDecodedFloats) {
  TempDir dir{"diff_float_png"};
  const std::string a = (dir / "a.png").string(), b = (dir / "b.png").string();
  const std::vector<std::uint8_t> black{0, 0}, white{0, 255};
  writeFile(a, 2, 1, {"Y"}, OIIO::TypeDesc::UINT8, black.data());
  writeFile(b, 2, 1, {"Y"}, OIIO::TypeDesc::UINT8, white.data());
  EXPECT_EQ(diff({a, b, "--test", "float:1"}).status, kDiffPass);  // 0 against 255/255 = 1
  EXPECT_EQ(diff({a, b, "--test", "float:0.999"}).status, kDiffFail);
  EXPECT_EQ(diff({a, b, "--test", "relative:1"}).status, kDiffPass);  // 1 off at scale 1
  EXPECT_EQ(diff({a, b, "--test", "relative:0.5"}).status, kDiffFail);
}

TEST(DiffFloat, NanAndInfinityInOneImageOnlyFail) {
  TempDir dir{"diff_float_nan"};
  const std::string a = (dir / "a.exr").string(), b = (dir / "b.exr").string();
  const float nan = std::nanf(""), inf = INFINITY;
  writeDepth(a, 4, 1, {nan, inf, -0.0f, 0.5f});
  writeDepth(b, 4, 1, {nan, inf, 0.0f, 0.5f});
  for (const char* test : {"float:0", "relative:0", "ulp:0"}) EXPECT_EQ(diff({a, b, "--test", test}).status, kDiffPass);
  const std::string c = (dir / "c.exr").string();
  writeDepth(c, 4, 1, {0.5f, 3.4028235e38f, 0.0f, 0.5f});  // NaN against 0.5, inf against FLT_MAX
  for (const char* test : {"float:1e30", "relative:4", "ulp:4294967295"}) {
    const DiffRun r = diff({a, c, "--test", test});
    EXPECT_EQ(r.status, kDiffFail) << test;
    EXPECT_TRUE(contains(r.out, "2 pixel(s) fail (50%), the first at (0, 0)")) << r.out;
  }
}

// IDs 3x1: A 0 1 2, B 0 5 2: (1, 0) another triangle. Depth A 0.5 0.5 0.5,
// B 0.5, 0.5 + 2^-19 (32 floats of 2^-24 up), 0.5: a tie under the default
// 32 ULPs and under 2^-19 absolute, not under 31 ULPs or 1.9e-6.
struct TiePair : ::testing::Test {
  TempDir dir{"diff_ties"};
  std::string a = (dir / "a.tif").string(), b = (dir / "b.tif").string();
  std::string za = (dir / "a_z.exr").string(), zb = (dir / "b_z.exr").string();
  void SetUp() override {
    writeIds(a, 3, 1, {0, 1, 2});
    writeIds(b, 3, 1, {0, 5, 2});
    writeDepth(za, 3, 1, {0.5f, 0.5f, 0.5f});
    writeDepth(zb, 3, 1, {0.5f, 0.5f + 0.0000019073486328125f, 0.5f});
  }
  std::vector<std::string> withDepth(std::vector<std::string> extra = {}) const {
    std::vector<std::string> args{a, b, "--ids", "--depth", za, zb};
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  }
};

TEST_F(TiePair, APlantedTiePassesCountedApart) {
  EXPECT_EQ(diff({a, b}).status, kDiffFail);  // exact, as before
  const fs::path json = dir / "t.json";
  const DiffRun r = diff(withDepth({"--json", json.string()}));
  EXPECT_EQ(r.status, kDiffPass) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "  different triangle          0\n")) << r.out;
  EXPECT_TRUE(contains(r.out, "  depth tie                   1, the first at (1, 0): A 1, B 5; depth A 0.5, B "
                              "0.500001907 (32 ULP(s) apart)\n"))
      << r.out;
  EXPECT_TRUE(contains(r.out, "ties: 1 (")) << r.out;
  EXPECT_TRUE(contains(r.out, "test exact, ties pass: PASS")) << r.out;
  const nlohmann::json j = readJson(json);
  EXPECT_EQ(j["mismatching"], 1);
  EXPECT_EQ(j["failing_pixels"], 0);
  EXPECT_EQ(j["different_triangle"]["count"], 0);
  EXPECT_EQ(j["depth_ties"]["count"], 1);
  EXPECT_EQ(j["depth_ties"]["first"]["x"], 1);
  EXPECT_EQ(j["depth_ties"]["first"]["b"], 5);
  EXPECT_EQ(j["depth_ties"]["first"]["depth_a"].get<double>(), 0.5);
  EXPECT_EQ(j["depth_ties"]["first"]["depth_b"].get<double>(), 0.5 + 0.0000019073486328125);
  EXPECT_EQ(j["depth_ties"]["tolerance"]["ulps"], 32);
  EXPECT_EQ(j["depth_ties"]["max_ulps"], 32);
  EXPECT_EQ(j["depth_ties"]["max_gap"].get<double>(), 0.0000019073486328125);
  EXPECT_EQ(j["depth_ties"]["pass"], true);
  EXPECT_EQ(j["test"]["ties"], "pass");
  EXPECT_EQ(j["passed"], true);
}

TEST_F(TiePair, OutsideTheToleranceOrWithTiesFailItFails) {
  EXPECT_EQ(diff(withDepth({"--tie-depth", "31ulp"})).status, kDiffFail);
  EXPECT_EQ(diff(withDepth({"--tie-depth", "32ulp"})).status, kDiffPass);
  EXPECT_EQ(diff(withDepth({"--tie-depth", "1/524288"})).status, kDiffPass);  // 2^-19 exactly
  EXPECT_EQ(diff(withDepth({"--tie-depth", "1.9e-6"})).status, kDiffFail);   // 2^-19 = 1.907e-6
  const DiffRun f = diff(withDepth({"--tie-depth", "31ulp"}));
  EXPECT_TRUE(contains(f.out, "  different triangle          1, the first at (1, 0): A 1, B 5; depth A 0.5, B "
                              "0.500001907 (32 ULP(s) apart)\n"))
      << f.out;
  const DiffRun t = diff(withDepth({"--ties", "fail"}));
  EXPECT_EQ(t.status, kDiffFail);
  EXPECT_TRUE(contains(t.out, "they fail (--ties fail)")) << t.out;
  EXPECT_TRUE(contains(t.out, "test exact, ties fail: FAIL")) << t.out;
  EXPECT_EQ(diff(withDepth({"--ties", "pass"})).status, kDiffPass);
}

TEST_F(TiePair, HeatMapPaintsTiesYellow) {
  const fs::path map = dir / "ids.png";
  ASSERT_EQ(diff(withDepth({"--diff-image", map.string()})).status, kDiffPass);
  EXPECT_EQ(heatPixel(map, 1, 0, 3), (std::vector<int>{240, 228, 66}));
  EXPECT_EQ(heatPixel(map, 0, 0, 3), (std::vector<int>{72, 72, 72}));
}

TEST_F(TiePair, DepthFromAMultiChannelFileIsItsZ) {
  const std::string layers = (dir / "layers.exr").string(), noZ = (dir / "noz.exr").string();
  const std::vector<float> gz{0.25f, 0.5f, 0.25f, 0.5f + 0.0000019073486328125f, 0.25f, 0.5f};
  writeFile(layers, 3, 1, {"G", "Z"}, OIIO::TypeDesc::FLOAT, gz.data());
  EXPECT_EQ(diff({a, b, "--ids", "--depth", za, layers}).status, kDiffPass);
  writeFile(noZ, 3, 1, {"G", "B"}, OIIO::TypeDesc::FLOAT, gz.data());
  const DiffRun r = diff({a, b, "--ids", "--depth", za, noZ});
  EXPECT_EQ(r.status, kDiffError);
  EXPECT_TRUE(contains(r.err, noZ + ": not a depth image")) << r.err;
  const DiffRun ids = diff({a, b, "--ids", "--depth", za, a});
  EXPECT_EQ(ids.status, kDiffError);
  EXPECT_TRUE(contains(ids.err, a + ": a primitive-ID image")) << ids.err;
  const std::string small = (dir / "small.exr").string();
  writeDepth(small, 2, 1, {0.5f, 0.5f});
  const DiffRun s = diff({a, b, "--ids", "--depth", small, zb});
  EXPECT_EQ(s.status, kDiffError);
  EXPECT_TRUE(contains(s.err, small + " is 2x1")) << s.err;
}

// Depth over the pixels of one triangle in both: (1, 0), where the triangles
// differ, is left out, and the two others are equal.
TEST_F(TiePair, DepthOverTheSameTriangleMasksOutDifferentTriangles) {
  EXPECT_EQ(diff({za, zb, "--mask-ids", a, b, "--test", "ulp:31"}).status, kDiffFail);
  const fs::path json = dir / "m.json";
  const DiffRun r = diff({za, zb, "--mask-same-ids", a, b, "--test", "ulp:0", "--json", json.string()});
  EXPECT_EQ(r.status, kDiffPass) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "compared: 2 of 3 pixels (66.67%), mask: the same triangle in both " + a + " and " + b))
      << r.out;
  const nlohmann::json j = readJson(json);
  EXPECT_EQ(j["mask"]["same_ids"], nlohmann::json::array({a, b}));
  EXPECT_EQ(j["mask"]["pixels"], 2);
  EXPECT_TRUE(j["mask"]["ids"].is_null());
}

TEST_F(TiePair, UsageErrors) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{a, b, "--depth", za, zb}, "--depth breaks ties of primitive-ID images: it needs --ids"},
      {{a, b, "--ids", "--tie-depth", "4ulp"}, "--tie-depth needs --depth A_DEPTH B_DEPTH"},
      {{a, b, "--ids", "--ties", "fail"}, "--ties needs --depth A_DEPTH B_DEPTH"},
      {withDepth({"--ties", "maybe"}), "--ties: 'maybe' is neither pass nor fail"},
      {withDepth({"--tie-depth", "-1e-6"}), "--tie-depth: '-1e-6' is negative"},
      {withDepth({"--tie-depth", "xulp"}), "--tie-depth: 'x' is not an integer"},
      {withDepth({"--tie-depth", "ulp"}), "--tie-depth: '' is not an integer"},
      {withDepth({"--tie-depth", "4294967296ulp"}), "--tie-depth: 4294967296 is out of range 0..4294967295"},
      {withDepth({"--tie-depth", "1/0"}), "divides by a non-positive number"},
      {withDepth({"--tie-depth", ""}), "--tie-depth: empty value"},
      {{a, b, "--ids", "--depth", za}, "--depth needs 2 values"},
      {withDepth({"--json", za}), "--json (" + za + ") names --depth A_DEPTH"},
      {withDepth({"--test", "ulp:4"}), "primitive-ID images are compared exactly"},
      {{a, b, "--mask-same-ids", a, b}, "--mask-same-ids do not apply to primitive-ID images"},
      {{za, zb, "--mask-same-ids", a}, "--mask-same-ids needs 2 values"},
      {{za, zb, "--mask-same-ids", a, b, "--diff-image", b}, "names --mask-same-ids B_IDS"},
      {{za, zb, "--mask-same-ids", za, b}, za + ": not a primitive-ID image"},
      {{za, zb, "--test", "float:-1"}, "--test float: '-1' is negative"},
      {{za, zb, "--test", "float:x"}, "--test float: 'x' is not a number"},
      {{za, zb, "--test", "float"}, "write float:T"},
      {{za, zb, "--test", "float:1,1,1,1,1"}, "--test float: at most 4 values"},
      {{za, zb, "--test", "float:1,1"}, "2 values for 1 channel(s)"},
      {{za, zb, "--test", "relative:"}, "write relative:R"},
      {{za, zb, "--test", "relative:-0.5"}, "--test relative: '-0.5' is negative"},
      {{za, zb, "--test", "ulp:-1"}, "--test ulp: '-1' is not an integer"},
      {{za, zb, "--test", "ulp:1.5"}, "--test ulp: '1.5' is not an integer"},
      {{za, zb, "--test", "ulp:4294967296"}, "--test ulp: 4294967296 is out of range 0..4294967295"},
  };
  for (const auto& [args, message] : cases) {
    const DiffRun r = diff(args);
    EXPECT_EQ(r.status, kDiffError) << message;
    EXPECT_TRUE(r.err.starts_with("tessera diff: ")) << r.err;
    EXPECT_TRUE(contains(r.err, message)) << message << " not in: " << r.err;
  }
}

TEST(DiffFloat, ParsesTheNewSpecsAndDefaults) {
  const DiffTest f = parseDiffTest("float:1/1024,0,0,0");
  EXPECT_EQ(f.kind, DiffTest::Kind::Float);
  EXPECT_EQ(f.floatThreshold, (std::vector<double>{0.0009765625, 0, 0, 0}));
  EXPECT_TRUE(f.isFloat());
  EXPECT_EQ(parseDiffTest("relative:1e-6").floatThreshold, std::vector<double>{1e-6});
  EXPECT_EQ(parseDiffTest("ulp:4294967295").ulpThreshold, std::vector<std::uint32_t>{4294967295u});
  EXPECT_EQ(parseDiffTest("ulp:0,4").ulpThreshold, (std::vector<std::uint32_t>{0, 4}));
  EXPECT_FALSE(parseDiffTest("threshold:0").isFloat());
  EXPECT_EQ(parseTieDepth("3ulp").ulps, 3u);
  EXPECT_EQ(parseTieDepth("1/1048576").unit, DepthTolerance::Unit::Absolute);
  EXPECT_EQ(parseTieDepth("1/1048576").absolute, 0.00000095367431640625);
  const DiffOptions o = parseDiffArguments(std::vector<std::string>{"a.tif", "b.tif", "--ids"});
  EXPECT_FALSE(o.depth);
  EXPECT_EQ(o.tieDepth.unit, DepthTolerance::Unit::Ulp);  // the documented default, 32ulp
  EXPECT_EQ(o.tieDepth.ulps, 32u);
  EXPECT_FALSE(o.tiesFail);
  const DiffOptions d = parseDiffArguments(
      std::vector<std::string>{"--depth", "az.exr", "bz.exr", "a.tif", "--ties=fail", "b.tif", "--ids"});
  ASSERT_TRUE(d.depth);
  EXPECT_EQ(d.depth->first, fs::path("az.exr"));
  EXPECT_EQ(d.a, fs::path("a.tif"));
  EXPECT_EQ(d.b, fs::path("b.tif"));
  EXPECT_TRUE(d.tiesFail);
}

TEST(DiffFloat, HelpNamesTheFloatTestsAndTheTieOptions) {
  const std::string help = diffHelp();
  for (const char* word : {"float:T[,T...]", "relative:R[,R...]", "ulp:N[,N...]", "--depth A_DEPTH B_DEPTH",
                           "--tie-depth TOL", "--ties pass|fail", "floatThresholdCompare", "floatUlp-",
                           "default 32ulp", "--mask-same-ids A_IDS B_IDS"}) {
    EXPECT_TRUE(contains(help, word)) << word << " not in:\n" << help;
  }
}

}  // namespace
}  // namespace tessera::compare
