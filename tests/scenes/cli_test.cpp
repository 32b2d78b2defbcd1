// The `tessera` command end to end: the built binary (TESSERA_CLI) is run in
// a temporary directory and its exit status, messages, output files and
// statistics are checked — primitive IDs against pixels computed by hand from
// an orthographic scene whose units are pixels.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "raster/isa.h"
#include "scenes/image_io.h"

#include "tests/support/temp_dir.h"

namespace tessera::scenes {
namespace {

namespace fs = std::filesystem;

using tessera::testing::TempDir;

void writeFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CliResult {
  int exitCode;
  std::string out, err;
};

std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Runs `tessera ARGS...` with `dir` as the working directory, after
// `prefix` (a command such as "timeout 60") when one is given.
CliResult runCli(const TempDir& dir, const std::vector<std::string>& args, const std::string& prefix = "") {
  // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on " " + string.
  std::string command = "cd ";
  command += shellQuote(dir.path().string());
  command += " && ";
  command += prefix;
  command += ' ';
  command += shellQuote(TESSERA_CLI);
  for (const std::string& a : args) {
    command += ' ';
    command += shellQuote(a);
  }
  command += " >cli.stdout 2>cli.stderr";
  const int status = std::system(command.c_str());
  CliResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = readFile(dir / "cli.stdout");
  r.err = readFile(dir / "cli.stderr");
  fs::remove(dir / "cli.stdout");
  fs::remove(dir / "cli.stderr");
  return r;
}

// Runs `tessera ARGS...` in `dir` with its file-size limit (RLIMIT_FSIZE)
// at `maxFileBytes` and SIGXFSZ ignored, so that a write past the limit
// fails with EFBIG as on a full disk (fork and exec directly: only
// async-signal-safe calls between the two).
CliResult runCliWithFileSizeLimit(const TempDir& dir, const std::vector<std::string>& args, rlim_t maxFileBytes) {
  std::vector<std::string> argvStrings = {TESSERA_CLI};
  argvStrings.insert(argvStrings.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argvStrings) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string dirName = dir.path().string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::chdir(dirName.c_str()) != 0) ::_exit(126);
    const int o = ::open("cli.stdout", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open("cli.stderr", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (o < 0 || e < 0 || ::dup2(o, 1) < 0 || ::dup2(e, 2) < 0) ::_exit(126);
    const struct rlimit limit = {maxFileBytes, maxFileBytes};
    if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(126);
    ::signal(SIGXFSZ, SIG_IGN);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  CliResult r;
  r.exitCode = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  r.out = readFile(dir / "cli.stdout");
  r.err = readFile(dir / "cli.stderr");
  fs::remove(dir / "cli.stdout");
  fs::remove(dir / "cli.stderr");
  return r;
}

// Whether `file` holds exactly `text`; on a mismatch only the sizes are
// shown (the file may be a binary image).
::testing::AssertionResult sameText(const fs::path& file, const std::string& text) {
  const std::string bytes = readFile(file);
  if (bytes == text) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << file << " holds " << bytes.size() << " bytes, not the " << text.size()
                                       << " of \"" << text << "\"";
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// --- The known scene -------------------------------------------------------
// A 24x16 image, orthographic camera left=0 right=24 bottom=0 top=16, so one
// scene unit is one pixel, y up. Two objects, each a quad [x0,x1]x[y0,y1]
// made of triangles (x0,y0)(x1,y0)(x1,y1) and (x0,y0)(x1,y1)(x0,y1).
// Corners are integers, so pixel centres (at .5) never lie on a quad's
// border; and (x1-x0) - (y1-y0) is odd, so no centre lies on the diagonal
// either ((j+.5)(x1-x0) = (i+.5)(y1-y0) would need equal parity), hence no
// pixel depends on the fill rule's tie-breaking.
struct Quad {
  int x0, y0, x1, y1;
};
constexpr Quad kQuads[2] = {{2, 3, 7, 7}, {10, 5, 22, 14}};
constexpr int kWidth = 24, kHeight = 16;

std::string quadObj(const Quad& q) {
  std::ostringstream s;
  s << "v " << q.x0 << " " << q.y0 << " 0\n"
    << "v " << q.x1 << " " << q.y0 << " 0\n"
    << "v " << q.x1 << " " << q.y1 << " 0\n"
    << "v " << q.x0 << " " << q.y1 << " 0\n"
    << "f 1 2 3\nf 1 3 4\n";
  return s.str();
}

// Writes quads.json (plus its two OBJ files) into `dir`.
fs::path writeQuadScene(const TempDir& dir) {
  writeFile(dir / "a.obj", quadObj(kQuads[0]));
  writeFile(dir / "b.obj", quadObj(kQuads[1]));
  writeFile(dir / "quads.json", R"({
  "image": {"width": 24, "height": 16, "background": [0.25, 0.5, 1.0, 1.0]},
  "camera": {"type": "orthographic", "left": 0, "right": 24, "bottom": 0, "top": 16, "near": -1, "far": 1},
  "cull": "none",
  "objects": [{"mesh": "a.obj"}, {"mesh": "b.obj"}]
})");
  return dir / "quads.json";
}

// The primitive ID at pixel (px, row) of a width x height image whose
// columns span scene x in [xMin, xMax] and rows scene y in [0, 16], top row
// first. Object k's triangles are 2k (below the diagonal) and 2k+1.
std::uint32_t expectedId(int px, int row, int width, int height, double xMin, double xMax) {
  const double x = xMin + (px + 0.5) * (xMax - xMin) / width;
  const double y = (height - row - 0.5) * double(kHeight) / height;
  for (int k = 0; k < 2; ++k) {
    const Quad& q = kQuads[k];
    if (x < q.x0 || x > q.x1 || y < q.y0 || y > q.y1) continue;
    const bool belowDiagonal = (y - q.y0) * (q.x1 - q.x0) < (x - q.x0) * (q.y1 - q.y0);
    return std::uint32_t(2 * k + (belowDiagonal ? 0 : 1));
  }
  return 0xFFFFFFFFu;
}

void expectIds(const fs::path& file, int width, int height, double xMin, double xMax) {
  const PrimitiveIdImage ids = readPrimitiveIds(file);
  ASSERT_EQ(ids.width, width);
  ASSERT_EQ(ids.height, height);
  int covered = 0;
  for (int row = 0; row < height; ++row) {
    for (int px = 0; px < width; ++px) {
      const std::uint32_t want = expectedId(px, row, width, height, xMin, xMax);
      covered += want != 0xFFFFFFFFu;
      ASSERT_EQ(ids.at(px, row), want) << "pixel " << px << ", row " << row;
    }
  }
  EXPECT_GT(covered, 0);
}

// --- Tests -------------------------------------------------------------------

TEST(Cli, VersionPrintsVersion) {
  TempDir dir("cli_version");
  const CliResult r = runCli(dir, {"--version"});
  EXPECT_EQ(r.exitCode, 0);
  EXPECT_TRUE(std::regex_search(r.out, std::regex("^tessera [0-9]+\\.[0-9]+\\.[0-9]+\n$"))) << r.out;
}

TEST(Cli, HelpDescribesCommands) {
  TempDir dir("cli_help");
  const CliResult top = runCli(dir, {"--help"});
  EXPECT_EQ(top.exitCode, 0);
  EXPECT_TRUE(contains(top.out, "tessera render")) << top.out;
  const CliResult render = runCli(dir, {"render", "--help"});
  EXPECT_EQ(render.exitCode, 0);
  for (const char* option : {"-o", "--threads", "--tile-size", "--size", "--repeat", "--stats", "--primitive-ids",
                             "--srgb", "--png-compression", "--precision"}) {
    EXPECT_TRUE(contains(render.out, option)) << option;
  }
}

TEST(Cli, NoCommandOrUnknownCommandIsUsageError) {
  TempDir dir("cli_no_command");
  EXPECT_EQ(runCli(dir, {}).exitCode, 2);
  const CliResult r = runCli(dir, {"paint"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(contains(r.err, "paint")) << r.err;
}

TEST(Cli, MissingOutputIsUsageError) {
  TempDir dir("cli_missing_o");
  const CliResult r = runCli(dir, {"render"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(contains(r.err, "tessera: ")) << r.err;
  EXPECT_TRUE(contains(r.err, "-o")) << r.err;
}

TEST(Cli, InvalidOptionValuesAreUsageErrorsNamingTheOption) {
  TempDir dir("cli_bad_values");
  // Each run costs a process start (about 1 s here, the OpenImageIO
  // dependency chain loads ~260 shared libraries), so one case per kind of
  // check; the parser's other branches are the same code.
  const std::vector<std::vector<std::string>> cases = {
      {"--threads", "0"}, {"--threads", "2000"}, {"--size", "0x0"},       {"--size", "100000x1"},
      {"--repeat", "0"},  {"--frobnicate"}, {"--precision", "quad"},
      // A repeated option: which value was meant is unknown, so none is taken.
      {"--output", "b.png"}, {"--threads", "2", "--threads=3"},
  };
  for (const std::vector<std::string>& extra : cases) {
    std::vector<std::string> args = {"render", "-o", "out.png"};
    args.insert(args.end(), extra.begin(), extra.end());
    const CliResult r = runCli(dir, args);
    EXPECT_EQ(r.exitCode, 2) << extra[0] << " " << r.err;
    EXPECT_TRUE(contains(r.err, "tessera: ")) << r.err;
    EXPECT_TRUE(contains(r.err, extra[0].starts_with("--") ? extra[0] : std::string("--"))) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.png")) << extra[0];
    EXPECT_FALSE(fs::exists(dir / "out.exr")) << extra[0];
  }
  const CliResult srgb = runCli(dir, {"render", "-o", "out.exr", "--srgb"});
  EXPECT_EQ(srgb.exitCode, 2);
  EXPECT_TRUE(contains(srgb.err, "--srgb")) << srgb.err;
  const CliResult jpg = runCli(dir, {"render", "-o", "out.jpg"});
  EXPECT_EQ(jpg.exitCode, 2);
  EXPECT_TRUE(contains(jpg.err, "out.jpg")) << jpg.err;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 0);
}

TEST(Cli, MalformedSceneNamesFileAndFieldAndWritesNothing) {
  TempDir dir("cli_malformed");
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
    const CliResult r = runCli(dir, {"render", c.name, "-o", "out.png", "--primitive-ids", "ids.tif"});
    EXPECT_EQ(r.exitCode, 1) << c.name << ": " << r.err;
    EXPECT_TRUE(contains(r.err, "tessera: ")) << r.err;
    EXPECT_TRUE(contains(r.err, c.name)) << r.err;
    EXPECT_TRUE(contains(r.err, c.field)) << r.err;
    EXPECT_FALSE(fs::exists(dir / "out.png")) << c.name;
    EXPECT_FALSE(fs::exists(dir / "ids.tif")) << c.name;
  }
}

// --precision double renders the same coverage (primitive IDs) as float.
TEST(Cli, PrecisionDoubleRendersTheSameCoverage) {
  TempDir dir("cli_precision");
  for (const char* precision : {"float", "double"}) {
    const CliResult r = runCli(dir, {"render", "-o", std::string(precision) + ".png", "--size", "64x48", "--precision",
                                     precision, "--primitive-ids", std::string(precision) + ".tif"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  const PrimitiveIdImage a = readPrimitiveIds(dir / "float.tif"), b = readPrimitiveIds(dir / "double.tif");
  EXPECT_EQ(a.ids, b.ids);
  EXPECT_GT(std::count_if(a.ids.begin(), a.ids.end(), [](std::uint32_t id) { return id != 0xFFFFFFFFu; }), 100);
}

TEST(Cli, MissingSceneFileIsInputError) {
  TempDir dir("cli_missing_scene");
  const CliResult r = runCli(dir, {"render", "absent.json", "-o", "out.png"});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(contains(r.err, "absent.json")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.png"));
}

TEST(Cli, UnwritableOutputIsErrorAndLeavesNothing) {
  TempDir dir("cli_unwritable");
  writeQuadScene(dir);
  const CliResult r = runCli(dir, {"render", "quads.json", "-o", "no_dir/out.png"});
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_TRUE(contains(r.err, "no_dir/out.png")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "no_dir"));
}

TEST(Cli, PrimitiveIdsOfKnownSceneMatchHandComputedPixels) {
  TempDir dir("cli_ids");
  writeQuadScene(dir);
  const CliResult r = runCli(dir, {"render", "quads.json", "-o", "out.png", "--primitive-ids", "ids.tif"});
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

TEST(Cli, PrimitiveIdsAreIndependentOfThreadsAndTiles) {
  TempDir dir("cli_ids_threads");
  writeQuadScene(dir);
  for (const auto& [threads, tile] : {std::pair{"1", "8"}, std::pair{"3", "16"}}) {
    const CliResult r = runCli(dir, {"render", "quads.json", "-o", "out.exr", "--primitive-ids", "ids.exr",
                                     "--threads", threads, "--tile-size", tile});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    expectIds(dir / "ids.exr", kWidth, kHeight, 0.0, 24.0);
  }
}

TEST(Cli, SizeScalesViewAndKeepsVerticalExtent) {
  TempDir dir("cli_size");
  writeQuadScene(dir);
  // Same aspect ratio: every scene unit becomes 2x2 pixels.
  CliResult r = runCli(dir, {"render", "quads.json", "-o", "out.png", "--size", "48x32", "--primitive-ids", "a.tif"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  expectIds(dir / "a.tif", 48, 32, 0.0, 24.0);
  // Twice as wide relative to its height: the vertical extent 0..16 stays,
  // the horizontal one doubles about the centre x = 12, to -12..36.
  r = runCli(dir, {"render", "quads.json", "-o", "out.png", "--size", "48x16", "--primitive-ids", "b.tif"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  expectIds(dir / "b.tif", 48, 16, -12.0, 36.0);
}

TEST(Cli, StatsJsonReportsTheFrame) {
  TempDir dir("cli_stats");
  writeQuadScene(dir);
  const CliResult r =
      runCli(dir, {"render", "quads.json", "-o", "out.png", "--threads", "2", "--repeat", "3", "--stats", "-"});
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

// Every zlib level stores the same pixels (PNG is lossless); 10 is out of range.
TEST(Cli, PngCompressionLevelsGiveTheSamePixels) {
  TempDir dir("cli_png_compression");
  ASSERT_EQ(runCli(dir, {"render", "-o", "fast.png", "--size", "64x48"}).exitCode, 0);
  for (const char* level : {"0", "9"}) {
    const std::string out = std::string("level") + level + ".png";
    const CliResult r = runCli(dir, {"render", "-o", out, "--size", "64x48", "--png-compression", level});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(readImage(dir / out).pixels, readImage(dir / "fast.png").pixels) << level;
  }
  const CliResult bad = runCli(dir, {"render", "-o", "x.png", "--png-compression", "10"});
  EXPECT_EQ(bad.exitCode, 2);
  EXPECT_TRUE(contains(bad.err, "--png-compression")) << bad.err;
}

TEST(Cli, StatsFileAndDefaultScene) {
  TempDir dir("cli_stats_file");
  const CliResult r = runCli(dir, {"render", "-o", "sphere.png", "--size", "64x48", "--srgb", "--stats", "s.json"});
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

// --- Never losing data -------------------------------------------------------

// A full disk, simulated by a 4 KiB file-size limit: each format's write must
// fail with exit 1, name the file, keep the previous file and leave no
// temporary. (OpenImageIO's PNG writer ignores its write errors; the PNG is
// encoded in memory and written by Tessera, which checks them.)
TEST(Cli, FullDiskKeepsPreviousImageInEveryFormat) {
  TempDir dir("cli_full_disk");
  for (const char* name : {"out.png", "out.exr", "out.tif"}) {
    writeFile(dir / name, "previous");
    const CliResult r = runCliWithFileSizeLimit(dir, {"render", "-o", name, "--size", "256x256"}, 4096);
    EXPECT_EQ(r.exitCode, 1) << name << ": " << r.err;
    EXPECT_TRUE(contains(r.err, name)) << r.err;
    EXPECT_TRUE(sameText(dir / name, "previous")) << name;
  }
  EXPECT_EQ(dir.entryCount(), 3u);  // no temporary left behind
  // The limit is what fails: without it, the same command writes the image.
  const CliResult ok = runCliWithFileSizeLimit(dir, {"render", "-o", "out.png", "--size", "256x256"}, RLIM_INFINITY);
  EXPECT_EQ(ok.exitCode, 0) << ok.err;
  EXPECT_EQ(readImage(dir / "out.png").width, 256);
}

// An output naming an input or another output, however spelt, is a usage
// error before anything is written: every file keeps its bytes.
TEST(Cli, OutputNamingAnInputOrAnotherOutputIsUsageError) {
  TempDir dir("cli_output_is_input");
  writeQuadScene(dir);
  fs::create_directory(dir / "sub");
  fs::create_symlink("quads.json", dir / "link.json");
  fs::create_hard_link(dir / "quads.json", dir / "hard.json");
  fs::copy_file(dir / "quads.json", dir / "scene.tif");
  writeFile(dir / "ids.tif", "previous ids");
  fs::create_symlink("ids.tif", dir / "ids-link.tif");
  const std::string scene = readFile(dir / "quads.json");
  const std::string mesh = readFile(dir / "a.obj");
  struct Case {
    std::vector<std::string> args;
    std::string mentions;
  };
  const std::vector<Case> cases = {
      {{"render", "quads.json", "-o", "out.png", "--stats", "quads.json"}, "scene file"},
      {{"render", "quads.json", "-o", "out.png", "--stats", "sub/../link.json"}, "scene file"},
      {{"render", "quads.json", "-o", "out.png", "--stats", "hard.json"}, "scene file"},
      {{"render", "scene.tif", "-o", "./scene.tif"}, "scene file"},
      {{"render", "quads.json", "-o", "out.png", "--primitive-ids", "scene.tif", "--stats", "a.obj"}, "objects[0]"},
      {{"render", "quads.json", "-o", "out.png", "--stats", "./out.png"}, "--stats"},
      {{"render", "quads.json", "-o", "ids-link.tif", "--primitive-ids", "ids.tif"}, "--primitive-ids"},
  };
  for (const Case& c : cases) {
    const CliResult r = runCli(dir, c.args);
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
TEST(Cli, FailingOutputReplacesNoOtherOutput) {
  TempDir dir("cli_all_or_nothing");
  writeQuadScene(dir);
  writeFile(dir / "out.png", "previous image");
  writeFile(dir / "ids.tif", "previous ids");
  for (const std::vector<std::string>& failing :
       {std::vector<std::string>{"--primitive-ids", "ids.tif", "--stats", "no_dir/s.json"},
        std::vector<std::string>{"--primitive-ids", "no_dir/ids.tif", "--stats", "s.json"}}) {
    std::vector<std::string> args = {"render", "quads.json", "-o", "out.png"};
    args.insert(args.end(), failing.begin(), failing.end());
    const CliResult r = runCli(dir, args);
    EXPECT_EQ(r.exitCode, 1) << r.err;
    EXPECT_TRUE(contains(r.err, "no_dir")) << r.err;
    EXPECT_TRUE(sameText(dir / "out.png", "previous image"));
    EXPECT_TRUE(sameText(dir / "ids.tif", "previous ids"));
    EXPECT_FALSE(fs::exists(dir / "s.json"));
  }
  // A write that fails part-way: under a 16 KiB file-size limit the image
  // (one flat colour, under 1 KiB as PNG) is staged, then the primitive IDs
  // (a different triangle at nearly every pixel, about 75 KiB) fail. The
  // staged image must not replace out.png.
  writeFile(dir / "flat.json", R"({
  "image": {"width": 256, "height": 256},
  "camera": {"type": "orthographic", "left": -1, "right": 1, "bottom": -1, "top": 1},
  "global_ambient": [0, 0, 0],
  "materials": {"glow": {"emission": [1, 0.5, 0], "ambient": [0, 0, 0], "diffuse": [0, 0, 0]}},
  "objects": [{"mesh": {"plane": {"size": 2, "subdivisions": 128}}, "material": "glow"}]
})");
  const CliResult r = runCliWithFileSizeLimit(
      dir, {"render", "flat.json", "-o", "out.png", "--primitive-ids", "ids.tif"}, 16384);
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "ids.tif")) << r.err;
  EXPECT_TRUE(sameText(dir / "out.png", "previous image"));
  EXPECT_TRUE(sameText(dir / "ids.tif", "previous ids"));
  EXPECT_EQ(dir.entryCount(), 6u);  // quads.json, a.obj, b.obj, flat.json, out.png, ids.tif
}

// Inputs that are not regular files: each gets exit 1 and a message saying
// what the path is, promptly. `timeout` guards the FIFOs, whose open() would
// block forever waiting for a writer: a hang shows as exit 124.
TEST(Cli, NonRegularInputsAreRefusedNotHungOn) {
  TempDir dir("cli_non_regular");
  ASSERT_EQ(::mkfifo((dir / "fifo.json").c_str(), 0600), 0);
  ASSERT_EQ(::mkfifo((dir / "fifo.obj").c_str(), 0600), 0);
  fs::create_directory(dir / "folder.json");
  fs::create_symlink("loop-b.obj", dir / "loop-a.obj");
  fs::create_symlink("loop-a.obj", dir / "loop-b.obj");
  auto sceneWithMesh = [&](const std::string& name, const std::string& mesh) {
    writeFile(dir / name, R"({"camera": {"type": "orthographic"}, "objects": [{"mesh": ")" + mesh + R"("}]})");
    return name;
  };
  struct Case {
    std::string scene, mentions;
  };
  const std::vector<Case> cases = {
      {"fifo.json", "not a regular file (a FIFO)"},
      {"/dev/zero", "not a regular file (a character device)"},
      {"folder.json", "is a directory"},
      {sceneWithMesh("fifo-mesh.json", "fifo.obj"), "objects[0].mesh: mesh file"},
      {sceneWithMesh("loop-mesh.json", "loop-a.obj"), "symlink loop"},
  };
  for (const Case& c : cases) {
    const CliResult r = runCli(dir, {"render", c.scene, "-o", "out.png"}, "timeout 60");
    EXPECT_EQ(r.exitCode, 1) << c.scene << ": " << r.err;
    EXPECT_TRUE(contains(r.err, c.mentions)) << r.err;
    EXPECT_FALSE(contains(r.err, "bad_alloc")) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "out.png"));
}

// --isa picks the back end, --stats names it, and every target the CPU
// has writes the same bytes.
TEST(Cli, IsaOptionIsReportedAndEveryTargetWritesTheSameImage) {
  TempDir dir("cli_isa");
  writeQuadScene(dir);
  std::string scalarImage;
  for (raster::Isa isa : raster::kAllIsas) {
    if (!raster::cpuSupports(isa)) continue;
    const std::string name(raster::isaName(isa));
    const CliResult r = runCli(dir, {"render", "quads.json", "-o", name + ".png", "--isa", name, "--stats", "-"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    EXPECT_EQ(nlohmann::json::parse(r.out).at("isa"), name);
    const std::string image = readFile(dir / (name + ".png"));
    if (isa == raster::Isa::Scalar) scalarImage = image;
    EXPECT_EQ(image, scalarImage) << name;
  }
  // TESSERA_ISA is the default when --isa is absent.
  const CliResult fromEnv = runCli(dir, {"render", "quads.json", "-o", "env.png", "--stats", "-"}, "env TESSERA_ISA=scalar");
  ASSERT_EQ(fromEnv.exitCode, 0) << fromEnv.err;
  EXPECT_EQ(nlohmann::json::parse(fromEnv.out).at("isa"), "scalar");
}

TEST(Cli, UnknownIsaIsAUsageErrorNamingWhereItCameFrom) {
  TempDir dir("cli_isa_bad");
  writeQuadScene(dir);
  CliResult r = runCli(dir, {"render", "quads.json", "-o", "out.png", "--isa", "avx9"});
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(contains(r.err, "--isa")) << r.err;
  EXPECT_TRUE(contains(r.err, "avx9")) << r.err;
  r = runCli(dir, {"render", "quads.json", "-o", "out.png"}, "env TESSERA_ISA=neon");
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(contains(r.err, "TESSERA_ISA")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.png"));
}

// One binary for every x86-64 machine: under qemu's emulation of a CPU with
// SSE4.2 and no AVX (Intel Nehalem), auto picks sse4, asking for avx2 is a
// clear error, and the image is byte for byte the native one. Skipped where
// Debian's qemu-user is not installed.
TEST(Cli, RunsOnAnSse4OnlyCpuWithTheSameBytes) {
  if (std::system("command -v qemu-x86_64 >/dev/null 2>&1") != 0) GTEST_SKIP() << "qemu-x86_64 not installed";
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  // qemu-user backs the sanitizer's terabytes of shadow memory with real
  // pages: under ASan the emulated `tessera` (even `--version`) grew to
  // 23.8 GB and was OOM-killed (status 137). The Release build runs this test.
  GTEST_SKIP() << "a sanitized binary does not run under qemu-user";
#endif
  TempDir dir("cli_isa_qemu");
  writeQuadScene(dir);
  const std::string qemu = "qemu-x86_64 -cpu Nehalem";
  CliResult r = runCli(dir, {"render", "quads.json", "-o", "sse4.png", "--stats", "-"}, qemu);
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(nlohmann::json::parse(r.out).at("isa"), "sse4");
  r = runCli(dir, {"render", "quads.json", "-o", "x.png", "--isa", "avx2"}, qemu);
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_TRUE(contains(r.err, "does not support avx2")) << r.err;
  r = runCli(dir, {"render", "quads.json", "-o", "native.png", "--isa", "scalar"});
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_EQ(readFile(dir / "sse4.png"), readFile(dir / "native.png"));
}

// --max-memory: the estimate before allocation, on both sides of the limit.
// The built-in scene at 1000x1000 needs far more than 100 MiB (the process
// baseline alone is 160 MiB) and far less than 4 GiB.
TEST(Cli, MaxMemoryRefusesPastTheLimitAndRendersWithin) {
  TempDir dir("cli_max_memory");
  const CliResult over = runCli(dir, {"render", "-o", "out.png", "--size", "1000x1000", "--max-memory", "100M"});
  EXPECT_EQ(over.exitCode, 1) << over.err;
  EXPECT_TRUE(contains(over.err, "(built-in scene): image: rendering 1000x1000 pixels needs about")) << over.err;
  EXPECT_TRUE(contains(over.err, "more than the memory limit of 100 MiB (--max-memory)")) << over.err;
  EXPECT_FALSE(fs::exists(dir / "out.png"));

  const CliResult within = runCli(dir, {"render", "-o", "out.png", "--size", "1000x1000", "--max-memory", "4G"});
  EXPECT_EQ(within.exitCode, 0) << within.err;
  EXPECT_TRUE(fs::exists(dir / "out.png"));

  const CliResult bad = runCli(dir, {"render", "-o", "bad.png", "--max-memory", "12Q"});
  EXPECT_EQ(bad.exitCode, 2) << bad.err;
  EXPECT_TRUE(contains(bad.err, "--max-memory: '12Q' is not a memory size")) << bad.err;
}

// The issue's "40 maximal spheres": each is 4,192,258 vertices and 8,384,512
// triangles, about 288 MiB loaded and prepared, so under --max-memory 512M
// the first fits (160 + 288 MiB) and the second is refused before it is built.
TEST(Cli, ManyMaximalSpheresAreRefusedNamingTheObjectNotBadAlloc) {
  TempDir dir("cli_max_spheres");
  std::string objects;
  for (int i = 0; i < 40; ++i) {
    objects += std::string(i ? ", " : "") + R"({"mesh": {"sphere": {"stacks": 2048, "slices": 2048}}})";
  }
  writeFile(dir / "spheres.json", R"({"camera": {"type": "orthographic"}, "objects": [)" + objects + "]}");
  const CliResult r = runCli(dir, {"render", "spheres.json", "-o", "out.png", "--max-memory", "512M"});
  EXPECT_EQ(r.exitCode, 1) << r.err;
  EXPECT_TRUE(contains(r.err, "spheres.json: objects[1].mesh.sphere: the shape of 4192258 vertices")) << r.err;
  EXPECT_TRUE(contains(r.err, "more than the memory limit of 512 MiB (--max-memory)")) << r.err;
  EXPECT_FALSE(contains(r.err, "bad_alloc")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.png"));
}

}  // namespace
}  // namespace tessera::scenes
