// The outputs a reference needs (issue 9), through renderCommand in-process:
// --depth (window depth, checked against the projection formula by hand),
// --exr-layers (R, G, B, A, Z, id in one EXR, each channel's type and
// values), --half, the y orientation of every file, and reproducible bytes.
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

#include "raster/framebuffer.h"
#include "scenes/cli_args.h"
#include "image/image_io.h"
#include "app/render_command.h"

#include "tests/app/render_in_process.h"
#include "tests/scenes/quad_scene.h"
#include "tests/support/temp_dir.h"

namespace tessera::app {
namespace {

using namespace scenes;
using namespace image;

namespace fs = std::filesystem;
using namespace scenes::quad_scene;
using tessera::testing::TempDir;
using render_in_process::in;
using render_in_process::render;
using render_in_process::Result;
using render_in_process::usageError;

// One channel of an image file, by name, with its stored type.
struct Channel {
  int width = 0, height = 0;
  OIIO::TypeDesc stored;
  std::vector<float> values;          // as float
  std::vector<std::uint32_t> uints;   // as uint32 (for the id channel)
  float at(int x, int y) const { return values[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

Channel readChannel(const fs::path& file, const std::string& name) {
  std::unique_ptr<OIIO::ImageInput> input = OIIO::ImageInput::open(file.string());
  if (!input) throw std::runtime_error(file.string() + ": " + OIIO::geterror());
  const OIIO::ImageSpec& spec = input->spec();
  int c = -1;
  for (int i = 0; i < spec.nchannels; ++i) {
    if (spec.channel_name(i) == name) c = i;
  }
  if (c < 0 && spec.nchannels == 1) c = 0;  // TIFF stores no channel names
  if (c < 0) throw std::runtime_error(file.string() + ": no channel " + name);
  Channel ch;
  ch.width = spec.width;
  ch.height = spec.height;
  ch.stored = spec.channelformat(c);
  const std::size_t n = std::size_t(spec.width) * std::size_t(spec.height);
  ch.values.resize(n);
  ch.uints.resize(n);
  input->read_image(0, 0, c, c + 1, OIIO::TypeDesc::FLOAT, ch.values.data());
  input->read_image(0, 0, c, c + 1, OIIO::TypeDesc::UINT32, ch.uints.data());
  return ch;
}

// A plane perpendicular to the view axis at eye distance d, under an
// OpenGL perspective projection (near n, far f): z_eye = -d gives
// z_clip = -(f+n)/(f-n) z_eye - 2fn/(f-n), w_clip = d, so the window depth
// z_ndc * 0.5 + 0.5 = f (d - n) / (d (f - n)). With n = 1, f = 10, d = 4:
// 10 * 3 / (4 * 9) = 5/6.
constexpr double kNear = 1, kFar = 10, kDistance = 4;
constexpr double kPlaneDepth = kFar * (kDistance - kNear) / (kDistance * (kFar - kNear));

// The plane (1 unit square) sits 1 unit above the view axis, so it covers
// a patch in the upper half of the 64x48 image: the view's half height at
// d = 4 is 4 tan(22.5°) = 1.657, the plane spans y in [0.5, 1.5], rows
// 48/2 * (1 - y / 1.657): about 2 to 16 from the top.
void writePlaneScene(const TempDir& dir) {
  writeFile(dir / "plane.json", R"({
  "image": {"width": 64, "height": 48},
  "camera": {"type": "perspective", "eye": [0, 0, 4], "target": [0, 0, 0], "fovy": 45, "near": 1, "far": 10},
  "cull": "none",
  "objects": [{"mesh": {"plane": {"size": 1}}, "transform": {"translate": [0, 1, 0]}}]
})");
}

TEST(RenderOutputs, DepthOfAPlaneIsTheProjectionFormulaAndRowZeroIsTheTop) {
  TempDir dir("outputs_depth");
  writePlaneScene(dir);
  for (const char* name : {"depth.exr", "depth.tif"}) {
    const Result r = render({in(dir, "plane.json"), "-o", in(dir, "out.png"), "--depth", in(dir, name)});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    const Channel z = readChannel(dir / name, "Z");
    ASSERT_EQ(z.width, 64);
    ASSERT_EQ(z.height, 48);
    EXPECT_EQ(z.stored, OIIO::TypeDesc::FLOAT) << name;
    int covered = 0, coveredInTopHalf = 0;
    for (int y = 0; y < z.height; ++y) {
      for (int x = 0; x < z.width; ++x) {
        const float d = z.at(x, y);
        if (d == 1.0f) continue;  // cleared: nothing drawn
        ++covered;
        coveredInTopHalf += y < z.height / 2;
        // 1e-6: the vertex transform, the divide and the interpolation each
        // round in float (a few ulps of values below 5; one ulp at 5/6 is 6e-8).
        EXPECT_NEAR(d, kPlaneDepth, 1e-6) << name << " at " << x << ", " << y;
      }
    }
    // The patch: columns 32 ± 0.5 / (1.657 * 4/3) * 32 (about 25..39), rows 2..16.
    EXPECT_GT(covered, 150) << name;
    EXPECT_EQ(coveredInTopHalf, covered) << name << ": the plane above the axis must be in the top rows";
    EXPECT_EQ(z.at(0, z.height - 1), 1.0f) << name;
    EXPECT_NEAR(z.at(32, 8), kPlaneDepth, 1e-6) << name;
  }
}

// The quad scene (orthographic, near -1, far 1, quads at z = 0): window
// depth 0.5 where covered, 1 (the clear value) elsewhere, bit for bit the
// --depth file's; the IDs as hand-computed; the colour the -o file's.
TEST(RenderOutputs, ExrLayersHoldColourDepthAndIdsInTheirOwnTypes) {
  TempDir dir("outputs_layers");
  writeQuadScene(dir);
  const Result r = render({in(dir, "quads.json"), "-o", in(dir, "out.exr"), "--exr-layers", in(dir, "all.exr"),
                           "--depth", in(dir, "depth.tif")});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const Channel red = readChannel(dir / "all.exr", "R"), alpha = readChannel(dir / "all.exr", "A");
  const Channel z = readChannel(dir / "all.exr", "Z"), id = readChannel(dir / "all.exr", "id");
  EXPECT_EQ(red.stored, OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(alpha.stored, OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(z.stored, OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(id.stored, OIIO::TypeDesc::UINT32);
  const Channel outRed = readChannel(dir / "out.exr", "R"), depth = readChannel(dir / "depth.tif", "Z");
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const std::size_t i = std::size_t(y) * kWidth + std::size_t(x);
      const std::uint32_t want = expectedId(x, y, kWidth, kHeight, 0.0, 24.0);
      ASSERT_EQ(id.uints[i], want) << x << ", " << y;
      // 1e-6: the three corners' depths are all 0.5 exactly, but the
      // screen-linear interpolation rounds in float (a few ulps of 0.5, 6e-8 each).
      EXPECT_NEAR(z.values[i], want == raster::kNoPrimitive ? 1.0 : 0.5, 1e-6) << x << ", " << y;
      EXPECT_EQ(z.values[i], depth.values[i]) << x << ", " << y;
      EXPECT_EQ(red.values[i], outRed.values[i]) << x << ", " << y;  // the same colour as -o
    }
  }
  EXPECT_EQ(red.at(0, 0), 0.25f);  // the background
}

// --half: colour as OpenEXR HALF, within half's rounding of the float
// values (11 significant bits: |h - f| <= 2^-11 |f| for normal values);
// 0.25, 0.5 and 1 (the background) are exact. Z and id stay 32-bit.
TEST(RenderOutputs, HalfStoresColourAsHalfAndKeepsDepthAndIdsExact) {
  TempDir dir("outputs_half");
  writeQuadScene(dir);
  ASSERT_EQ(render({in(dir, "quads.json"), "-o", in(dir, "float.exr")}).exitCode, 0);
  const Result r = render({in(dir, "quads.json"), "-o", in(dir, "half.exr"), "--half", "--exr-layers",
                           in(dir, "all.exr")});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  for (const char* name : {"half.exr", "all.exr"}) {
    for (const char* c : {"R", "G", "B", "A"}) {
      const Channel h = readChannel(dir / name, c), f = readChannel(dir / "float.exr", c);
      EXPECT_EQ(h.stored, OIIO::TypeDesc::HALF) << name << " " << c;
      for (std::size_t i = 0; i < h.values.size(); ++i) {
        ASSERT_LE(std::abs(h.values[i] - f.values[i]), std::ldexp(std::abs(f.values[i]), -11)) << name << c << i;
      }
    }
    EXPECT_EQ(readChannel(dir / name, "B").at(0, 0), 1.0f);
    EXPECT_EQ(readChannel(dir / name, "G").at(0, 0), 0.5f);
  }
  EXPECT_EQ(readChannel(dir / "all.exr", "Z").stored, OIIO::TypeDesc::FLOAT);
  EXPECT_EQ(readChannel(dir / "all.exr", "id").stored, OIIO::TypeDesc::UINT32);
}

// The same scene and options give the same bytes in every format, whatever
// the thread count; and no file carries the time it was written (OpenImageIO
// stamps TIFF DateTime and EXR capDate unless told not to), so this does
// not pass merely because both runs fell within one second.
TEST(RenderOutputs, FilesAreByteIdenticalAndCarryNoTimeStamp) {
  TempDir dir("outputs_reproducible");
  writeQuadScene(dir);
  const std::vector<std::string> outputs = {"image.png", "image.tif", "image.exr", "ids.tif", "ids.exr",
                                            "depth.tif", "depth.exr", "all.exr"};
  for (const std::string run : {"1", "2"}) {
    fs::create_directory(dir / run);
    for (const std::string color : {"image.png", "image.tif", "image.exr"}) {
      const std::string d = in(dir, run + "/");
      std::vector<std::string> args = {in(dir, "quads.json"), "-o", d + color, "--threads", run};
      if (color == "image.tif") args.insert(args.end(), {"--primitive-ids", d + "ids.tif", "--depth", d + "depth.tif"});
      if (color == "image.exr") {
        args.insert(args.end(), {"--primitive-ids", d + "ids.exr", "--depth", d + "depth.exr", "--exr-layers",
                                 d + "all.exr"});
      }
      const Result r = render(args);
      ASSERT_EQ(r.exitCode, 0) << r.err;
    }
  }
  for (const std::string& name : outputs) {
    const std::string first = readFile(dir / "1" / name);
    EXPECT_FALSE(first.empty()) << name;
    EXPECT_EQ(first, readFile(dir / "2" / name)) << name;
    std::unique_ptr<OIIO::ImageInput> input = OIIO::ImageInput::open((dir / "1" / name).string());
    ASSERT_TRUE(input) << name;
    EXPECT_EQ(input->spec().find_attribute("DateTime"), nullptr) << name;
  }
}

TEST(RenderOutputs, OptionsAreCheckedBeforeTheRender) {
  EXPECT_EQ(usageError({"-o", "a.png", "--depth", "d.png"}),
            "--depth: d.png: use .exr, .tif or .tiff (PNG cannot hold 32-bit floats)");
  EXPECT_TRUE(contains(usageError({"-o", "a.png", "--depth", "d.jpg"}), "d.jpg"));
  EXPECT_TRUE(contains(usageError({"-o", "a.png", "--exr-layers", "l.tif"}), "--exr-layers: l.tif: use .exr"));
  EXPECT_TRUE(contains(usageError({"-o", "a.png", "--half"}), "--half applies to EXR colour only"));
  EXPECT_EQ(usageError({"-o", "a.exr", "--half"}), "");
  EXPECT_EQ(usageError({"-o", "a.png", "--half", "--exr-layers", "l.exr"}), "");
  EXPECT_EQ(usageError({"-o", "a.png", "--depth", "d.exr", "--depth", "e.exr"}), "--depth is given more than once");
  EXPECT_TRUE(contains(usageError({"-o", "a.exr", "--depth", "./a.exr"}), "--depth"));
  EXPECT_TRUE(contains(usageError({"-o", "a.png", "--depth", "x.exr", "--exr-layers", "x.exr"}), "--exr-layers"));
  const RenderCommandOptions o =
      parseRenderArguments(std::vector<std::string>{"-o", "a.exr", "--depth=d.tif", "--exr-layers", "l.exr", "--half"});
  EXPECT_EQ(o.depth, fs::path("d.tif"));
  EXPECT_EQ(o.exrLayers, fs::path("l.exr"));
  EXPECT_TRUE(o.halfFloat);
}

// A depth or layers file that cannot be written replaces no other output.
TEST(RenderOutputs, FailingDepthOrLayersReplaceNoOtherOutput) {
  TempDir dir("outputs_all_or_nothing");
  writeQuadScene(dir);
  writeFile(dir / "out.png", "previous image");
  writeFile(dir / "d.exr", "previous depth");
  for (const std::vector<std::string>& failing :
       {std::vector<std::string>{"--depth", in(dir, "d.exr"), "--exr-layers", in(dir, "no_dir/all.exr")},
        std::vector<std::string>{"--depth", in(dir, "no_dir/d.exr")}}) {
    std::vector<std::string> args = {in(dir, "quads.json"), "-o", in(dir, "out.png")};
    args.insert(args.end(), failing.begin(), failing.end());
    const Result r = render(args);
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_TRUE(contains(r.err, "no_dir")) << r.err;
    EXPECT_TRUE(sameText(dir / "out.png", "previous image"));
    EXPECT_TRUE(sameText(dir / "d.exr", "previous depth"));
  }
  EXPECT_EQ(dir.entryCount(), 5u);  // quads.json, a.obj, b.obj, out.png, d.exr
}

}  // namespace
}  // namespace tessera::app

namespace tessera::app {
namespace {

// A camera OpenGL renders but float depth resolves poorly (near 1e-3, far
// 1e5): rendered, exit 0, and one warning on stderr naming the file and
// camera.near, pointing at docs/numerics.md.
TEST(RenderOutputs, PoorDepthPrecisionRendersWithAWarning) {
  tessera::testing::TempDir dir("render_depth_warning");
  nlohmann::json scene = nlohmann::json::parse(tessera::testing::readWholeFile(std::string(TESSERA_SOURCE_DIR) +
                                                                               "/scenes/default.json"));
  scene["camera"]["near"] = 1e-3;
  scene["camera"]["far"] = 1e5;
  const std::string file = render_in_process::in(dir, "game.json");
  {
    std::ofstream(file) << scene.dump();
  }
  const render_in_process::Result r =
      render_in_process::render({file, "-o", render_in_process::in(dir, "out.png"), "--size", "64x48"});
  EXPECT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "out.png"));
  EXPECT_NE(r.err.find("tessera render: warning: " + file + ": camera.near: "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("docs/numerics.md"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace tessera::app
