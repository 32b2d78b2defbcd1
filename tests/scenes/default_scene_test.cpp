// default_scene_test.cpp — the built-in scene holds the lecture's values
// (written out here from the lecture's text), scenes/default.json describes
// the same scene, and every reference scene under scenes/ parses.
#include "scenes/default_scene.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "scenes/scene_file.h"

namespace tessera::scenes {
namespace {

namespace fs = std::filesystem;

void expectMatNear(const glm::mat4& a, const glm::mat4& b) {
  for (int c = 0; c < 4; ++c) {
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(a[c][r], b[c][r], 1e-6f) << "[" << c << "][" << r << "]";  // float trig
  }
}

TEST(DefaultScene, LectureValues) {
  const Scene s = defaultScene();
  EXPECT_TRUE(s.file.empty());
  EXPECT_EQ(s.image.width, 800);
  EXPECT_EQ(s.image.height, 600);
  ASSERT_EQ(s.lighting.lights.size(), 1u);
  const shading::Light& light = s.lighting.lights[0];
  // Lecture, "Specifying Lighting Parameter".
  EXPECT_EQ(light.ambient, glm::vec4(0.1f, 0.1f, 0.1f, 1.0f));
  EXPECT_EQ(light.diffuse, glm::vec4(1.0f, 1.0f, 1.0f, 1.0f));
  EXPECT_EQ(light.specular, glm::vec4(1.0f, 1.0f, 1.0f, 1.0f));
  EXPECT_EQ(light.position, glm::vec4(1.0f, 2.0f, 3.0f, 1.0f));
  EXPECT_FALSE(light.spot.has_value());
  ASSERT_EQ(s.objects.size(), 1u);
  const SceneObject& sphere = s.objects[0];
  // Lecture, material example.
  EXPECT_EQ(sphere.surface.front.ambient, glm::vec4(0.2f, 0.2f, 0.2f, 1.0f));
  EXPECT_EQ(sphere.surface.front.diffuse, glm::vec4(1.0f, 0.8f, 0.0f, 1.0f));
  EXPECT_EQ(sphere.surface.front.specular, glm::vec4(1.0f, 1.0f, 1.0f, 1.0f));
  EXPECT_GE(sphere.surface.front.shininess, 100.0f);  // lecture: 100-500 for metallic
  EXPECT_LE(sphere.surface.front.shininess, 500.0f);
  EXPECT_EQ(sphere.surface.path, shading::ShadingPath::Phong);
  // 64 x 128 parametric sphere with analytic normals.
  EXPECT_EQ(sphere.mesh.positions.size(), std::size_t(2 + 63 * 128));
  EXPECT_EQ(sphere.mesh.normals.size(), sphere.mesh.positions.size());
  // The sphere is in front of the camera: its centre projects to the image centre, inside the depth range.
  const glm::vec4 clip = s.camera.clipFromEye * s.camera.eyeFromWorld * sphere.worldFromModel * glm::vec4(0, 0, 0, 1);
  EXPECT_GT(clip.w, 0.0f);
  EXPECT_NEAR(clip.x / clip.w, 0.0f, 1e-6f);
  EXPECT_NEAR(clip.y / clip.w, 0.0f, 1e-6f);
  EXPECT_LT(std::abs(clip.z / clip.w), 1.0f);
}

TEST(DefaultScene, MatchesDefaultJson) {
  const Scene a = defaultScene();
  const Scene b = loadSceneFile(fs::path(TESSERA_SOURCE_DIR) / "scenes" / "default.json");
  EXPECT_EQ(a.image.width, b.image.width);
  EXPECT_EQ(a.image.height, b.image.height);
  EXPECT_EQ(a.image.background, b.image.background);
  expectMatNear(a.camera.eyeFromWorld, b.camera.eyeFromWorld);
  expectMatNear(a.camera.clipFromEye, b.camera.clipFromEye);
  EXPECT_EQ(a.raster.cull, b.raster.cull);
  EXPECT_EQ(a.lighting.globalAmbient, b.lighting.globalAmbient);
  EXPECT_EQ(a.lighting.specularModel, b.lighting.specularModel);
  ASSERT_EQ(b.lighting.lights.size(), 1u);
  EXPECT_EQ(a.lighting.lights[0].position, b.lighting.lights[0].position);
  EXPECT_EQ(a.lighting.lights[0].ambient, b.lighting.lights[0].ambient);
  EXPECT_EQ(a.lighting.lights[0].frame, b.lighting.lights[0].frame);
  ASSERT_EQ(b.objects.size(), 1u);
  EXPECT_EQ(a.objects[0].mesh.positions, b.objects[0].mesh.positions);
  EXPECT_EQ(a.objects[0].mesh.indices, b.objects[0].mesh.indices);
  expectMatNear(a.objects[0].worldFromModel, b.objects[0].worldFromModel);
  EXPECT_EQ(a.objects[0].surface.front.diffuse, b.objects[0].surface.front.diffuse);
  EXPECT_EQ(a.objects[0].surface.front.shininess, b.objects[0].surface.front.shininess);
  EXPECT_EQ(a.objects[0].surface.path, b.objects[0].surface.path);
}

TEST(ReferenceScenes, EveryScenesJsonParses) {
  int parsed = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(TESSERA_SOURCE_DIR) / "scenes")) {
    if (entry.path().extension() != ".json") continue;
    if (entry.path().filename() == "bunny.json" && !fs::exists("/usr/share/glmark2/models/bunny.obj")) continue;
    SCOPED_TRACE(entry.path().string());
    const Scene s = loadSceneFile(entry.path());
    EXPECT_FALSE(s.objects.empty());
    EXPECT_FALSE(s.lighting.lights.empty());
    ++parsed;
  }
  EXPECT_GE(parsed, 8);
}

}  // namespace
}  // namespace tessera::scenes
