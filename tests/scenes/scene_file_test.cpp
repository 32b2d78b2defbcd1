// scene_file_test.cpp — loadSceneFile: every class of bad input gives an
// InputError naming the right file and field; a full valid scene parses to
// hand-written values; camera matrices checked against the OpenGL formulas
// (glFrustum/gluPerspective, glOrtho) written out here; the orthographic
// camera maps scene units to pixels exactly.
#include "scenes/scene_file.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "scenes/shapes.h"

#include "tests/support/temp_dir.h"

namespace tessera::scenes {
namespace {

namespace fs = std::filesystem;

// One directory per test process: ctest -j runs tests of this binary in
// parallel processes, which must not overwrite each other's files.
fs::path testDir() {
  static const tessera::testing::TempDir dir("scene_file_test");
  return dir.path();
}

fs::path writeScene(const std::string& name, const std::string& text) {
  const fs::path file = testDir() / name;
  std::ofstream(file) << text;
  return file;
}

// A minimal valid scene; `extra` is spliced in as further top-level members.
std::string sceneWith(const std::string& extra) {
  const std::string camera = R"("camera": {"type": "perspective", "eye": [0, 0, 5], "target": [0, 0, 0]})";
  return "{" + camera + (extra.empty() ? "" : ", " + extra) + "}";
}

// Loads `text` and expects an InputError whose file is that scene file and whose field is `field`.
void expectError(const std::string& text, const std::string& field, const std::string& messagePart = "") {
  const fs::path file = writeScene("bad.json", text);
  try {
    loadSceneFile(file);
    ADD_FAILURE() << "no error for field " << field << " in " << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file, file.string());
    EXPECT_EQ(e.field, field) << e.what() << "\nscene: " << text;
    if (!messagePart.empty()) {
      EXPECT_NE(std::string(e.what()).find(messagePart), std::string::npos) << e.what();
    }
  }
}

TEST(SceneFile, JsonSyntaxErrorNamesLineAndColumn) {
  expectError("{\n  \"camera\": {\n    \"type\": \"perspective\",\n  }\n}", "", "line 4, column 3");
  expectError("", "", "invalid JSON");
  expectError("[1, 2]", "", "expected an object");
}

TEST(SceneFile, MissingFileNamesTheFile) {
  const fs::path file = testDir() / "does-not-exist.json";
  try {
    loadSceneFile(file);
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.file, file.string());
    EXPECT_EQ(e.field, "");
  }
}

// Only regular files are read as scenes, refused from a stat before any
// open, and at most kMaxSceneFileBytes of them. (A FIFO is tested through
// the CLI, under `timeout`: opening one here would hang the test.)
TEST(SceneFile, NonRegularHugeAndLoopingPathsAreRefusedBeforeReading) {
  auto expectFileError = [](const fs::path& file, const std::string& messagePart) {
    try {
      loadSceneFile(file);
      ADD_FAILURE() << "no error for " << file;
    } catch (const InputError& e) {
      EXPECT_EQ(e.file, file.string());
      EXPECT_EQ(e.field, "");
      EXPECT_NE(std::string(e.what()).find(messagePart), std::string::npos) << e.what();
    }
  };
  expectFileError("/dev/zero", "not a regular file (a character device)");
  expectFileError(testDir(), "is a directory");
  const fs::path huge = writeScene("huge.json", "");
  fs::resize_file(huge, kMaxSceneFileBytes + 1);  // sparse: no disk used
  expectFileError(huge, "more than the limit of " + std::to_string(kMaxSceneFileBytes));
  fs::create_symlink("loop-b.json", testDir() / "loop-a.json");
  fs::create_symlink("loop-a.json", testDir() / "loop-b.json");
  expectFileError(testDir() / "loop-a.json", "symlink loop");
}

TEST(SceneFile, UnknownKeysAreNamed) {
  expectError(sceneWith(R"("camrea": {})"), "camrea", "unknown key 'camrea'");
  expectError(sceneWith(R"("image": {"widht": 10})"), "image.widht");
  expectError(sceneWith(R"("objects": [{"mesh": {"cube": {}}},
      {"mesh": {"cube": {}}, "transform": {"rotate": {"axis": [0, 1, 0], "degrees": 5, "axiss": 1}}}])"),
              "objects[1].transform.rotate.axiss");
  expectError(sceneWith(R"("lights": [{"diffuse": [1, 1, 1], "spot": {"cutof": 10}, "position": [0, 0, 0, 1]}])"),
              "lights[0].spot.cutof");
  expectError(sceneWith(R"("materials": {"gold": {"shinyness": 5}})"), "materials.gold.shinyness");
  expectError(sceneWith(R"("objects": [{"mesh": {"sphere": {"stack": 8}}}])"), "objects[0].mesh.sphere.stack");
  expectError(R"({"camera": {"type": "perspective", "left": 0}})", "camera.left");  // an orthographic key
}

TEST(SceneFile, DuplicateKeysAreNamed) {
  expectError(sceneWith(R"("materials": {"gold": {"shininess": 5, "shininess": 6}})"), "materials.gold.shininess",
              "duplicate key");
  expectError(sceneWith(R"("objects": [{"mesh": {"cube": {}}}, {"mesh": {"cube": {}}, "name": "a", "name": "b"}])"),
              "objects[1].name");
}

TEST(SceneFile, DuplicateKeyFoundAmongManyMembers) {
  std::string materials = "\"materials\": {";
  for (int i = 0; i < 20000; ++i) materials += "\"m" + std::to_string(i) + "\": {}, ";
  expectError(sceneWith(materials + "\"m4321\": {}}"), "materials.m4321", "duplicate key 'm4321'");
}

// The parser's bounds (scene_file.h): each refusal names the field and the limit.
TEST(SceneFileLimits, MembersValuesAndDepth) {
  std::string lights = "\"lights\": [0";
  for (std::size_t i = 0; i < kMaxJsonMembers; ++i) lights += ",0";
  expectError(sceneWith(lights + "]"), "lights", std::to_string(kMaxJsonMembers));
  // Exactly at the limit the parse goes on, to the 8-light check.
  lights = "\"lights\": [0";
  for (std::size_t i = 1; i < kMaxJsonMembers; ++i) lights += ",0";
  expectError(sceneWith(lights + "]"), "lights", "at most 8 lights");

  std::string nested(kMaxJsonDepth, '[');
  nested += std::string(kMaxJsonDepth, ']');
  std::string field = "description";
  for (std::size_t i = 0; i + 1 < kMaxJsonDepth; ++i) field += "[0]";  // the 63 open arrays
  // The root object is one level: kMaxJsonDepth - 1 arrays fit.
  expectError(sceneWith("\"description\": " + nested), field, std::to_string(kMaxJsonDepth));
  expectError(sceneWith("\"description\": " + nested.substr(1, nested.size() - 2)), "description",
              "expected a string");
}

TEST(SceneFile, MissingRequiredKeys) {
  expectError("{}", "camera", "missing");
  expectError(R"({"camera": {"eye": [0, 0, 1]}})", "camera.type");
  expectError(sceneWith(R"("objects": [{"name": "x"}])"), "objects[0].mesh");
  expectError(sceneWith(R"("objects": [{"mesh": {"cube": {}}, "transform": {"rotate": {"degrees": 5}}}])"),
              "objects[0].transform.rotate.axis");
}

TEST(SceneFile, WrongTypes) {
  expectError(sceneWith(R"("image": {"width": "800"})"), "image.width", "integer");
  expectError(sceneWith(R"("image": {"width": 800.5})"), "image.width");
  expectError(sceneWith(R"("depth": {"test": 1})"), "depth.test");
  expectError(sceneWith(R"("lights": {})"), "lights");
  expectError(sceneWith(R"("lights": [{"diffuse": "white"}])"), "lights[0].diffuse");
  expectError(sceneWith(R"("objects": [{"mesh": 3}])"), "objects[0].mesh");
  expectError(sceneWith(R"("objects": [{"mesh": {"cube": {}}, "transform": {"scale": "big"}}])"),
              "objects[0].transform.scale");
  expectError(sceneWith(R"("materials": {"m": {"ambient": [1, "0", 0]}})"), "materials.m.ambient[1]");
  expectError(sceneWith(R"("materials": [])"), "materials");
  expectError(sceneWith(R"("objects": [{"mesh": {"cube": {}}, "material": 1}])"), "objects[0].material");
}

TEST(SceneFile, WrongArrayLengths) {
  expectError(sceneWith(R"("lights": [{"position": [1, 2, 3]}])"), "lights[0].position", "expected 4 numbers");
  expectError(sceneWith(R"("global_ambient": [1, 1])"), "global_ambient", "3 or 4");
  expectError(sceneWith(R"("image": {"background": [0, 0, 0, 1, 1]})"), "image.background");
  expectError(sceneWith(R"("objects": [{"mesh": {"cube": {}}, "transform": {"translate": [1, 2]}}])"),
              "objects[0].transform.translate");
  expectError(R"({"camera": {"type": "perspective", "eye": [0, 0, 5, 1]}})", "camera.eye");
}

TEST(SceneFile, NonFiniteNumbers) {
  // JSON has no NaN/Infinity literals; an overflowing literal is the way in.
  expectError(sceneWith(R"("materials": {"m": {"shininess": 1e999}})"), "materials.m.shininess", "not finite");
  expectError(sceneWith(R"("objects": [{"mesh": {"cube": {}}}, {"mesh": {"cube": {}}, "transform": {"translate": [0, -1e400, 0]}}])"),
              "objects[1].transform.translate[1]", "not finite");
  expectError(R"({"camera": {"type": "perspective", "eye": [0, 0, 1e39]}})", "camera.eye[2]", "float");
}

TEST(SceneFile, OutOfRangeValues) {
  expectError(sceneWith(R"("materials": {"m": {"shininess": -1}})"), "materials.m.shininess", ">= 0");
  expectError(sceneWith(R"("image": {"width": 0})"), "image.width", "1..16384");
  expectError(sceneWith(R"("image": {"height": 16385})"), "image.height");
  expectError(sceneWith(R"("image": {"height": 18446744073709551615})"), "image.height");
  expectError(sceneWith(R"("materials": {"m": {"diffuse": [1, -0.5, 0]}})"), "materials.m.diffuse[1]");
  expectError(sceneWith(R"("materials": {"m": {"diffuse": [1, 1, 0, 2]}})"), "materials.m.diffuse[3]");
  // Camera.
  const std::string cam = R"({"camera": {"type": "perspective", "eye": [0, 0, 5], "target": [0, 0, 0], )";
  expectError(cam + R"("fovy": 0}})", "camera.fovy");
  expectError(cam + R"("fovy": 180}})", "camera.fovy");
  expectError(cam + R"("near": 0}})", "camera.near");
  expectError(cam + R"("near": -1}})", "camera.near");
  expectError(cam + R"("near": 2, "far": 2}})", "camera.far");
  const std::string ortho = R"({"camera": {"type": "orthographic", )";
  expectError(ortho + R"("near": 1, "far": 1}})", "camera.far");
  expectError(ortho + R"("left": 2, "right": 2}})", "camera.right");
  expectError(ortho + R"("bottom": 0, "top": 0}})", "camera.top");
  expectError(R"({"camera": {"type": "fisheye"}})", "camera.type", "\"perspective\", \"orthographic\"");
  // Enumerations.
  expectError(sceneWith(R"("cull": "backface")"), "cull", "unknown value");
  expectError(sceneWith(R"("depth": {"func": "lesser"})"), "depth.func");
  expectError(sceneWith(R"("shading": "smooth")"), "shading");
  expectError(sceneWith(R"("specular_model": "cook-torrance")"), "specular_model");
  expectError(sceneWith(R"("objects": [{"mesh": {"cube": {}}, "shading": "toon"}])"), "objects[0].shading");
  expectError(sceneWith(R"("lights": [{"frame": "object"}])"), "lights[0].frame");
}

TEST(SceneFile, ZeroLengthDirections) {
  expectError(R"({"camera": {"type": "perspective", "up": [0, 0, 0]}})", "camera.up", "zero vector");
  expectError(R"({"camera": {"type": "perspective", "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 0, 2]}})",
              "camera.up", "parallel");
  expectError(R"({"camera": {"type": "perspective", "eye": [1, 2, 3], "target": [1, 2, 3]}})", "camera.target");
  expectError(sceneWith(R"("lights": [{"position": [0, 0, 0, 0]}])"), "lights[0].position", "direction");
  expectError(sceneWith(R"("lights": [{"position": [0, 0, 0, 1], "spot": {"direction": [0, 0, 0]}}])"),
              "lights[0].spot.direction");
  expectError(sceneWith(R"("objects": [{"mesh": {"cube": {}}, "transform": {"rotate": {"axis": [0, 0, 0], "degrees": 1}}}])"),
              "objects[0].transform.rotate.axis");
  expectError(sceneWith(R"("objects": [{"mesh": {"cube": {}}, "transform": {"scale": 0}}])"),
              "objects[0].transform.scale");
  expectError(sceneWith(R"("objects": [{"mesh": {"cube": {}}, "transform": {"scale": [1, 0, 1]}}])"),
              "objects[0].transform.scale[1]");
}

TEST(SceneFile, LightChecks) {
  // The position's rules are shading's (prepareLighting), reported with the file and the field.
  expectError(sceneWith(R"("lights": [{"position": [0, 0, 1, 0.5]}])"), "lights[0].position",
              "lights[0].position: position w must be 0 (directional) or 1 (positional)");
  expectError(sceneWith(R"("lights": [{}, {"position": [0, -0, 0, 0]}])"), "lights[1].position",
              "lights[1].position: directional light has a zero direction");
  // Checked in double: a direction whose square underflows a float still loads, as before.
  EXPECT_NO_THROW(loadSceneFile(writeScene("ok.json", sceneWith(R"("lights": [{"position": [1e-30, 0, 0, 0]}])"))));
  expectError(sceneWith(R"("lights": [{"attenuation": [0, 0, 0]}])"), "lights[0].attenuation", "all zero");
  expectError(sceneWith(R"("lights": [{"attenuation": [1, -0.1, 0]}])"), "lights[0].attenuation[1]");
  const std::string spot = R"("lights": [{"position": [0, 0, 0, 1], "spot": )";
  expectError(sceneWith(spot + R"({"cutoff": 90.5}}])"), "lights[0].spot.cutoff");
  expectError(sceneWith(spot + R"({"cutoff": -1}}])"), "lights[0].spot.cutoff");
  expectError(sceneWith(spot + R"({"cutoff": 179}}])"), "lights[0].spot.cutoff");
  expectError(sceneWith(spot + R"({"exponent": -2}}])"), "lights[0].spot.exponent");
  expectError(sceneWith(R"("lights": [{}, {"position": [1, 0, 0, 0], "spot": {"cutoff": 10}}])"), "lights[1].spot",
              "w = 1");
  std::string nine = R"("lights": [{})";
  for (int i = 1; i < 9; ++i) nine += ", {}";
  expectError(sceneWith(nine + "]"), "lights", "at most 8");
  // Boundaries that are valid.
  for (const char* ok : {R"({"cutoff": 0})", R"({"cutoff": 90})", R"({"cutoff": 180})", R"({"exponent": 0})"}) {
    const Scene s = loadSceneFile(writeScene("ok.json", sceneWith(spot + ok + "}]")));
    ASSERT_EQ(s.lighting.lights.size(), 1u);
    EXPECT_TRUE(s.lighting.lights[0].spot.has_value());
  }
  std::string eight = R"("lights": [{})";
  for (int i = 1; i < 8; ++i) eight += ", {}";
  EXPECT_EQ(loadSceneFile(writeScene("ok.json", sceneWith(eight + "]"))).lighting.lights.size(), 8u);
}

TEST(SceneFile, MaterialNamesAndMeshFiles) {
  expectError(sceneWith(R"("materials": {"gold": {}}, "objects": [{"mesh": {"cube": {}}, "material": "silver"}])"),
              "objects[0].material", "unknown material \"silver\"");
  expectError(sceneWith(R"("materials": {"gold": {}}, "objects": [{"mesh": {"cube": {}}, "back_material": "lead"}])"),
              "objects[0].back_material");
  expectError(sceneWith(R"("materials": {"": {}})"), "materials", "empty");
  expectError(sceneWith(R"("objects": [{"mesh": {"cube": {}}}, {"mesh": "no-such-mesh.obj"}])"), "objects[1].mesh",
              "no-such-mesh.obj");
  expectError(sceneWith(R"("objects": [{"mesh": ""}])"), "objects[0].mesh");
}

TEST(SceneFile, ShapeParameterLimits) {
  auto shape = [](const std::string& s) { return sceneWith(R"("objects": [{"mesh": )" + s + "}]"); };
  expectError(shape(R"({"sphere": {"stacks": 1}})"), "objects[0].mesh.sphere.stacks", "2..4096");
  expectError(shape(R"({"sphere": {"stacks": 1000000}})"), "objects[0].mesh.sphere.stacks");
  expectError(shape(R"({"sphere": {"slices": 2}})"), "objects[0].mesh.sphere.slices");
  expectError(shape(R"({"sphere": {"radius": 0}})"), "objects[0].mesh.sphere.radius");
  expectError(shape(R"({"sphere": {"stacks": 4096, "slices": 4096}})"), "objects[0].mesh.sphere", "vertices");
  expectError(shape(R"({"cube": {"size": -1}})"), "objects[0].mesh.cube.size");
  expectError(shape(R"({"plane": {"subdivisions": 0}})"), "objects[0].mesh.plane.subdivisions");
  expectError(shape(R"({"torus": {"major_radius": 1, "minor_radius": 1}})"), "objects[0].mesh.torus.minor_radius");
  expectError(shape(R"({"torus": {"major_segments": 2}})"), "objects[0].mesh.torus.major_segments");
  expectError(shape(R"({"cube": {}, "sphere": {}})"), "objects[0].mesh", "exactly one");
  expectError(shape(R"({})"), "objects[0].mesh", "exactly one");
  expectError(shape(R"({"cone": {}})"), "objects[0].mesh.cone");
}

TEST(SceneFile, ValidSceneParsesToStatedValues) {
  const fs::path file = writeScene("full.json", R"({
    "description": "every key",
    "image": {"width": 200, "height": 100, "background": [0.1, 0.2, 0.3]},
    "camera": {"type": "perspective", "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0],
               "fovy": 90, "near": 1, "far": 10},
    "cull": "none",
    "depth": {"test": true, "func": "lequal", "write": false},
    "shading": "gouraud",
    "specular_model": "blinn",
    "shininess_model": "phong",
    "global_ambient": [0.05, 0.06, 0.07, 1],
    "lights": [
      {"position": [1, 2, 3, 1], "ambient": [0.1, 0.1, 0.1], "diffuse": [1, 0.5, 0.25, 1],
       "specular": [0.5, 0.5, 0.5], "attenuation": [1, 0.1, 0.01], "frame": "world",
       "spot": {"direction": [0, 0, -1], "cutoff": 30, "exponent": 8}},
      {"position": [0, 1, 0, 0]}
    ],
    "materials": {
      "gold": {"ambient": [0.25, 0.2, 0.07], "diffuse": [0.75, 0.6, 0.23, 0.9], "specular": [0.63, 0.56, 0.37],
               "emission": [0, 0, 0.1], "shininess": 12.5},
      "blue": {"diffuse": [0, 0, 1]}
    },
    "objects": [
      {"name": "ball", "mesh": {"sphere": {"stacks": 8, "slices": 16, "radius": 2}}, "material": "gold",
       "back_material": "blue", "shading": "phong",
       "transform": {"translate": [1, 2, 3], "rotate": {"axis": [0, 0, 2], "degrees": 90}, "scale": [2, 3, 4]}},
      {"mesh": {"torus": {}}, "material": "blue", "transform": {"scale": 2}}
    ]
  })");
  const Scene s = loadSceneFile(file);
  EXPECT_EQ(s.file, file);
  EXPECT_EQ(s.image.width, 200);
  EXPECT_EQ(s.image.height, 100);
  EXPECT_EQ(s.image.background, glm::vec4(0.1f, 0.2f, 0.3f, 1.0f));
  EXPECT_EQ(s.raster.cull, raster::CullMode::None);
  EXPECT_TRUE(s.raster.depth.test);
  EXPECT_EQ(s.raster.depth.func, raster::DepthFunc::LEqual);
  EXPECT_FALSE(s.raster.depth.write);
  EXPECT_EQ(s.lighting.specularModel, shading::SpecularModel::Blinn);
  EXPECT_EQ(s.lighting.globalAmbient, glm::vec4(0.05f, 0.06f, 0.07f, 1.0f));

  ASSERT_EQ(s.lighting.lights.size(), 2u);
  const shading::Light& l0 = s.lighting.lights[0];
  EXPECT_EQ(l0.position, glm::vec4(1, 2, 3, 1));
  EXPECT_EQ(l0.ambient, glm::vec4(0.1f, 0.1f, 0.1f, 1.0f));
  EXPECT_EQ(l0.diffuse, glm::vec4(1.0f, 0.5f, 0.25f, 1.0f));
  EXPECT_EQ(l0.specular, glm::vec4(0.5f, 0.5f, 0.5f, 1.0f));
  EXPECT_EQ(l0.attenuation, glm::vec3(1.0f, 0.1f, 0.01f));
  EXPECT_EQ(l0.frame, shading::LightFrame::World);
  ASSERT_TRUE(l0.spot.has_value());
  EXPECT_EQ(l0.spot->direction, glm::vec3(0, 0, -1));
  EXPECT_EQ(l0.spot->cutoffDegrees, 30.0f);
  EXPECT_EQ(l0.spot->exponent, 8.0f);
  // Second light: only the position given; the rest are OpenGL's GL_LIGHT0 defaults.
  const shading::Light& l1 = s.lighting.lights[1];
  EXPECT_EQ(l1.position, glm::vec4(0, 1, 0, 0));
  EXPECT_EQ(l1.ambient, glm::vec4(0, 0, 0, 1));
  EXPECT_EQ(l1.diffuse, glm::vec4(1, 1, 1, 1));
  EXPECT_EQ(l1.specular, glm::vec4(1, 1, 1, 1));
  EXPECT_EQ(l1.attenuation, glm::vec3(1, 0, 0));
  EXPECT_EQ(l1.frame, shading::LightFrame::Camera);
  EXPECT_FALSE(l1.spot.has_value());

  ASSERT_EQ(s.objects.size(), 2u);
  const SceneObject& ball = s.objects[0];
  EXPECT_EQ(ball.name, "ball");
  EXPECT_EQ(ball.mesh.positions.size(), std::size_t(2 + 7 * 16));
  EXPECT_EQ(ball.surface.path, shading::ShadingPath::Phong);
  EXPECT_EQ(ball.surface.front.ambient, glm::vec4(0.25f, 0.2f, 0.07f, 1.0f));
  EXPECT_EQ(ball.surface.front.diffuse, glm::vec4(0.75f, 0.6f, 0.23f, 0.9f));
  EXPECT_EQ(ball.surface.front.specular, glm::vec4(0.63f, 0.56f, 0.37f, 1.0f));
  EXPECT_EQ(ball.surface.front.emission, glm::vec4(0.0f, 0.0f, 0.1f, 1.0f));
  // shininess_model phong, specular_model blinn: the lecture's n.h exponent is ~4x the r.v one.
  EXPECT_FLOAT_EQ(ball.surface.front.shininess, 4.0f * 12.5f);
  ASSERT_TRUE(ball.surface.back.has_value());
  EXPECT_EQ(ball.surface.back->diffuse, glm::vec4(0, 0, 1, 1));
  EXPECT_EQ(ball.surface.back->ambient, glm::vec4(0.2f, 0.2f, 0.2f, 1.0f));  // glMaterial default
  EXPECT_EQ(ball.surface.back->specular, glm::vec4(0, 0, 0, 1));
  EXPECT_EQ(ball.surface.back->shininess, 0.0f);
  // T * R * S on (1, 1, 1): S -> (2, 3, 4); 90 degrees about +z -> (-3, 2, 4); T -> (-2, 4, 7).
  const glm::vec4 p = ball.worldFromModel * glm::vec4(1, 1, 1, 1);
  EXPECT_NEAR(p.x, -2.0f, 1e-5f);  // float sin/cos of 90 degrees: ~1e-7 off
  EXPECT_NEAR(p.y, 4.0f, 1e-5f);
  EXPECT_NEAR(p.z, 7.0f, 1e-5f);
  EXPECT_EQ(p.w, 1.0f);

  const SceneObject& torus = s.objects[1];
  EXPECT_EQ(torus.name, "torus");
  EXPECT_EQ(torus.surface.path, shading::ShadingPath::Gouraud);  // the scene-wide setting
  EXPECT_FALSE(torus.surface.back.has_value());
  EXPECT_EQ(torus.mesh.positions.size(), std::size_t(TorusParams{}.majorSegments * TorusParams{}.minorSegments));
  EXPECT_EQ(torus.worldFromModel, glm::scale(glm::mat4(1.0f), glm::vec3(2.0f)));

  // View: eye (0,0,5) looking at the origin with y up is a translation by -5 in z.
  const glm::vec4 eyePoint = s.camera.eyeFromWorld * glm::vec4(1, 2, 3, 1);
  EXPECT_NEAR(eyePoint.x, 1.0f, 1e-6f);
  EXPECT_NEAR(eyePoint.y, 2.0f, 1e-6f);
  EXPECT_NEAR(eyePoint.z, -2.0f, 1e-6f);
  // Projection: gluPerspective with f = cot(fovy/2) = 1, aspect 2, n = 1, f = 10.
  const glm::vec4 clip = s.camera.clipFromEye * glm::vec4(1, 2, -3, 1);
  const double n = 1, far = 10;
  EXPECT_NEAR(clip.x, 1.0 / 2.0, 1e-6);
  EXPECT_NEAR(clip.y, 2.0, 1e-6);
  EXPECT_NEAR(clip.z, (far + n) / (n - far) * -3.0 + 2 * far * n / (n - far), 1e-5);
  EXPECT_NEAR(clip.w, 3.0, 1e-6);
}

TEST(SceneFile, DefaultsWhenKeysAreMissing) {
  const Scene s = loadSceneFile(writeScene("min.json", R"({"camera": {"type": "perspective"}, "objects": [{"mesh": {"sphere": {}}}]})"));
  EXPECT_EQ(s.image.width, 800);
  EXPECT_EQ(s.image.height, 600);
  EXPECT_EQ(s.image.background, glm::vec4(0, 0, 0, 1));
  EXPECT_EQ(s.raster.cull, raster::CullMode::Back);
  EXPECT_TRUE(s.raster.depth.test);
  EXPECT_EQ(s.raster.depth.func, raster::DepthFunc::Less);
  EXPECT_TRUE(s.raster.depth.write);
  EXPECT_EQ(s.lighting.specularModel, shading::SpecularModel::Blinn);
  EXPECT_EQ(s.lighting.globalAmbient, glm::vec4(0.2f, 0.2f, 0.2f, 1.0f));
  EXPECT_TRUE(s.lighting.lights.empty());  // no default light: emission + global ambient only
  EXPECT_EQ(s.cameraSettings.eye, glm::vec3(0, 0, 0));
  EXPECT_EQ(s.cameraSettings.target, glm::vec3(0, 0, -1));
  EXPECT_EQ(s.cameraSettings.up, glm::vec3(0, 1, 0));
  EXPECT_EQ(s.cameraSettings.fovyDegrees, 60.0f);
  EXPECT_EQ(s.cameraSettings.zNear, 0.1f);
  EXPECT_EQ(s.cameraSettings.zFar, 100.0f);
  EXPECT_EQ(s.camera.eyeFromWorld, glm::mat4(1.0f));
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.objects[0].name, "sphere");
  EXPECT_EQ(s.objects[0].worldFromModel, glm::mat4(1.0f));
  EXPECT_EQ(s.objects[0].surface.path, shading::ShadingPath::Phong);
  EXPECT_EQ(s.objects[0].surface.front.diffuse, glm::vec4(0.8f, 0.8f, 0.8f, 1.0f));
  EXPECT_EQ(s.objects[0].mesh.positions.size(), std::size_t(2 + (SphereParams{}.stacks - 1) * SphereParams{}.slices));
  const Scene o = loadSceneFile(writeScene("min-ortho.json", R"({"camera": {"type": "orthographic"}})"));
  EXPECT_EQ(o.cameraSettings.type, ProjectionType::Orthographic);
  // glOrtho(-1, 1, -1, 1, -1, 1): x, y unchanged, z negated.
  EXPECT_EQ(o.camera.clipFromEye * glm::vec4(0.5f, -0.25f, 0.75f, 1.0f), glm::vec4(0.5f, -0.25f, -0.75f, 1.0f));
}

TEST(SceneFile, OrthographicCameraMapsSceneUnitsToPixels) {
  const int width = 640, height = 480;
  const Scene s = loadSceneFile(writeScene("ortho.json", R"({
    "image": {"width": 640, "height": 480},
    "camera": {"type": "orthographic", "left": 0, "right": 640, "bottom": 0, "top": 480, "near": -1, "far": 1}})"));
  const glm::mat4 clipFromWorld = s.camera.clipFromEye * s.camera.eyeFromWorld;
  for (float x : {0.0f, 0.5f, 1.0f, 100.25f, 320.0f, 639.5f, 640.0f}) {
    for (float y : {0.0f, 0.5f, 3.0f, 240.0f, 479.5f, 480.0f}) {
      const glm::vec4 clip = clipFromWorld * glm::vec4(x, y, 0.0f, 1.0f);
      ASSERT_EQ(clip.w, 1.0f);
      // OpenGL viewport transform; window rows counted top-down, as the image file's.
      const double windowX = (double(clip.x) + 1.0) / 2.0 * width;
      const double windowRowDown = (1.0 - double(clip.y)) / 2.0 * height;
      // Float rounding of 2/640 * x - 1: a few ulp of 1, times 320 pixels.
      EXPECT_NEAR(windowX, x, 1e-4);
      EXPECT_NEAR(windowRowDown, height - y, 1e-4);
    }
  }
}

TEST(SceneFile, CameraMatricesFollowImageAspect) {
  CameraSettings settings;
  settings.fovyDegrees = 90.0f;
  settings.zNear = 1.0f;
  settings.zFar = 3.0f;
  const shading::Camera c = cameraMatrices(settings, 300, 100);
  // f = cot(45 deg) = 1; x scaled by 1/aspect = 1/3.
  EXPECT_NEAR(c.clipFromEye[0][0], 1.0f / 3.0f, 1e-6f);
  EXPECT_NEAR(c.clipFromEye[1][1], 1.0f, 1e-6f);
  EXPECT_NEAR(c.clipFromEye[2][3], -1.0f, 0.0f);
  // Near and far planes map to NDC z = -1 and +1 (OpenGL clip conventions).
  for (auto [z, ndc] : {std::pair{-1.0f, -1.0f}, std::pair{-3.0f, 1.0f}}) {
    const glm::vec4 clip = c.clipFromEye * glm::vec4(0, 0, z, 1);
    EXPECT_NEAR(clip.z / clip.w, ndc, 1e-6f);
  }
}

}  // namespace
}  // namespace tessera::scenes
