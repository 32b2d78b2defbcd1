// `tessera info`: the features listed are the ones the scene's data turns
// on, checked against scenes whose features are known by construction (the
// lecture's sphere has specular and no attenuation or cone; a specular of 0
// turns specular off, an attenuation or a spot cone turns those on); counts
// against the render's own triangle count; JSON and usage errors.
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "app/info_command.h"
#include "tests/support/in_process.h"
#include "tests/support/temp_dir.h"

namespace tessera::app {
namespace {

using tessera::testing::TempDir;

tessera::testing::CommandResult info(const std::vector<std::string>& args) {
  return tessera::testing::runInProcess(infoCommand, args);
}

nlohmann::json defaultScene() {
  return nlohmann::json::parse(tessera::testing::readWholeFile(std::string(TESSERA_SOURCE_DIR) + "/scenes/default.json"));
}

// The JSON report of `scene` written to `dir`.
nlohmann::json reportOf(const TempDir& dir, const nlohmann::json& scene) {
  const std::string file = (dir / "scene.json").string();
  {
    std::ofstream(file) << scene.dump();
  }
  const auto r = info({file, "--json", "--threads", "2"});
  EXPECT_EQ(r.status, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

TEST(InfoCommand, FeaturesFollowTheSceneData) {
  TempDir dir("info_features");
  nlohmann::json scene = defaultScene();
  nlohmann::json f = reportOf(dir, scene)["objects"][0]["features"];
  EXPECT_EQ(f["specular"], true);  // the lecture's material: reflect_specular 1
  EXPECT_EQ(f["attenuation"], false);
  EXPECT_EQ(f["spot"], false);

  for (auto& m : scene["materials"].items()) m.value()["specular"] = {0, 0, 0, 1};
  f = reportOf(dir, scene)["objects"][0]["features"];
  EXPECT_EQ(f["specular"], false);

  scene["lights"][0]["attenuation"] = {1, 0.1, 0};
  scene["lights"][0]["spot"] = {{"direction", {0, 0, -1}}, {"cutoff", 30}, {"exponent", 2}};
  f = reportOf(dir, scene)["objects"][0]["features"];
  EXPECT_EQ(f["attenuation"], true);
  EXPECT_EQ(f["spot"], true);
}

TEST(InfoCommand, CountsPathsAndTheTarget) {
  const std::string file = std::string(TESSERA_SOURCE_DIR) + "/scenes/multi-object.json";
  const auto r = info({file, "--json", "--isa", "scalar", "--size", "64x48"});
  ASSERT_EQ(r.status, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["isa"], "scalar");
  EXPECT_EQ(j["width"], 64);
  ASSERT_EQ(j["objects"].size(), 5u);
  EXPECT_EQ(j["objects"][1]["two_sided"], true);  // the panel with a back material
  EXPECT_EQ(j["objects"][3]["shading"], "gouraud");
  EXPECT_EQ(j["objects"][4]["shading"], "flat");
  EXPECT_EQ(j["objects"][4]["triangles"], 12);  // a cube: 6 faces x 2
  EXPECT_EQ(j["objects"][4]["vertices"], 24);   // 4 per face, each face its own normal
  std::uint64_t triangles = 0;
  for (const auto& o : j["objects"]) triangles += o["triangles"].get<std::uint64_t>();
  EXPECT_EQ(triangles, 17868u);  // `tessera render` of this scene reports 17868 triangles
  EXPECT_GT(j["memory"]["total"].get<std::uint64_t>(), j["memory"]["framebuffer"].get<std::uint64_t>());
  const auto text = info({file});
  EXPECT_EQ(text.status, 0);
  EXPECT_NE(text.out.find("object 3 (torus): gouraud, 4096 triangles"), std::string::npos) << text.out;
}

TEST(InfoCommand, ErrorsAndHelp) {
  EXPECT_EQ(info({}).status, 2);
  EXPECT_EQ(info({"x.json", "--threads", "0"}).status, 2);
  EXPECT_EQ(info({"x.json", "--isa", "mmx"}).status, 2);
  const auto missing = info({"/nonexistent/scene.json"});
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("/nonexistent/scene.json"), std::string::npos) << missing.err;
  const auto help = info({"--help"});
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.out.find("--json"), std::string::npos);
}

}  // namespace
}  // namespace tessera::app
