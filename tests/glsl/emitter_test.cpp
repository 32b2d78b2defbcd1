// Hand-checked properties of glsl/emitter.cpp: which terms the source of a
// scene contains, the uniform values against prepareLighting, the std140
// offsets, determinism; and every reference scene's shaders validated with
// glslangValidator when it is installed.
#include "glsl/emitter.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "scenes/scene_file.h"
#include "shading/lighting.h"
#include "tests/support/contains.h"
#include "tests/support/temp_dir.h"

namespace tessera::glsl {
namespace {

namespace fs = std::filesystem;

// A one-object scene; `light` and `material` are JSON objects, `extra` more
// top-level members.
scenes::Scene sceneWith(const std::string& light, const std::string& material, const std::string& extra = "",
                        const std::string& object = R"("mesh": {"sphere": {"stacks": 8, "slices": 16}}, "material": "m")") {
  const std::string text = R"({"image": {"width": 64, "height": 48},
    "camera": {"type": "perspective", "eye": [0, 0, 4], "target": [0, 0, 0], "fovy": 45},)" + extra +
                           R"("lights": [)" + light + R"(], "materials": {"m": )" + material +
                           R"(, "n": {"diffuse": [0, 0, 1]}}, "objects": [{)" + object + "}]}";
  return scenes::parseScene(text, "inline.json");
}

using tessera::testing::contains;

constexpr const char* kPoint = R"({"position": [1, 2, 3, 1]})";
constexpr const char* kShiny = R"({"diffuse": [1, 0.8, 0], "specular": [1, 1, 1], "shininess": 50})";
constexpr const char* kMatte = R"({"diffuse": [1, 0.8, 0], "specular": [0, 0, 0]})";

TEST(GlslEmitter, NoSpecularMeansNoPowAndNoShininess) {
  const GlslProgram p = emitScene(sceneWith(kPoint, kMatte)).at(0);
  EXPECT_FALSE(p.features.hasSpecular);
  for (const std::string* s : {&p.fragment330, &p.fragment450, &p.vertex330}) {
    EXPECT_FALSE(contains(*s, "pow")) << *s;
    EXPECT_FALSE(contains(*s, "Shininess"));
    EXPECT_FALSE(contains(*s, "SpecularProduct"));
    EXPECT_FALSE(contains(*s, "safeNormalize(-posEye)"));  // v is only needed for specular
  }
  EXPECT_TRUE(contains(p.fragment330, "frontDiffuseProduct[0] * max(lDotN, 0.0)"));
}

TEST(GlslEmitter, BlinnAndPhongSpecular) {
  const GlslProgram blinn = emitScene(sceneWith(kPoint, kShiny)).at(0);
  EXPECT_TRUE(contains(blinn.fragment330, "dot(n, safeNormalize(l + v))"));
  EXPECT_FALSE(contains(blinn.fragment330, "2.0 * lDotN"));
  EXPECT_TRUE(contains(blinn.fragment330, "powStd(max(cosine, 0.0), frontShininess)"));
  const GlslProgram phong = emitScene(sceneWith(kPoint, kShiny, R"("specular_model": "phong",)")).at(0);
  EXPECT_TRUE(contains(phong.fragment330, "dot((2.0 * lDotN) * n - l, v)"));
  EXPECT_FALSE(contains(phong.fragment330, "safeNormalize(l + v)"));
}

TEST(GlslEmitter, AttenuationAndSpotOnlyWhenUsed) {
  const GlslProgram plain = emitScene(sceneWith(kPoint, kShiny)).at(0);
  EXPECT_FALSE(contains(plain.fragment330, "attenuation"));
  EXPECT_FALSE(contains(plain.fragment330, "spotAxis"));
  EXPECT_FALSE(contains(plain.fragment330, "cosTheta"));
  const GlslProgram attenuated =
      emitScene(sceneWith(R"({"position": [1, 2, 3, 1], "attenuation": [1, 0.05, 0.01]})", kShiny)).at(0);
  EXPECT_TRUE(contains(attenuated.fragment330, "1.0 / max(lightAttenuation[0].x + lightAttenuation[0].y * d"));
  EXPECT_FALSE(contains(attenuated.fragment330, "spotAxis"));
  EXPECT_FALSE(contains(attenuated.fragment330, "cosTheta"));
  const GlslProgram spot = emitScene(sceneWith(
      R"({"position": [0, 3, 0, 1], "spot": {"direction": [0, -1, 0], "cutoff": 30, "exponent": 10}})", kShiny)).at(0);
  EXPECT_TRUE(spot.features.hasSpot);
  EXPECT_TRUE(contains(spot.fragment330, "float cosTheta = -dot(l, spotAxis[0]);"));
  EXPECT_TRUE(contains(spot.fragment330, "cosTheta >= spotCosCutoff[0] ? powStd(max(cosTheta, 0.0), spotExponent[0]) : 0.0"));
  EXPECT_FALSE(contains(spot.fragment330, "lightAttenuation"));
  // A directional light has no distance: no sqrt of d, l is the uniform.
  const GlslProgram directional = emitScene(sceneWith(R"({"position": [0, 0, 1, 0]})", kShiny)).at(0);
  EXPECT_TRUE(contains(directional.fragment330, "vec3 l = lightPosition[0];"));
  EXPECT_FALSE(contains(directional.fragment330, "dSquared"));
}

TEST(GlslEmitter, PathsPutTheLightingWhereTesseraDoes) {
  const std::string sphere = R"("mesh": {"sphere": {"stacks": 8, "slices": 16}}, "material": "m", )";
  const GlslProgram phong = emitScene(sceneWith(kPoint, kShiny, "", sphere + R"("shading": "phong")")).at(0);
  EXPECT_TRUE(contains(phong.fragment330, "vec4 lightFront("));
  EXPECT_FALSE(contains(phong.vertex330, "vec4 lightFront("));
  EXPECT_TRUE(phong.layout.indexed);
  const GlslProgram gouraud = emitScene(sceneWith(kPoint, kShiny, "", sphere + R"("shading": "gouraud")")).at(0);
  EXPECT_TRUE(contains(gouraud.vertex330, "colorFront = lightFront(p, n);"));
  EXPECT_FALSE(contains(gouraud.fragment330, "lightFront"));
  const GlslProgram flat = emitScene(sceneWith(kPoint, kShiny, "", sphere + R"("shading": "flat")")).at(0);
  EXPECT_FALSE(flat.layout.indexed);
  EXPECT_TRUE(contains(flat.vertex330, "normalMatrix * faceNormal"));
  EXPECT_TRUE(contains(flat.vertex330, "\nout vec4 colorFront;"));  // interpolated
  const GlslProgram constant = emitScene(sceneWith(kPoint, kShiny, "", sphere + R"("shading": "flat_constant")")).at(0);
  EXPECT_TRUE(contains(constant.vertex330, "flat out vec4 colorFront;"));
  EXPECT_TRUE(contains(constant.vertex330, "eyeFromModel * vec4(faceCentroid, 1.0)"));
  EXPECT_EQ(constant.layout.floatsPerVertex, 9);
}

TEST(GlslEmitter, TwoSidedPicksByGlFrontFacing) {
  const std::string object = R"("mesh": {"sphere": {"stacks": 8, "slices": 16}}, "material": "m", "back_material": "n")";
  const GlslProgram phong = emitScene(sceneWith(kPoint, kShiny, "", object)).at(0);
  EXPECT_TRUE(phong.twoSided);
  EXPECT_TRUE(contains(phong.fragment330, "gl_FrontFacing ? lightFront(posEye, n) : lightBack(posEye, -n)"));
  const GlslProgram oneSided = emitScene(sceneWith(kPoint, kShiny)).at(0);
  EXPECT_FALSE(contains(oneSided.fragment330, "gl_FrontFacing"));
  EXPECT_FALSE(contains(oneSided.fragment330, "back"));
}

TEST(GlslEmitter, UniformValuesAreTesserasPreparedLighting) {
  const scenes::Scene scene = sceneWith(R"({"position": [1, 2, 3, 1], "frame": "world", "attenuation": [1, 0.05, 0.01],
      "ambient": [0.1, 0.2, 0.3]})", kShiny, R"("global_ambient": [0.05, 0.05, 0.05],)");
  const GlslProgram p = emitScene(scene).at(0);
  const shading::PreparedLighting prepared = shading::prepareLighting(
      scene.lighting, scene.camera.eyeFromWorld, scene.objects[0].surface.front, scene.objects[0].surface.back);
  auto find = [&](const std::string& name) -> const Uniform& {
    for (const Uniform& u : p.uniforms)
      if (u.name == name) return u;
    ADD_FAILURE() << "no uniform " << name;
    static const Uniform none;
    return none;
  };
  const Uniform& position = find("lightPosition");
  ASSERT_EQ(position.values.size(), 3u);
  EXPECT_EQ(position.values[0], prepared.lights[0].position.x);  // world-frame light taken to eye space
  EXPECT_EQ(position.values[1], prepared.lights[0].position.y);
  EXPECT_EQ(position.values[2], prepared.lights[0].position.z);
  const Uniform& constant = find("frontConstant");
  EXPECT_EQ(constant.values[0], prepared.front.constant.x);
  EXPECT_EQ(constant.values[2], prepared.front.constant.z);
  EXPECT_EQ(find("frontShininess").values[0], 50.0f);
  EXPECT_EQ(find("lightAttenuation").values[2], 0.01f);
}

TEST(GlslEmitter, JsonHasStd140OffsetsAndIsDeterministic) {
  const scenes::Scene scene = sceneWith(kPoint, kShiny);
  const std::string a = uniformsJson(scene, emitScene(scene));
  EXPECT_EQ(a, uniformsJson(scene, emitScene(scene)));
  const nlohmann::json j = nlohmann::json::parse(a);
  const nlohmann::json& members = j["programs"][0]["uniform_block_450"]["members"];
  // mat4 at 0 and 64, mat3 (3 vec4 columns) at 128, then the vec3 array (stride 16).
  EXPECT_EQ(members[0]["name"], "clipFromModel");
  EXPECT_EQ(members[1]["offset"], 64);
  EXPECT_EQ(members[2]["name"], "normalMatrix");
  EXPECT_EQ(members[2]["offset"], 128);
  EXPECT_EQ(members[3]["name"], "lightPosition");
  EXPECT_EQ(members[3]["offset"], 176);
  EXPECT_EQ(members[3]["array_stride"], 16);
  EXPECT_EQ(members[4]["name"], "frontConstant");
  EXPECT_EQ(members[4]["offset"], 192);
  EXPECT_EQ(members[5]["name"], "frontAlpha");
  EXPECT_EQ(members[5]["offset"], 204);  // a float packs after a vec3
  EXPECT_EQ(j["programs"][0]["vertex_layout"]["stride_bytes"], 24);
}

// Every emitted shader of every reference scene compiles in glslang: the 450
// ones for Vulkan (-V: SPIR-V), the 330 ones as OpenGL GLSL.
TEST(GlslEmitter, ReferenceScenesValidateWithGlslang) {
  const std::string validator = TESSERA_GLSLANG_VALIDATOR;
  if (validator.empty()) GTEST_SKIP() << "glslangValidator not found (Debian package glslang-tools)";
  testing::TempDir dir("glsl_glslang");
  int validated = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(TESSERA_SOURCE_DIR) / "scenes")) {
    if (entry.path().extension() != ".json") continue;
    scenes::Scene scene;
    try {
      scene = scenes::loadSceneFile(entry.path());
    } catch (const scenes::InputError& e) {
      if (entry.path().filename() == "bunny.json") continue;  // glmark2-data not installed
      FAIL() << e.what();
    }
    for (const GlslProgram& p : emitScene(scene)) {
      const std::string stem = entry.path().stem().string() + "_" + programStem(p);
      const std::pair<std::string, const std::string*> files[] = {
          {".450.vert", &p.vertex450}, {".450.frag", &p.fragment450}, {".330.vert", &p.vertex330}, {".330.frag", &p.fragment330}};
      for (const auto& [suffix, text] : files) {
        const fs::path file = dir / (stem + suffix);
        std::ofstream(file) << *text;
        const bool vulkan = suffix.starts_with(".450");
        const std::string command = validator + (vulkan ? " -V -o " + (dir / "out.spv").string() : std::string()) +
                                    " " + file.string() + " > " + (dir / "log.txt").string() + " 2>&1";
        const int status = std::system(command.c_str());
        std::ifstream log(dir / "log.txt");
        const std::string text2((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
        EXPECT_EQ(status, 0) << file << ":\n" << text2 << "\n" << *text;
        ++validated;
      }
    }
  }
  EXPECT_GT(validated, 30);
}

}  // namespace
}  // namespace tessera::glsl
