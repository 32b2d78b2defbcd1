// shading_paths_test.cpp — the equalities the lecture states between the
// places the lighting equation is evaluated: with a distant light and a flat
// face, interpolated and constant flat shading and all paths agree (l.n is
// the same everywhere); with a point light they differ.
#include <algorithm>
#include <cmath>
#include <utility>

#include <glm/glm.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "tests/shading/render_fixture.h"

namespace tessera::shading {
namespace {

using testing::kHeight;
using testing::kWidth;

constexpr ShadingPath kPaths[] = {ShadingPath::Flat, ShadingPath::FlatConstant, ShadingPath::Gouraud, ShadingPath::Phong};

// Largest per-channel difference over pixels covered in both images;
// `common` counts them.
double maxDifference(const raster::Framebuffer& a, const raster::Framebuffer& b, int* common) {
  double worst = 0.0;
  *common = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      if (!testing::covered(a, x, y) || !testing::covered(b, x, y)) continue;
      ++*common;
      for (int k = 0; k < 4; ++k) worst = std::max(worst, double(std::abs(a.color(x, y)[k] - b.color(x, y)[k])));
    }
  }
  return worst;
}

// A 6 x 6 grid (no normals: Gouraud and Phong use its smooth normals, which
// on a plane are the face normal), tilted towards a perspective camera.
struct Scene {
  Mesh mesh = testing::gridMesh(6);
  glm::mat4 worldFromModel = glm::rotate(glm::scale(glm::mat4(1.0f), glm::vec3(2.0f)), 0.5f, glm::vec3(1, 0.3f, 0));
  Camera camera = testing::perspectiveCamera({0.5f, 0.5f, 6.0f}, {0.0f, 0.0f, 0.0f});
};

raster::Framebuffer render(const Scene& scene, const LightingEnvironment& env, const Material& m, ShadingPath path) {
  Surface surface;
  surface.front = m;
  surface.path = path;
  return testing::renderLit(scene.mesh, env, surface, scene.camera, raster::CullMode::Back, scene.worldFromModel);
}

Material diffuseOnly() {
  Material m;
  m.diffuse = {0.7f, 0.5f, 0.3f, 1.0f};
  m.specular = glm::vec4(0.0f);
  return m;
}

// Differences come only from float rounding of interpolation weights that
// sum to 1 +- a few ulps and of renormalizing equal normals: ~1e-6 on
// colours <= 1. 1e-5 leaves room without hiding a real difference (the
// point-light differences below are > 1e-2).
constexpr double kSameTolerance = 1e-5;

TEST(ShadingPaths, DistantLightFlatFaceAllPathsAgree) {
  const Scene scene;
  LightingEnvironment env;
  Light sun;
  sun.position = {0.3f, 0.5f, 1.0f, 0.0f};
  sun.frame = LightFrame::World;
  env.lights = {sun};
  const raster::Framebuffer phong = render(scene, env, diffuseOnly(), ShadingPath::Phong);
  int lit = 0;  // the comparison must be between lit images, not two black ones
  for (const glm::vec4& c : phong.colors()) lit += c.r > 0.3f;
  EXPECT_GT(lit, kWidth * kHeight / 4);
  for (ShadingPath path : kPaths) {
    int common = 0;
    EXPECT_LE(maxDifference(render(scene, env, diffuseOnly(), path), phong, &common), kSameTolerance) << int(path);
    EXPECT_GT(common, kWidth * kHeight / 4) << int(path);
  }
}

TEST(ShadingPaths, PointLightPathsDiffer) {
  const Scene scene;
  LightingEnvironment env;
  Light bulb;
  bulb.position = {0.5f, 0.5f, 1.0f, 1.0f};  // close to the surface: l varies strongly across a face
  bulb.frame = LightFrame::World;
  env.lights = {bulb};
  Material m = diffuseOnly();
  const raster::Framebuffer flat = render(scene, env, m, ShadingPath::Flat);
  const raster::Framebuffer constant = render(scene, env, m, ShadingPath::FlatConstant);
  const raster::Framebuffer gouraud = render(scene, env, m, ShadingPath::Gouraud);
  const raster::Framebuffer phong = render(scene, env, m, ShadingPath::Phong);
  int common = 0;
  EXPECT_GT(maxDifference(flat, constant, &common), 1e-2);  // interpolated vs constant: the lecture's "results are different"
  EXPECT_GT(maxDifference(constant, phong, &common), 1e-2);
  EXPECT_GT(maxDifference(gouraud, phong, &common), 1e-3);  // per vertex vs per fragment
  // On a plane, the face normal is every vertex normal: the application-side
  // flat path and the vertex-shader path compute the same vertex colours.
  EXPECT_LE(maxDifference(flat, gouraud, &common), kSameTolerance);

  // A highlight between vertices is what Gouraud misses and Phong keeps.
  m.specular = {1.0f, 1.0f, 1.0f, 1.0f};
  m.shininess = 60.0f;
  EXPECT_GT(maxDifference(render(scene, env, m, ShadingPath::Gouraud), render(scene, env, m, ShadingPath::Phong), &common),
            5e-2);
}

// The names a scene file uses for "shading" and "specular_model"
// (scenes/parse_lights_materials.cpp), written out here, against both
// directions of the mapping the commands parse with.
TEST(ShadingNames, EachNameGivesItsValueAndBack) {
  const std::pair<const char*, ShadingPath> paths[] = {{"flat", ShadingPath::Flat},
                                                       {"flat_constant", ShadingPath::FlatConstant},
                                                       {"gouraud", ShadingPath::Gouraud},
                                                       {"phong", ShadingPath::Phong}};
  for (const auto& [name, path] : paths) {
    EXPECT_STREQ(shadingPathName(path), name);
    EXPECT_EQ(shadingPathNamed(name), path) << name;
  }
  const std::pair<const char*, SpecularModel> models[] = {{"phong", SpecularModel::Phong},
                                                          {"blinn", SpecularModel::Blinn}};
  for (const auto& [name, model] : models) {
    EXPECT_STREQ(specularModelName(model), name);
    EXPECT_EQ(specularModelNamed(name), model) << name;
  }
  for (const char* other : {"", "Phong", "flat-constant", "phong ", "blinn_phong"}) {
    EXPECT_FALSE(shadingPathNamed(other).has_value()) << other;
    EXPECT_FALSE(specularModelNamed(other).has_value()) << other;
  }
}

}  // namespace
}  // namespace tessera::shading
