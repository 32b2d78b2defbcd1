// `tessera render` in-process: parseRenderArguments (every option, default,
// bad value and repeated option, with the messages naming the option) and
// renderCommand (exit status, messages, output files and statistics —
// primitive IDs against pixels computed by hand from quad_scene.h's
// orthographic scene). The end-to-end process tests are in cli_test.cpp.
#include "app/render_command.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "raster/isa.h"
#include "scenes/cli_args.h"
#include "image/image_io.h"

#include "tests/app/render_in_process.h"
#include "tests/scenes/quad_scene.h"
#include "tests/support/help_check.h"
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

// --- Parsing -------------------------------------------------------------

TEST(RenderArguments, DefaultsAreTheDocumentedOnes) {
  const RenderCommandOptions o = parseRenderArguments(std::vector<std::string>{"-o", "out.png"});
  EXPECT_FALSE(o.scene);
  EXPECT_EQ(o.output, fs::path("out.png"));
  EXPECT_EQ(o.threads, 0);
  EXPECT_EQ(o.tileSize, 64);
  EXPECT_FALSE(o.isa);
  EXPECT_FALSE(o.size);
  EXPECT_EQ(o.repeat, 1);
  EXPECT_FALSE(o.stats);
  EXPECT_FALSE(o.primitiveIds);
  EXPECT_FALSE(o.srgb);
  EXPECT_FALSE(o.pngCompression);
  EXPECT_EQ(o.precision, shading::Precision::Float);
  EXPECT_EQ(o.drawOrder, DrawOrder::FrontToBack);
  EXPECT_FALSE(o.help);
}

TEST(RenderArguments, EveryOptionInEverySpelling) {
  const RenderCommandOptions o = parseRenderArguments(std::vector<std::string>{
      "scene.json", "--output=out.png", "--threads", "3", "--tile-size=16", "--isa", "scalar", "--size", "48x32",
      "--repeat", "4", "--stats", "-", "--primitive-ids", "ids.exr", "--srgb", "--png-compression", "9",
      "--precision=double", "--draw-order", "file"});
  EXPECT_EQ(o.scene, fs::path("scene.json"));
  EXPECT_EQ(o.output, fs::path("out.png"));
  EXPECT_EQ(o.threads, 3);
  EXPECT_EQ(o.tileSize, 16);
  EXPECT_EQ(o.isa, "scalar");
  EXPECT_EQ(o.size, (std::pair{48, 32}));
  EXPECT_EQ(o.repeat, 4);
  EXPECT_EQ(o.stats, "-");  // "-" is a value (stdout), not an option
  EXPECT_EQ(o.primitiveIds, fs::path("ids.exr"));
  EXPECT_TRUE(o.srgb);
  EXPECT_EQ(o.pngCompression, 9);
  EXPECT_EQ(o.precision, shading::Precision::Double);
  EXPECT_EQ(o.drawOrder, DrawOrder::File);
  EXPECT_EQ(parseRenderArguments(std::vector<std::string>{"-o", "x.png", "--draw-order=depth"}).drawOrder,
            DrawOrder::FrontToBack);
  EXPECT_EQ(parseRenderArguments(std::vector<std::string>{"-oshort.png"}).output, fs::path("short.png"));
}

TEST(RenderArguments, HelpNeedsNoOutput) {
  EXPECT_TRUE(parseRenderArguments(std::vector<std::string>{"--help"}).help);
  EXPECT_TRUE(parseRenderArguments(std::vector<std::string>{"-h"}).help);
  const Result r = render({"--help"});
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_EQ(r.out, renderHelp());
  EXPECT_TRUE(r.out.starts_with("usage: tessera render [SCENE.json] -o OUT [options]\n")) << r.out;
}

// The generated help lists every option of `tessera render` (written out
// here by hand), and the parser knows each one.
TEST(RenderArguments, HelpListsEveryOption) {
  tessera::testing::expectHelpListsExactly(renderHelp(),
                                           {"-o", "--output", "--threads", "--tile-size", "--isa", "--size", "--repeat",
                                            "--stats", "--primitive-ids", "--depth", "--exr-layers", "--half", "--srgb",
                                            "--png-compression", "--precision", "--math", "--draw-order", "--max-memory",
                                            "--subpixel-bits", "-h", "--help"},
                                           usageError);
}

// Each bad command line is a UsageError whose message names the option
// (or the argument) at fault.
TEST(RenderArguments, BadValuesAreUsageErrorsNamingTheOption) {
  struct Case {
    std::vector<std::string> extra;
    std::string mentions;
  };
  const std::vector<Case> cases = {
      {{"--threads", "0"}, "--threads: 0 is out of range 1..1024"},
      {{"--threads", "2000"}, "--threads"},
      {{"--threads", "two"}, "--threads: 'two' is not an integer"},
      {{"--tile-size", "12"}, "--tile-size: 12 is not a multiple of 8"},
      {{"--size", "0x0"}, "--size width"},
      {{"--size", "100000x1"}, "--size width"},
      {{"--size", "64"}, "--size: '64' is not WIDTHxHEIGHT"},
      {{"--repeat", "0"}, "--repeat"},
      {{"--png-compression", "10"}, "--png-compression"},
      {{"--precision", "quad"}, "--precision: 'quad' is not float or double"},
      {{"--math", "sloppy"}, "--math: 'sloppy' is not exact or fast"},
      {{"--precision", "double", "--math", "fast"}, "--math fast applies to --precision float only"},
      {{"--draw-order", "sideways"}, "--draw-order: 'sideways' is not depth or file"},
      {{"--subpixel-bits", "3"}, "--subpixel-bits: 3 is out of range 4..8"},
      {{"--subpixel-bits", "9"}, "--subpixel-bits: 9 is out of range 4..8"},
      {{"--subpixel-bits", "x"}, "--subpixel-bits: 'x' is not an integer"},
      {{"--frobnicate"}, "unknown option '--frobnicate' (see tessera render --help)"},
      {{"--threads"}, "--threads needs a value"},
      {{"a.json", "b.json"}, "unexpected argument 'b.json'"},
      {{"--srgb=1"}, "--srgb"},
      {{"--stats", ""}, "--stats: empty file name"},
      {{"--primitive-ids", "ids.png"}, "PNG cannot hold 32-bit IDs"},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {"-o", "out.png"};
    args.insert(args.end(), c.extra.begin(), c.extra.end());
    EXPECT_TRUE(contains(usageError(args), c.mentions)) << c.extra[0] << ": " << usageError(args);
  }
  EXPECT_EQ(usageError({}), "missing -o OUT (the image file to write)");
  EXPECT_TRUE(contains(usageError({"-o", "out.exr", "--srgb"}), "--srgb applies to .png output only"));
  EXPECT_TRUE(contains(usageError({"-o", "out.jpg"}), "out.jpg"));
  EXPECT_TRUE(contains(usageError({"-o", ""}), "-o: empty file name"));
}

// A repeated option is a usage error (which value was meant is unknown),
// never "the last one wins" (issue 10) — in every spelling, flags too.
TEST(RenderArguments, ARepeatedOptionIsAUsageError) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"-o", "a.png", "--output", "b.png"}, "-o/--output is given more than once"},
      {{"-o", "a.png", "--threads", "2", "--threads=3"}, "--threads is given more than once"},
      {{"-o", "a.png", "--threads", "2", "--threads", "2"}, "--threads is given more than once"},
      {{"-o", "a.png", "--srgb", "--srgb"}, "--srgb is given more than once"},
      {{"-o", "a.png", "-h", "--help"}, "-h/--help is given more than once"},
  };
  for (const auto& [args, message] : cases) EXPECT_EQ(usageError(args), message) << args.back();
}

// --- Running -------------------------------------------------------------

TEST(RenderCommand, UsageErrorExitsTwoAndWritesNothing) {
  TempDir dir("render_usage");
  const Result r = render({"-o", in(dir, "out.png"), "--threads", "0"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(r.err.starts_with("tessera: --threads")) << r.err;
  EXPECT_EQ(dir.entryCount(), 0u);
}

TEST(RenderCommand, MalformedSceneNamesFileAndFieldAndWritesNothing) {
  TempDir dir("render_malformed");
  struct Case {
    std::string name, text, field;
  };
  const std::vector<Case> cases = {
      {"wrong_type.json", R"({"image": {"width": "wide", "height": 16}})", "image.width"},
      {"missing_mesh.json",
       R"({"camera": {"type": "orthographic", "left": 0, "right": 1, "bottom": 0, "top": 1},
           "objects": [{"mesh": "no_such_mesh.obj"}]})",
       "objects[0].mesh"},
      {"syntax.json", R"({"image": {"width": 16,)", ""},
  };
  for (const Case& c : cases) {
    writeFile(dir / c.name, c.text);
    const Result r = render({in(dir, c.name), "-o", in(dir, "out.png"), "--primitive-ids", in(dir, "ids.tif")});
    EXPECT_EQ(r.exitCode, 1) << c.name << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "tessera: ")) << r.err;
    EXPECT_TRUE(contains(r.err, c.name)) << r.err;
    EXPECT_TRUE(contains(r.err, c.field)) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.png")) << c.name;
    EXPECT_FALSE(fs::exists(dir / "ids.tif")) << c.name;
  }
}

// --precision double renders the same coverage (primitive IDs) as float.
TEST(RenderCommand, PrecisionDoubleRendersTheSameCoverage) {
  TempDir dir("render_precision");
  for (const std::string precision : {"float", "double"}) {
    const Result r = render({"-o", in(dir, precision + ".png"), "--size", "64x48", "--precision", precision,
                             "--primitive-ids", in(dir, precision + ".tif")});
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  const PrimitiveIdImage a = readPrimitiveIds(dir / "float.tif"), b = readPrimitiveIds(dir / "double.tif");
  EXPECT_EQ(a.ids, b.ids);
  EXPECT_GT(std::count_if(a.ids.begin(), a.ids.end(), [](std::uint32_t id) { return id != 0xFFFFFFFFu; }), 100);
}

// --math fast renders the same coverage (primitive IDs) as exact: the tier
// changes the lighting's arithmetic only.
TEST(RenderCommand, MathFastRendersTheSameCoverage) {
  TempDir dir("render_math");
  for (const std::string math : {"exact", "fast"}) {
    const Result r = render({"-o", in(dir, math + ".png"), "--size", "64x48", "--math", math, "--primitive-ids",
                             in(dir, math + ".tif")});
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  const PrimitiveIdImage a = readPrimitiveIds(dir / "exact.tif"), b = readPrimitiveIds(dir / "fast.tif");
  EXPECT_EQ(a.ids, b.ids);
  EXPECT_GT(std::count_if(a.ids.begin(), a.ids.end(), [](std::uint32_t id) { return id != 0xFFFFFFFFu; }), 100);
}

TEST(RenderCommand, MissingSceneFileIsInputError) {
  TempDir dir("render_missing_scene");
  const Result r = render({in(dir, "absent.json"), "-o", in(dir, "out.png")});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(contains(r.err, "absent.json")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.png"));
}

TEST(RenderCommand, UnwritableOutputIsErrorAndLeavesNothing) {
  TempDir dir("render_unwritable");
  writeQuadScene(dir);
  const Result r = render({in(dir, "quads.json"), "-o", in(dir, "no_dir/out.png")});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(contains(r.err, "no_dir/out.png")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "no_dir"));
}

TEST(RenderCommand, PrimitiveIdsOfKnownSceneMatchHandComputedPixels) {
  TempDir dir("render_ids");
  writeQuadScene(dir);
  const Result r = render({in(dir, "quads.json"), "-o", in(dir, "out.png"), "--primitive-ids", in(dir, "ids.tif")});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  expectIds(dir / "ids.tif", kWidth, kHeight, 0.0, 24.0);

  // Uncovered pixels show the background, encoded linearly: round(c * 255).
  const Image image = readImage(dir / "out.png");
  ASSERT_EQ(image.width, kWidth);
  EXPECT_EQ(std::lround(image.at(0, 0, 0) * 255.0f), 64);   // 0.25
  EXPECT_EQ(std::lround(image.at(0, 0, 1) * 255.0f), 128);  // 0.5 (127.5 rounds up)
  EXPECT_EQ(std::lround(image.at(0, 0, 2) * 255.0f), 255);
  EXPECT_EQ(std::lround(image.at(0, 0, 3) * 255.0f), 255);
}

TEST(RenderCommand, PrimitiveIdsAreIndependentOfThreadsAndTiles) {
  TempDir dir("render_ids_threads");
  writeQuadScene(dir);
  for (const auto& [threads, tile] : {std::pair{"1", "8"}, std::pair{"3", "16"}}) {
    const Result r = render({in(dir, "quads.json"), "-o", in(dir, "out.exr"), "--primitive-ids", in(dir, "ids.exr"),
                             "--threads", threads, "--tile-size", tile});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    expectIds(dir / "ids.exr", kWidth, kHeight, 0.0, 24.0);
  }
}

TEST(RenderCommand, SizeScalesViewAndKeepsVerticalExtent) {
  TempDir dir("render_size");
  writeQuadScene(dir);
  // Same aspect ratio: every scene unit becomes 2x2 pixels.
  Result r = render({in(dir, "quads.json"), "-o", in(dir, "out.png"), "--size", "48x32", "--primitive-ids",
                     in(dir, "a.tif")});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  expectIds(dir / "a.tif", 48, 32, 0.0, 24.0);
  // Twice as wide relative to its height: the vertical extent 0..16 stays,
  // the horizontal one doubles about the centre x = 12, to -12..36.
  r = render({in(dir, "quads.json"), "-o", in(dir, "out.png"), "--size", "48x16", "--primitive-ids",
              in(dir, "b.tif")});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  expectIds(dir / "b.tif", 48, 16, -12.0, 36.0);
}

TEST(RenderCommand, StatsJsonReportsTheFrame) {
  TempDir dir("render_stats");
  writeQuadScene(dir);
  const Result r =
      render({in(dir, "quads.json"), "-o", in(dir, "out.png"), "--threads", "2", "--repeat", "3", "--stats", "-"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);  // throws (fails the test) unless stdout is only JSON
  EXPECT_EQ(j.at("width"), kWidth);
  EXPECT_EQ(j.at("height"), kHeight);
  EXPECT_EQ(j.at("threads"), 2);
  EXPECT_EQ(j.at("tile_size"), 64);
  EXPECT_EQ(j.at("frames"), 3);
  EXPECT_EQ(j.at("objects"), 2);
  EXPECT_TRUE(contains(j.at("scene").get<std::string>(), "quads.json"));
  EXPECT_EQ(j.at("triangles_in"), 4);
  EXPECT_EQ(j.at("vertices_shaded"), 8);  // the 4 corners of each quad, once per frame
  EXPECT_EQ(j.at("triangles_rasterized"), 4);  // nothing culled (cull none) or clipped
  // One fragment per covered pixel: the quads' areas, 5x4 + 12x9.
  EXPECT_EQ(j.at("fragments_shaded"), 5 * 4 + 12 * 9);
  EXPECT_GE(j.at("ms_median").get<double>(), j.at("ms_min").get<double>());
  EXPECT_GE(j.at("ms_min").get<double>(), 0.0);
  for (const char* stage : {"vertex", "setup", "raster", "output"}) {
    EXPECT_GE(j.at("ms_per_stage").at(stage).get<double>(), 0.0) << stage;
  }
  EXPECT_EQ(j.at("encoding"), "linear");
  EXPECT_TRUE(j.at("primitive_ids").is_null());
  // The one-line summary goes to stderr.
  EXPECT_TRUE(contains(r.err, "24x16")) << r.err;
}

// Every zlib level stores the same pixels (PNG is lossless), and the level
// is honoured: level 0 stores every byte (at least 4 per pixel), the
// default (1, run-length) and 9 compress the mostly flat frame below that.
TEST(RenderCommand, PngCompressionLevelsGiveTheSamePixels) {
  TempDir dir("render_png_compression");
  ASSERT_EQ(render({"-o", in(dir, "fast.png"), "--size", "64x48"}).exitCode, 0);
  for (const char* level : {"0", "1", "2", "9"}) {
    const std::string out = std::string("level") + level + ".png";
    const Result r = render({"-o", in(dir, out), "--size", "64x48", "--png-compression", level});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(readImage(dir / out).pixels, readImage(dir / "fast.png").pixels) << level;
  }
  EXPECT_EQ(readFile(dir / "level1.png"), readFile(dir / "fast.png"));  // 1 is the default
  const auto stored = fs::file_size(dir / "level0.png");
  EXPECT_GE(stored, std::uintmax_t(64 * 48 * 4));
  EXPECT_LT(fs::file_size(dir / "level1.png"), stored / 2);
  EXPECT_LT(fs::file_size(dir / "level9.png"), stored / 2);
}

TEST(RenderCommand, StatsFileAndDefaultScene) {
  TempDir dir("render_stats_file");
  const Result r = render({"-o", in(dir, "sphere.png"), "--size", "64x48", "--srgb", "--stats", in(dir, "s.json")});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  const nlohmann::json j = nlohmann::json::parse(readFile(dir / "s.json"));
  EXPECT_EQ(j.at("width"), 64);
  EXPECT_EQ(j.at("height"), 48);
  EXPECT_TRUE(j.at("scene").is_null());
  EXPECT_EQ(j.at("encoding"), "srgb");
  EXPECT_GT(j.at("triangles_in").get<int>(), 0);
  EXPECT_GT(j.at("fragments_shaded").get<int>(), 0);
  EXPECT_TRUE(fs::exists(dir / "sphere.png"));
}

// An output naming an input or another output, however spelt, is a usage
// error before anything is written: every file keeps its bytes.
TEST(RenderCommand, OutputNamingAnInputOrAnotherOutputIsUsageError) {
  TempDir dir("render_output_is_input");
  writeQuadScene(dir);
  fs::create_directory(dir / "sub");
  fs::create_symlink("quads.json", dir / "link.json");
  fs::create_hard_link(dir / "quads.json", dir / "hard.json");
  fs::copy_file(dir / "quads.json", dir / "scene.tif");
  writeFile(dir / "ids.tif", "previous ids");
  fs::create_symlink("ids.tif", dir / "ids-link.tif");
  const std::string scene = readFile(dir / "quads.json");
  const std::string mesh = readFile(dir / "a.obj");
  const std::string quads = in(dir, "quads.json"), out = in(dir, "out.png");
  struct Case {
    std::vector<std::string> args;
    std::string mentions;
  };
  const std::vector<Case> cases = {
      {{quads, "-o", out, "--stats", quads}, "scene file"},
      {{quads, "-o", out, "--stats", in(dir, "sub/../link.json")}, "scene file"},
      {{quads, "-o", out, "--stats", in(dir, "hard.json")}, "scene file"},
      {{in(dir, "scene.tif"), "-o", in(dir, "./scene.tif")}, "scene file"},
      {{quads, "-o", out, "--primitive-ids", in(dir, "scene.tif"), "--stats", in(dir, "a.obj")}, "objects[0]"},
      {{quads, "-o", out, "--stats", in(dir, "./out.png")}, "--stats"},
      {{quads, "-o", in(dir, "ids-link.tif"), "--primitive-ids", in(dir, "ids.tif")}, "--primitive-ids"},
  };
  for (const Case& c : cases) {
    const Result r = render(c.args);
    EXPECT_EQ(r.exitCode, 2) << c.args.back() << ": " << r.err;
    EXPECT_TRUE(contains(r.err, c.mentions)) << r.err;
  }
  EXPECT_EQ(readFile(dir / "quads.json"), scene);
  EXPECT_EQ(readFile(dir / "scene.tif"), scene);
  EXPECT_EQ(readFile(dir / "a.obj"), mesh);
  EXPECT_TRUE(sameText(dir / "ids.tif", "previous ids"));
  EXPECT_FALSE(fs::exists(dir / "out.png"));
  EXPECT_EQ(dir.entryCount(), 9u);  // the files made above, nothing else
}

// Several outputs: when any cannot be written, none replaces its file.
TEST(RenderCommand, FailingOutputReplacesNoOtherOutput) {
  TempDir dir("render_all_or_nothing");
  writeQuadScene(dir);
  writeFile(dir / "out.png", "previous image");
  writeFile(dir / "ids.tif", "previous ids");
  for (const std::vector<std::string>& failing :
       {std::vector<std::string>{"--primitive-ids", in(dir, "ids.tif"), "--stats", in(dir, "no_dir/s.json")},
        std::vector<std::string>{"--primitive-ids", in(dir, "no_dir/ids.tif"), "--stats", in(dir, "s.json")}}) {
    std::vector<std::string> args = {in(dir, "quads.json"), "-o", in(dir, "out.png")};
    args.insert(args.end(), failing.begin(), failing.end());
    const Result r = render(args);
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_TRUE(contains(r.err, "no_dir")) << r.err;
    EXPECT_TRUE(sameText(dir / "out.png", "previous image"));
    EXPECT_TRUE(sameText(dir / "ids.tif", "previous ids"));
    EXPECT_FALSE(fs::exists(dir / "s.json"));
  }
  EXPECT_EQ(dir.entryCount(), 5u);  // quads.json, a.obj, b.obj, out.png, ids.tif
}

// --isa picks the back end, --stats names it, and every target the CPU
// has writes the same bytes.
TEST(RenderCommand, IsaOptionIsReportedAndEveryTargetWritesTheSameImage) {
  TempDir dir("render_isa");
  writeQuadScene(dir);
  std::string scalarImage;
  for (raster::Isa isa : raster::kAllIsas) {
    if (!raster::cpuSupports(isa)) continue;
    const std::string name(raster::isaName(isa));
    const Result r = render({in(dir, "quads.json"), "-o", in(dir, name + ".png"), "--isa", name, "--stats", "-"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out).at("isa"), name);
    const std::string image = readFile(dir / (name + ".png"));
    if (isa == raster::Isa::Scalar) scalarImage = image;
    EXPECT_EQ(image, scalarImage) << name;
  }
  const Result bad = render({in(dir, "quads.json"), "-o", in(dir, "out.png"), "--isa", "avx9"});
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_TRUE(contains(bad.err, "--isa")) << bad.err;
  EXPECT_TRUE(contains(bad.err, "avx9")) << bad.err;
  EXPECT_FALSE(fs::exists(dir / "out.png"));
}

}  // namespace
}  // namespace tessera::app
