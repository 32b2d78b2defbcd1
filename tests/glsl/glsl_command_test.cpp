// `tessera glsl`: the files it writes, byte-identical output for the same
// scene, help and usage errors — in-process (runGlslCommand,
// parseGlslArguments), and once through the built binary.
#include "glsl/glsl_command.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/usage_error.h"

#include "tests/support/cli_process.h"
#include "tests/support/help_check.h"
#include "tests/support/in_process.h"
#include "tests/support/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using tessera::testing::TempDir;

using Result = tessera::testing::CommandResult;

Result run(const std::vector<std::string>& args) {
  return tessera::testing::runInProcess(tessera::glsl::runGlslCommand, args);
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(GlslCommand, WritesShadersAndUniformsByteIdenticallyEachRun) {
  TempDir dir("glsl_command");
  const std::string scene = std::string(TESSERA_SOURCE_DIR) + "/scenes/multi-object.json";
  Result r = run({scene, "-o", (dir / "a").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  r = run({scene, "--output=" + (dir / "b").string()});
  ASSERT_EQ(r.status, 0) << r.err;
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir / "a")) {
    EXPECT_EQ(readFile(entry.path()), readFile(dir / "b" / entry.path().filename())) << entry.path();
    ++files;
  }
  EXPECT_EQ(files, 5 * 5 + 1);  // 5 objects x (4 shaders + geometry) + uniforms.json
  const nlohmann::json j = nlohmann::json::parse(readFile(dir / "a" / "uniforms.json"));
  ASSERT_EQ(j["programs"].size(), 5u);
  EXPECT_EQ(j["programs"][1]["two_sided"], true);  // the panel with a back material
  EXPECT_EQ(j["programs"][3]["shading"], "gouraud");
  EXPECT_EQ(j["programs"][4]["shading"], "flat");
  EXPECT_EQ(j["programs"][4]["vertex_layout"]["indexed"], false);
  EXPECT_EQ(j["raster"]["cull"], "none");
  EXPECT_TRUE(readFile(dir / "a" / "object0.330.frag").starts_with("#version 330 core\n"));
  EXPECT_TRUE(readFile(dir / "a" / "object0.450.frag").starts_with("#version 450\n"));
}

TEST(GlslArguments, OptionsAndUsageErrors) {
  const tessera::glsl::GlslOptions o =
      tessera::glsl::parseGlslArguments(std::vector<std::string>{"s.json", "-o", "dir", "--size", "64x48"});
  EXPECT_EQ(o.scene, fs::path("s.json"));
  EXPECT_EQ(o.output, fs::path("dir"));
  EXPECT_EQ(o.size, (std::pair{64, 48}));
  auto message = [](const std::vector<std::string>& args) -> std::string {
    try {
      tessera::glsl::parseGlslArguments(args);
    } catch (const tessera::cli::UsageError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_EQ(message({}), "missing SCENE.json");
  EXPECT_EQ(message({"s.json"}), "missing -o DIR (the output directory)");
  EXPECT_EQ(message({"s.json", "-o", "a", "-o", "b"}), "-o/--output is given more than once");
  EXPECT_EQ(message({"s.json", "-o", "a", "--size", "64x48", "--size", "64x48"}), "--size is given more than once");
  EXPECT_EQ(message({"s.json", "t.json", "-o", "a"}), "unexpected argument 't.json' (see tessera glsl --help)");
  EXPECT_EQ(message({"s.json", "-o", "a", "--size", "0x1"}), "--size width: 0 is out of range 1..16384");
}

TEST(GlslCommand, HelpAndErrorsInProcess) {
  TempDir dir("glsl_command_usage");
  const Result help = run({"--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_TRUE(help.out.starts_with("usage: tessera glsl SCENE.json -o DIR [options]\n")) << help.out;
  EXPECT_EQ(help.out, tessera::glsl::glslHelp());
  // The generated help lists every option (written out here by hand), and
  // the parser knows each one.
  tessera::testing::expectHelpListsExactly(tessera::glsl::glslHelp(), {"-o", "--output", "--size", "-h", "--help"},
                                           tessera::testing::messageOf([](const std::vector<std::string>& args) {
                                             return tessera::glsl::parseGlslArguments(args);
                                           }));
  EXPECT_EQ(run({}).status, 2);
  EXPECT_EQ(run({std::string(TESSERA_SOURCE_DIR) + "/scenes/default.json"}).status, 2);
  const Result missing = run({(dir / "missing.json").string(), "-o", (dir / "out").string()});
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("missing.json"), std::string::npos) << missing.err;
}

// The binary hands `glsl` to runGlslCommand: its help and exit status.
TEST(GlslCommand, TheTesseraBinaryDispatchesToIt) {
  TempDir dir("glsl_command_cli");
  const tessera::testing::CliResult help = tessera::testing::runCli(dir, {"glsl", "--help"});
  EXPECT_EQ(help.exitCode, 0);
  EXPECT_TRUE(help.out.starts_with("usage: tessera glsl SCENE.json -o DIR")) << help.out;
  EXPECT_EQ(tessera::testing::runCli(dir, {"glsl"}).exitCode, 2);
}

}  // namespace
