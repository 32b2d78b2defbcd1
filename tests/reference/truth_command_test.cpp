// `tessera truth` in-process (runTruthCommand) and through the built binary:
// exit status, messages, and the image it writes (alpha = coverage).
#include "reference/truth_command.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "image/image_io.h"

#include "tests/support/help_check.h"
#include "tests/support/in_process.h"
#include "tests/support/temp_dir.h"

namespace tessera::reference {
namespace {

namespace fs = std::filesystem;
using tessera::testing::TempDir;

void writeFile(const fs::path& path, const std::string& text) { std::ofstream(path) << text; }

using Result = tessera::testing::CommandResult;

Result run(const std::vector<std::string>& args) { return tessera::testing::runInProcess(runTruthCommand, args); }

constexpr const char* kSphereScene = R"({
  "image": {"width": 40, "height": 30, "background": [0.1, 0.2, 0.3, 1]},
  "camera": {"type": "perspective", "eye": [0, 0, 4], "target": [0, 0, 0], "fovy": 45},
  "lights": [{"position": [1, 2, 3, 1], "ambient": [0.1, 0.1, 0.1]}],
  "objects": [{"mesh": {"sphere": {"radius": 1}}}, MORE]
})";

std::string sphereScene(const std::string& more) {
  std::string s = kSphereScene;
  const std::size_t at = s.find(", MORE");
  return s.replace(at, 6, more);
}

TEST(TruthCommand, WritesTheTruthWithCoverageInAlpha) {
  TempDir dir("truth_command_writes");
  writeFile(dir / "scene.json", sphereScene(""));
  const fs::path out = dir / "truth.exr";
  const Result r = run({(dir / "scene.json").string(), "-o", out.string(), "--size", "33x25", "--threads", "2"});
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("ground truth 33x25"), std::string::npos) << r.err;
  const image::Image image = image::readImage(out);
  ASSERT_EQ(image.width, 33);
  ASSERT_EQ(image.height, 25);
  ASSERT_EQ(image.channels, 4);
  EXPECT_EQ(image.at(16, 12, 3), 1.0f);  // the sphere covers the centre
  EXPECT_GT(image.at(16, 12, 0), 0.5f);
  EXPECT_EQ(image.at(0, 0, 3), 0.0f);  // the corner is background
  EXPECT_FLOAT_EQ(image.at(0, 0, 2), 0.3f);
}

TEST(TruthCommand, AMeshObjectIsAnErrorNamingIt) {
  TempDir dir("truth_command_mesh");
  writeFile(dir / "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const fs::path scene = dir / "scene.json";
  writeFile(scene, sphereScene(R"(, {"mesh": {"plane": {}}}, {"mesh": "tri.obj"})"));
  const Result r = run({scene.string(), "-o", (dir / "truth.exr").string()});
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find(scene.string() + ": objects[2].mesh: ground truth supports sphere, plane, cube, torus; "
                                        "not mesh files"),
            std::string::npos)
      << r.err;
  EXPECT_FALSE(fs::exists(dir / "truth.exr"));
}

TEST(TruthCommand, UsageErrorsAndHelp) {
  EXPECT_EQ(run({"scene.json"}).status, 2);                         // no -o
  EXPECT_EQ(run({"-o", "x.exr", "--size", "10"}).status, 2);        // not WxH
  EXPECT_EQ(run({"-o", "x.jpg"}).status, 2);                        // unsupported format
  EXPECT_EQ(run({"-o", "x.exr", "--frobnicate"}).status, 2);        // unknown option
  const Result help = run({"--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_TRUE(help.out.starts_with("usage: tessera truth [SCENE.json] -o OUT [options]\n")) << help.out;
  EXPECT_EQ(help.out, truthHelp());
  EXPECT_EQ(run({"missing.json", "-o", "x.exr"}).status, 1);
}

// The generated help lists every option (written out here by hand), and the
// parser knows each one.
TEST(TruthArguments, HelpListsEveryOption) {
  tessera::testing::expectHelpListsExactly(truthHelp(), {"-o", "--output", "--size", "--threads", "-h", "--help"},
                                           tessera::testing::messageOf([](const std::vector<std::string>& args) {
                                             return parseTruthArguments(args);
                                           }));
}

TEST(TruthArguments, OptionsDefaultsAndRepeats) {
  const TruthOptions d = parseTruthArguments(std::vector<std::string>{"-o", "t.exr"});
  EXPECT_FALSE(d.scene);
  EXPECT_FALSE(d.size);
  EXPECT_EQ(d.threads, 0);
  const TruthOptions o =
      parseTruthArguments(std::vector<std::string>{"s.json", "--output=t.png", "--size", "16x12", "--threads", "2"});
  EXPECT_EQ(o.scene, fs::path("s.json"));
  EXPECT_EQ(o.output, fs::path("t.png"));
  EXPECT_EQ(o.size, (std::pair{16, 12}));
  EXPECT_EQ(o.threads, 2);
  const Result repeated = run({"-o", "a.exr", "--threads", "1", "--threads", "2"});
  EXPECT_EQ(repeated.status, 2);
  EXPECT_EQ(repeated.err, "tessera: --threads is given more than once\n");
  EXPECT_EQ(run({"-o", "a.exr", "--size"}).err, "tessera: --size needs a value (see tessera truth --help)\n");
}

TEST(TruthCommand, TheTesseraBinaryDispatchesToIt) {
  TempDir dir("truth_command_cli");
  const std::string cli = TESSERA_CLI;
  EXPECT_EQ(std::system((cli + " truth --help > " + (dir / "help.txt").string()).c_str()), 0);
  std::ifstream help(dir / "help.txt");
  std::stringstream text;
  text << help.rdbuf();
  EXPECT_NE(text.str().find("usage: tessera truth"), std::string::npos);
  EXPECT_EQ(std::system((cli + " truth -o " + (dir / "t.png").string() + " --size 16x12 2> /dev/null").c_str()), 0);
  EXPECT_TRUE(fs::exists(dir / "t.png"));
}

}  // namespace
}  // namespace tessera::reference
