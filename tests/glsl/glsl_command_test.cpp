// `tessera glsl` end to end: the files it writes, byte-identical output for
// the same scene, help and usage errors.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/temp_dir.h"

namespace {

namespace fs = std::filesystem;

int runCli(const std::string& arguments, const fs::path& log) {
  const std::string command = std::string(TESSERA_CLI) + " " + arguments + " > " + log.string() + " 2>&1";
  const int status = std::system(command.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(GlslCommand, WritesShadersAndUniformsByteIdenticallyEachRun) {
  tessera::testing::TempDir dir("glsl_command");
  const std::string scene = std::string(TESSERA_SOURCE_DIR) + "/scenes/multi-object.json";
  ASSERT_EQ(runCli("glsl " + scene + " -o " + (dir / "a").string(), dir / "log"), 0) << readFile(dir / "log");
  ASSERT_EQ(runCli("glsl " + scene + " -o " + (dir / "b").string(), dir / "log"), 0) << readFile(dir / "log");
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir / "a")) {
    EXPECT_EQ(readFile(entry.path()), readFile(dir / "b" / entry.path().filename())) << entry.path();
    ++files;
  }
  EXPECT_EQ(files, 5 * 4 + 1);  // 5 objects x 4 shaders + uniforms.json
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

TEST(GlslCommand, HelpAndUsageErrors) {
  tessera::testing::TempDir dir("glsl_command_usage");
  EXPECT_EQ(runCli("glsl --help", dir / "log"), 0);
  EXPECT_NE(readFile(dir / "log").find("usage: tessera glsl SCENE.json -o DIR"), std::string::npos);
  EXPECT_EQ(runCli("glsl", dir / "log"), 2);
  EXPECT_EQ(runCli("glsl " + std::string(TESSERA_SOURCE_DIR) + "/scenes/default.json", dir / "log"), 2);
  EXPECT_EQ(runCli("glsl " + (dir / "missing.json").string() + " -o " + (dir / "out").string(), dir / "log"), 1);
  EXPECT_EQ(runCli("--help", dir / "log"), 0);
  EXPECT_NE(readFile(dir / "log").find("tessera glsl"), std::string::npos);
}

}  // namespace
