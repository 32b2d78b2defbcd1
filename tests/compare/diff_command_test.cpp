// compare/diff_command: `tessera diff` run in-process on small files written
// here, whose differences are known: exit statuses, the summary, the JSON
// keys and values, the heat map's pixels, and the errors. The option
// parsing is in diff_arguments_test.cpp.
#include "compare/diff_command.h"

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

#include "tests/support/contains.h"
#include "tests/support/in_process.h"
#include "tests/support/temp_dir.h"

namespace tessera::compare {
namespace {

namespace fs = std::filesystem;
using tessera::testing::contains;
using tessera::testing::TempDir;
using tessera::testing::readWholeFile;

void writePixels(const fs::path& file, int w, int h, int channels, OIIO::TypeDesc type, const void* data) {
  std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(file.string());
  ASSERT_TRUE(out) << OIIO::geterror();
  OIIO::ImageSpec spec(w, h, channels, type);
  spec.attribute("oiio:UnassociatedAlpha", 1);  // store colour as given, never divided by alpha
  ASSERT_TRUE(out->open(file.string(), spec)) << out->geterror();
  ASSERT_TRUE(out->write_image(type, data)) << out->geterror();
  ASSERT_TRUE(out->close());
}

void writeBytes(const fs::path& file, int w, int h, int channels, const std::vector<std::uint8_t>& bytes) {
  writePixels(file, w, h, channels, OIIO::TypeDesc::UINT8, bytes.data());
}
void writeFloats(const fs::path& file, int w, int h, int channels, const std::vector<float>& values) {
  writePixels(file, w, h, channels, OIIO::TypeDesc::FLOAT, values.data());
}
void writeIds(const fs::path& file, int w, int h, const std::vector<std::uint32_t>& ids) {
  writePixels(file, w, h, 1, OIIO::TypeDesc::UINT32, ids.data());
}

// `tessera diff ARGS...` in this process: its exit status and what it printed.
using DiffRun = tessera::testing::CommandResult;

DiffRun diff(const std::vector<std::string>& args) { return tessera::testing::runInProcess(runDiff, args); }

nlohmann::json readJson(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

constexpr std::uint32_t kNone = 0xFFFFFFFFu;

// 4x4 grey PNGs: A all 100; B the same but (2, 1) = 110 and (0, 3) = 103.
struct GreyPair : ::testing::Test {
  TempDir dir{"diff_command"};
  std::string a = (dir / "a.png").string(), b = (dir / "b.png").string();
  void SetUp() override {
    std::vector<std::uint8_t> pa(16, 100), pb = pa;
    pb[1 * 4 + 2] = 110;
    pb[3 * 4 + 0] = 103;
    writeBytes(a, 4, 4, 1, pa);
    writeBytes(b, 4, 4, 1, pb);
  }
};

TEST_F(GreyPair, IdenticalImagesPass) {
  const DiffRun r = diff({a, a});
  EXPECT_EQ(r.status, kDiffPass) << r.err;
  EXPECT_TRUE(contains(r.out, "no difference")) << r.out;
  EXPECT_TRUE(contains(r.out, ": PASS")) << r.out;
  EXPECT_EQ(r.err, "");
}

TEST_F(GreyPair, ExitStatusFollowsTheChosenTest) {
  EXPECT_EQ(diff({a, b}).status, kDiffFail);  // the default, threshold:1
  EXPECT_EQ(diff({a, b, "--test", "threshold:9"}).status, kDiffFail);
  EXPECT_EQ(diff({a, b, "--test", "threshold:10"}).status, kDiffPass);
  EXPECT_EQ(diff({a, b, "--test=exact"}).status, kDiffFail);
  // Overall RMSE = sqrt((10^2 + 3^2) / 16) / 255 -> PSNR = 20 log10(255 / sqrt(109 / 16)) = 39.80 dB.
  EXPECT_EQ(diff({a, b, "--test", "psnr:39.79"}).status, kDiffPass);
  EXPECT_EQ(diff({a, b, "--test", "psnr:39.81"}).status, kDiffFail);
  // B's 110 matches nothing in A within 3 levels, however far one looks.
  EXPECT_EQ(diff({a, b, "--test", "deviation:3,2"}).status, kDiffFail);
  EXPECT_EQ(diff({a, b, "--test", "deviation:10,0"}).status, kDiffPass);
}

TEST_F(GreyPair, JsonKeysAndValues) {
  const fs::path json = dir / "r.json";
  const DiffRun r = diff({a, b, "--json", json.string(), "--threshold", "0,1/255,3/255"});
  ASSERT_EQ(r.status, kDiffFail) << r.err;
  const nlohmann::json j = readJson(json);
  EXPECT_EQ(j["kind"], "color");
  EXPECT_EQ(j["a"], a);
  EXPECT_EQ(j["width"], 4);
  EXPECT_EQ(j["height"], 4);
  EXPECT_EQ(j["channels"], nlohmann::json::array({"Y"}));
  EXPECT_EQ(j["stored_types"]["a"], "uint8");
  EXPECT_EQ(j["compared_pixels"], 16);
  EXPECT_EQ(j["mask"]["pixels"], 16);
  EXPECT_EQ(j["mask"]["alpha"], false);
  EXPECT_TRUE(j["mask"]["ids"].is_null());
  const double level = 1.0 / 255;
  EXPECT_NEAR(j["overall"]["max_abs"].get<double>(), 10 * level, 1e-7);
  EXPECT_NEAR(j["overall"]["mean_abs"].get<double>(), 13 * level / 16, 1e-8);
  EXPECT_NEAR(j["overall"]["rmse"].get<double>(), std::sqrt(109.0 / 16) * level, 1e-8);
  EXPECT_NEAR(j["overall"]["psnr"].get<double>(), 20 * std::log10(255 / std::sqrt(109.0 / 16)), 1e-4);
  EXPECT_EQ(j["overall"]["worst"]["x"], 2);
  EXPECT_EQ(j["overall"]["worst"]["y"], 1);
  EXPECT_EQ(j["overall"]["worst"]["channel"], "Y");
  EXPECT_NEAR(j["overall"]["worst"]["a"][0].get<double>(), 100 * level, 1e-7);  // 8-bit read as byte / 255
  EXPECT_NEAR(j["overall"]["worst"]["b"][0].get<double>(), 110 * level, 1e-7);
  EXPECT_EQ(j["per_channel"]["Y"]["worst"]["x"], 2);
  ASSERT_EQ(j["over_threshold"].size(), 3u);
  EXPECT_EQ(j["over_threshold"][0]["pixels"], 2);  // more than 0
  EXPECT_EQ(j["over_threshold"][1]["text"], "1/255");
  EXPECT_EQ(j["over_threshold"][1]["pixels"], 2);  // more than 1 level
  EXPECT_EQ(j["over_threshold"][2]["pixels"], 1);  // more than 3 levels: 3 is not more than 3
  EXPECT_DOUBLE_EQ(j["over_threshold"][2]["share"].get<double>(), 1.0 / 16);
  EXPECT_EQ(j["test"]["spec"], "threshold:1");
  EXPECT_EQ(j["test"]["failing_pixels"], 2);
  EXPECT_EQ(j["test"]["first_failing"]["x"], 2);
  EXPECT_EQ(j["test"]["first_failing"]["y"], 1);
  EXPECT_EQ(j["test"]["threshold"], nlohmann::json::array({1}));
  EXPECT_EQ(j["passed"], false);
  EXPECT_EQ(j["test"]["passed"], false);
}

TEST_F(GreyPair, IdenticalImagesGiveNullPsnrInJson) {
  const DiffRun r = diff({a, a, "--json", "-"});
  ASSERT_EQ(r.status, kDiffPass);
  const nlohmann::json j = nlohmann::json::parse(r.out);  // stdout holds only the JSON
  EXPECT_TRUE(j["overall"]["psnr"].is_null());
  EXPECT_TRUE(j["overall"]["worst"].is_null());
  EXPECT_EQ(j["passed"], true);
  EXPECT_TRUE(contains(r.err, "no difference")) << r.err;  // the summary moved to stderr
}

TEST_F(GreyPair, SummaryNamesTheWorstPixelAndTheTest) {
  const DiffRun r = diff({a, b});
  EXPECT_TRUE(contains(r.out, "worst pixel (2, 1)")) << r.out;
  EXPECT_TRUE(contains(r.out, "A = (0.392157)")) << r.out;  // 100/255
  EXPECT_TRUE(contains(r.out, "B = (0.431373)")) << r.out;  // 110/255
  EXPECT_TRUE(contains(r.out, "test threshold:1 (dEQP intThresholdCompare")) << r.out;
  EXPECT_TRUE(contains(r.out, "2 pixel(s) fail (12.5%), the first at (2, 1)")) << r.out;
}

TEST_F(GreyPair, HeatMapPixelsAtKnownPositions) {
  const fs::path map = dir / "map.png";
  ASSERT_EQ(diff({a, b, "--test", "threshold:3", "--diff-image", map.string()}).status, kDiffFail);
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(map.string());
  ASSERT_TRUE(in) << OIIO::geterror();
  ASSERT_EQ(in->spec().width, 4);
  ASSERT_EQ(in->spec().nchannels, 3);
  std::vector<std::uint8_t> px(4 * 4 * 3);
  ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data()));
  auto at = [&](int x, int y) {
    const std::size_t i = (std::size_t(y) * 4 + std::size_t(x)) * 3;
    return std::vector<int>{px[i], px[i + 1], px[i + 2]};
  };
  EXPECT_EQ(at(2, 1), (std::vector<int>{255, 0, 0}));  // 10 levels fail threshold:3: red
  // (0, 3) is 3 levels off and passes: log2(1 + 3) / 8 = 2/8 up the ramp, viridis's second stop.
  EXPECT_EQ(at(0, 3), (std::vector<int>{59, 82, 139}));
  // Equal: grey 16 + 48 * 100/255 = 34.8.
  EXPECT_EQ(at(1, 1), (std::vector<int>{35, 35, 35}));
}

TEST_F(GreyPair, SizeMismatchIsAnErrorNamingBothFilesAndSizes) {
  const std::string big = (dir / "big.png").string();
  writeBytes(big, 5, 4, 1, std::vector<std::uint8_t>(20, 100));
  const DiffRun r = diff({a, big});
  EXPECT_EQ(r.status, kDiffError);
  EXPECT_EQ(r.err, "tessera diff: " + a + " is 4x4 but " + big + " is 5x4: the images must have the same size\n");
}

TEST_F(GreyPair, UnreadableFilesAreErrorsNamingTheFile) {
  const std::string missing = (dir / "missing.png").string();
  DiffRun r = diff({a, missing});
  EXPECT_EQ(r.status, kDiffError);
  EXPECT_TRUE(r.err.starts_with("tessera diff: " + missing + ": ")) << r.err;
  const std::string garbage = (dir / "garbage.png").string();
  std::ofstream(garbage) << "not an image";
  r = diff({garbage, a});
  EXPECT_EQ(r.status, kDiffError);
  EXPECT_TRUE(r.err.starts_with("tessera diff: " + garbage + ": cannot read image")) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST_F(GreyPair, UnwritableJsonIsAnError) {
  const DiffRun r = diff({a, a, "--json", (dir / "no" / "such" / "dir.json").string()});
  EXPECT_EQ(r.status, kDiffError);
  EXPECT_TRUE(contains(r.err, "dir.json: directory ")) << r.err;
  EXPECT_TRUE(contains(r.err, "does not exist")) << r.err;
}

// An output naming an input (however spelt: a symlink counts) or the other
// output is a usage error, and nothing is written: the inputs keep their
// bytes and no other file appears.
TEST_F(GreyPair, AnOutputNamingAnInputOrTheOtherOutputWritesNothing) {
  const std::string bytesA = readWholeFile(a), bytesB = readWholeFile(b);
  fs::create_symlink(b, dir / "link.png");
  writeIds(dir / "ids.tif", 4, 4, std::vector<std::uint32_t>(16, 0));
  const std::string ids = (dir / "ids.tif").string(), idsBytes = readWholeFile(ids);
  const std::string j = (dir / "d.json").string();
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{a, b, "--json", a}, "--json (" + a + ") names image A (" + a + "), which would be overwritten"},
      {{a, b, "--diff-image", (dir / "link.png").string()}, "--diff-image"},
      {{a, b, "--diff-image", (dir / "." / "b.png").string()}, "names image B"},
      {{a, b, "--mask-ids", ids, ids, "--json", ids}, "names --mask-ids A_IDS"},
      {{a, b, "--json", j, "--diff-image", j}, "name the same file"},
  };
  for (const auto& [args, message] : cases) {
    const DiffRun r = diff(args);
    EXPECT_EQ(r.status, kDiffError) << message;
    EXPECT_TRUE(r.err.starts_with("tessera diff: ")) << r.err;
    EXPECT_TRUE(contains(r.err, message)) << r.err;
    EXPECT_EQ(r.out, "");
  }
  EXPECT_EQ(readWholeFile(a), bytesA);
  EXPECT_EQ(readWholeFile(b), bytesB);
  EXPECT_EQ(readWholeFile(ids), idsBytes);
  EXPECT_EQ(dir.entryCount(), 4u);  // a.png, b.png, link.png, ids.tif: no output, no temporary
}

TEST_F(GreyPair, UsageErrors) {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {a},
           {a, b, b},
           {a, b, "--bogus"},
           {a, b, "--test"},
           {a, b, "--test", "threshold:x"},
           {a, b, "--test", "nearly"},
           {a, b, "--test", "deviation:2"},
           {a, b, "--test", "threshold:256"},
           {a, b, "--threshold", "1/0"},
           {a, b, "--threshold", "-1"},
           {a, b, "--mask", "depth"},
           {a, b, "--mask-ids", "x.tif"},
           {a, b, "--ids=yes"},
           {a, b, "--diff-image", b},
           {a, b, "--json", a},
       }) {
    const DiffRun r = diff(args);
    std::string joined;
    for (const std::string& s : args) joined += s + " ";
    EXPECT_EQ(r.status, kDiffError) << joined;
    EXPECT_TRUE(r.err.starts_with("tessera diff: ")) << joined << ": " << r.err;
  }
}

// An 8x4 RGBA edge: white for x < 4 in A, x < 5 in B (one pixel over), and
// x < 6 in C (two pixels over).
struct EdgePair : ::testing::Test {
  TempDir dir{"diff_edges"};
  std::string a = (dir / "a.png").string(), b = (dir / "b.png").string(), c = (dir / "c.png").string();
  static std::vector<std::uint8_t> edge(int edgeX) {
    std::vector<std::uint8_t> px;
    for (int y = 0; y < 4; ++y) {
      for (int x = 0; x < 8; ++x) {
        const std::uint8_t v = x < edgeX ? 255 : 0;
        px.insert(px.end(), {v, v, v, 255});
      }
    }
    return px;
  }
  void SetUp() override {
    writeBytes(a, 8, 4, 4, edge(4));
    writeBytes(b, 8, 4, 4, edge(5));
    writeBytes(c, 8, 4, 4, edge(6));
  }
};

TEST_F(EdgePair, DeviationAbsorbsAOnePixelShiftNotTwo) {
  EXPECT_EQ(diff({a, b, "--test", "threshold:2"}).status, kDiffFail);
  EXPECT_EQ(diff({a, b, "--test", "deviation:2,1"}).status, kDiffPass);
  const fs::path json = dir / "c.json";
  EXPECT_EQ(diff({a, c, "--test", "deviation:2,1", "--json", json.string()}).status, kDiffFail);
  const nlohmann::json j = readJson(json);
  EXPECT_EQ(j["test"]["failing_pixels"], 8);  // columns 4 and 5
  EXPECT_EQ(j["test"]["first_failing"]["x"], 4);
  EXPECT_EQ(j["test"]["max_deviation"], 1);
  EXPECT_EQ(diff({a, c, "--test", "deviation:2,2"}).status, kDiffPass);
}

TEST_F(EdgePair, FuzzyAbsorbsAOnePixelShift) {
  EXPECT_EQ(diff({a, b, "--test", "fuzzy:0"}).status, kDiffPass);
  EXPECT_EQ(diff({a, c, "--test", "fuzzy:0"}).status, kDiffFail);
}

TEST_F(EdgePair, RgbaAgainstRgbComparesColour) {
  std::vector<std::uint8_t> rgb;
  const std::vector<std::uint8_t> rgba = edge(4);
  for (std::size_t i = 0; i < rgba.size(); ++i) {
    if (i % 4 != 3) rgb.push_back(rgba[i]);
  }
  const std::string a3 = (dir / "a3.png").string();
  writeBytes(a3, 8, 4, 3, rgb);
  const DiffRun r = diff({a, a3});
  EXPECT_EQ(r.status, kDiffPass) << r.err;
  EXPECT_TRUE(contains(r.out, "channels R,G,B ")) << r.out;
  EXPECT_TRUE(contains(r.out, "alpha of the RGBA image ignored")) << r.out;
}

TEST_F(EdgePair, MaskAlphaComparesOnlyPixelsCoveredInBoth) {
  // C with alpha 0 in columns 4 and 5, the only columns where C's colour differs from A's.
  std::vector<std::uint8_t> px = edge(6);
  for (int y = 0; y < 4; ++y) {
    for (int x = 4; x <= 5; ++x) px[(std::size_t(y) * 8 + std::size_t(x)) * 4 + 3] = 0;
  }
  const std::string masked = (dir / "masked.png").string();
  writeBytes(masked, 8, 4, 4, px);
  const fs::path json = dir / "m.json";
  const DiffRun r = diff({a, masked, "--mask", "alpha", "--test", "exact", "--json", json.string()});
  EXPECT_EQ(r.status, kDiffPass) << r.out << r.err;
  EXPECT_EQ(readJson(json)["compared_pixels"], 24);
  EXPECT_EQ(readJson(json)["mask"]["alpha"], true);
  EXPECT_EQ(diff({a, masked, "--test", "exact"}).status, kDiffFail);
  // Alpha is required in both.
  std::vector<std::uint8_t> grey(32, 0);
  const std::string g = (dir / "g.png").string(), g2 = (dir / "g2.png").string();
  writeBytes(g, 8, 4, 1, grey);
  writeBytes(g2, 8, 4, 1, grey);
  const DiffRun noAlpha = diff({g, g2, "--mask", "alpha"});
  EXPECT_EQ(noAlpha.status, kDiffError);
  EXPECT_TRUE(contains(noAlpha.err, g + " has no alpha channel")) << noAlpha.err;
}

TEST_F(EdgePair, MaskIdsComparesOnlyPixelsCoveredInBoth) {
  // Covered in both everywhere but columns 4 and 5.
  std::vector<std::uint32_t> idsA(32, 0), idsB(32, 1);
  for (int y = 0; y < 4; ++y) idsA[std::size_t(y) * 8 + 4] = idsB[std::size_t(y) * 8 + 5] = kNone;
  const std::string ia = (dir / "ia.tif").string(), ib = (dir / "ib.tif").string();
  writeIds(ia, 8, 4, idsA);
  writeIds(ib, 8, 4, idsB);
  EXPECT_EQ(diff({a, c, "--mask-ids", ia, ib, "--test", "exact"}).status, kDiffPass);
  EXPECT_EQ(diff({a, c, "--test", "exact"}).status, kDiffFail);
  const DiffRun r = diff({a, c, "--mask-ids", ia, a});
  EXPECT_EQ(r.status, kDiffError);
  EXPECT_TRUE(contains(r.err, a + ": not a primitive-ID image")) << r.err;
}

TEST_F(EdgePair, FloatImagesCompareWithEightBitOnes) {
  // A as float TIFF: identical values, another stored type.
  std::vector<float> values;
  for (std::uint8_t v : edge(4)) values.push_back(float(v) / 255.0f);
  const std::string tif = (dir / "a.tif").string();
  writeFloats(tif, 8, 4, 4, values);
  const DiffRun r = diff({a, tif, "--test", "exact"});
  EXPECT_EQ(r.status, kDiffPass) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "(A uint8, B float)")) << r.out;
}

// 3x2 primitive IDs, "." = none:  A  0 1 .    B  0 . 2
//                                    1 1 .       1 3 .
struct IdPair : ::testing::Test {
  TempDir dir{"diff_ids"};
  std::string a = (dir / "a.tif").string(), b = (dir / "b.exr").string();
  void SetUp() override {
    writeIds(a, 3, 2, {0, 1, kNone, 1, 1, kNone});
    writeIds(b, 3, 2, {0, kNone, 2, 1, 3, kNone});
  }
};

TEST_F(IdPair, DetectedAndSplitByKind) {
  const fs::path json = dir / "ids.json";
  const DiffRun r = diff({a, b, "--json", json.string()});
  EXPECT_EQ(r.status, kDiffFail) << r.err;
  EXPECT_TRUE(contains(r.out, "primitive IDs, 3x2")) << r.out;
  EXPECT_TRUE(contains(r.out, "covered only in A           1, the first at (1, 0): A 1, B none")) << r.out;
  const nlohmann::json j = readJson(json);
  EXPECT_EQ(j["kind"], "ids");
  EXPECT_EQ(j["covered_a"], 4);
  EXPECT_EQ(j["covered_b"], 4);
  EXPECT_EQ(j["same_triangle"], 2);
  EXPECT_EQ(j["mismatching"], 3);
  EXPECT_EQ(j["only_in_a"]["count"], 1);
  EXPECT_EQ(j["only_in_a"]["first"]["x"], 1);
  EXPECT_EQ(j["only_in_b"]["count"], 1);
  EXPECT_EQ(j["only_in_b"]["first"]["x"], 2);
  EXPECT_EQ(j["only_in_b"]["first"]["b"], 2);
  EXPECT_EQ(j["different_triangle"]["count"], 1);
  EXPECT_EQ(j["different_triangle"]["first"]["y"], 1);
  EXPECT_EQ(j["different_triangle"]["first"]["a"], 1);
  EXPECT_EQ(j["different_triangle"]["first"]["b"], 3);
  EXPECT_EQ(j["passed"], false);
  EXPECT_EQ(diff({a, a, "--ids"}).status, kDiffPass);
}

TEST_F(IdPair, OnlyTheExactTestAppliesAndColourImagesAreRejected) {
  EXPECT_EQ(diff({a, b, "--test", "psnr:60"}).status, kDiffError);
  EXPECT_EQ(diff({a, b, "--test", "exact"}).status, kDiffFail);
  const std::string png = (dir / "c.png").string();
  writeBytes(png, 3, 2, 1, std::vector<std::uint8_t>(6, 0));
  const DiffRun r = diff({a, png});
  EXPECT_EQ(r.status, kDiffError);
  EXPECT_TRUE(contains(r.err, png + ": not a primitive-ID image")) << r.err;
  EXPECT_EQ(diff({png, png, "--ids"}).status, kDiffError);
}

TEST_F(IdPair, HeatMapColoursByKind) {
  const fs::path map = dir / "ids.png";
  ASSERT_EQ(diff({a, b, "--diff-image", map.string()}).status, kDiffFail);
  std::unique_ptr<OIIO::ImageInput> in = OIIO::ImageInput::open(map.string());
  ASSERT_TRUE(in);
  std::vector<std::uint8_t> px(3 * 2 * 3);
  ASSERT_TRUE(in->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, px.data()));
  EXPECT_EQ(std::vector<int>(px.begin() + 3, px.begin() + 6), (std::vector<int>{230, 159, 0}));     // (1, 0) only A
  EXPECT_EQ(std::vector<int>(px.begin() + 6, px.begin() + 9), (std::vector<int>{86, 180, 233}));    // (2, 0) only B
  EXPECT_EQ(std::vector<int>(px.begin() + 12, px.begin() + 15), (std::vector<int>{255, 0, 0}));     // (1, 1) other
  EXPECT_EQ(std::vector<int>(px.begin() + 0, px.begin() + 3), (std::vector<int>{72, 72, 72}));      // (0, 0) same
}

TEST(DiffCommand, NanInOneImageFailsEveryTest) {
  TempDir dir{"diff_nan"};
  const std::string a = (dir / "a.exr").string(), b = (dir / "b.exr").string();
  writeFloats(a, 2, 1, 1, {0.5f, 0.25f});
  writeFloats(b, 2, 1, 1, {std::nanf(""), 0.25f});
  for (const char* test : {"exact", "threshold:255", "deviation:255,4", "psnr:0"}) {
    const DiffRun r = diff({a, b, "--test", test});
    EXPECT_EQ(r.status, kDiffFail) << test;
    EXPECT_TRUE(contains(r.out, "NaN/Inf in one image only: 1 pixel(s), the first at (0, 0)")) << r.out;
  }
}

}  // namespace
}  // namespace tessera::compare
