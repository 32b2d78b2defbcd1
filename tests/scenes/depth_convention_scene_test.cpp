// The camera's depth convention in scene files (scenes/FORMAT.md, camera
// "clip_depth" and "reversed_z"): parsed into the projection, the raster
// state, the default depth test and the clear value; near/far limits of
// each convention on both sides; and a scene renders the same image in
// every convention (depth decides only which surface is nearer).
#include <cmath>
#include <cstdint>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "raster/framebuffer.h"
#include "raster/renderer.h"
#include "scenes/mesh_loader.h"
#include "scenes/render.h"
#include "scenes/scene_file.h"
#include "tests/scenes/mesh_in_memory.h"

namespace tessera::scenes {
namespace {

using mesh_in_memory::expectRefused;
using mesh_in_memory::parseWithMesh;
using mesh_in_memory::triangleObj;

std::string sceneText(const std::string& cameraExtra, const std::string& top = "") {
  return R"({"image": {"width": 32, "height": 24}, "camera": {"type": "perspective", "eye": [0, 0, 0], )"
         R"("target": [0, 0, -1])" +
         cameraExtra + "}" + top + R"(, "objects": [{"mesh": "tri.obj"}]})";
}

int coveredPixels(const Scene& scene, raster::Framebuffer& fb) {
  raster::Renderer renderer({.threads = 2, .tileSize = 16});
  renderScene(scene, renderer, fb);
  int covered = 0;
  for (std::uint32_t id : fb.primitiveIds()) covered += id != raster::kNoPrimitive ? 1 : 0;
  return covered;
}

TEST(SceneDepthConvention, KeysSetTheProjectionStateFuncAndClearValue) {
  const Scene standard = parseWithMesh(sceneText(""), triangleObj(100, -5));
  EXPECT_EQ(standard.raster.clipDepth, raster::ClipDepthRange::NegativeOneToOne);
  EXPECT_EQ(standard.raster.depth.func, raster::DepthFunc::Less);
  EXPECT_FALSE(standard.cameraSettings.depth.reversed);

  const Scene reversed =
      parseWithMesh(sceneText(R"(, "clip_depth": "zero_to_one", "reversed_z": true)"), triangleObj(100, -5));
  EXPECT_EQ(reversed.raster.clipDepth, raster::ClipDepthRange::ZeroToOne);
  EXPECT_EQ(reversed.raster.depth.func, raster::DepthFunc::Greater);
  EXPECT_TRUE(reversed.cameraSettings.depth.reversed);
  // The depth row maps eye distance near (0.1) to 1 and far (100) to 0:
  // z_ndc = (a z_eye + b) / -z_eye.
  const glm::mat4& p = reversed.camera.clipFromEye;
  auto ndcZ = [&](double d) { return (double(p[2][2]) * -d + double(p[3][2])) / d; };
  EXPECT_NEAR(ndcZ(double(0.1f)), 1.0, 1e-6);
  EXPECT_NEAR(ndcZ(100.0), 0.0, 1e-6);

  // The depth buffer is cleared to 0 (no pixel is covered by a triangle
  // behind the camera's view: nothing overwrites the clear).
  const Scene empty =
      parseWithMesh(sceneText(R"(, "clip_depth": "zero_to_one", "reversed_z": true)"), triangleObj(1, 5));
  raster::Framebuffer fb(32, 24);
  EXPECT_EQ(coveredPixels(empty, fb), 0);
  for (float z : fb.depths()) ASSERT_EQ(z, 0.0f);

  // An explicit func is kept as written.
  const Scene explicitFunc = parseWithMesh(sceneText(R"(, "reversed_z": true)", R"(, "depth": {"func": "gequal"})"),
                                           triangleObj(100, -5));
  EXPECT_EQ(explicitFunc.raster.depth.func, raster::DepthFunc::GEqual);
  const Scene writeOnly =
      parseWithMesh(sceneText(R"(, "reversed_z": true)", R"(, "depth": {"write": true})"), triangleObj(100, -5));
  EXPECT_EQ(writeOnly.raster.depth.func, raster::DepthFunc::Greater);

  expectRefused(sceneText(R"(, "clip_depth": "minus_one_to_one")"), "camera.clip_depth", "zero_to_one");
  expectRefused(sceneText(R"(, "reversed_z": 1)"), "camera.reversed_z", "true or false");
}

// Near 1e-4, far 1e6: rendered in every convention. Reversed depth in
// [0, w] draws a triangle at distance 5e5 on every pixel, with no warning;
// the other three warn, and there depth at 5e5 (beyond ~near 2^25 = 3355)
// rounds to the far plane's value, so the depth test drops much of the
// triangle, as an OpenGL driver would.
TEST(SceneDepthConvention, NearFar1e4To1e6ResolvesOnlyWithReversedZeroToOne) {
  const std::string nearFar = R"(, "near": 1e-4, "far": 1e6)";
  for (const std::string& convention : {std::string(), std::string(R"(, "reversed_z": true)"),
                                        std::string(R"(, "clip_depth": "zero_to_one")")}) {
    const Scene lossy = parseWithMesh(sceneText(nearFar + convention), triangleObj(2e6, -5e5));
    ASSERT_EQ(lossy.warnings.size(), 1u) << convention;
    EXPECT_NE(lossy.warnings[0].find("beyond d = "), std::string::npos) << lossy.warnings[0];
    raster::Framebuffer fb(32, 24);
    EXPECT_LT(coveredPixels(lossy, fb), 32 * 24) << convention;
  }
  const Scene scene =
      parseWithMesh(sceneText(nearFar + R"(, "clip_depth": "zero_to_one", "reversed_z": true)"), triangleObj(2e6, -5e5));
  EXPECT_TRUE(scene.warnings.empty());
  raster::Framebuffer fb(32, 24);
  EXPECT_EQ(coveredPixels(scene, fb), 32 * 24);
  // Window depth n (f - d) / ((f - n) d) = 1e-10, stored to float precision.
  const double expected = 1e-4 * (1e6 - 5e5) / ((1e6 - 1e-4) * 5e5);
  for (float z : fb.depths()) ASSERT_NEAR(z, expected, expected * 1e-5);
}

// Reversed depth in [0, w] warns below near = far * 2^-100 (near / far no
// longer a normal float with margin) and still renders there.
TEST(SceneDepthConvention, ReversedNearLimit) {
  const double far = 1e6;
  const double limit = std::ldexp(far, -100);
  std::ostringstream ok, low;
  ok.precision(17);
  low.precision(17);
  ok << R"(, "clip_depth": "zero_to_one", "reversed_z": true, "near": )" << limit * 1.01 << R"(, "far": )" << far;
  low << R"(, "clip_depth": "zero_to_one", "reversed_z": true, "near": )" << limit * 0.99 << R"(, "far": )" << far;
  raster::Framebuffer fb(32, 24);
  const Scene inside = parseWithMesh(sceneText(ok.str()), triangleObj(2e6, -5e5));
  EXPECT_TRUE(inside.warnings.empty());
  EXPECT_EQ(coveredPixels(inside, fb), 32 * 24);
  const Scene below = parseWithMesh(sceneText(low.str()), triangleObj(2e6, -5e5));
  ASSERT_EQ(below.warnings.size(), 1u);
  EXPECT_NE(below.warnings[0].find("far * 2^-100"), std::string::npos) << below.warnings[0];
  EXPECT_EQ(coveredPixels(below, fb), 32 * 24);
}

// Two overlapping triangles (the nearer drawn second in one object, first in
// the other): the same primitive IDs and colours in all four conventions.
TEST(SceneDepthConvention, EveryConventionRendersTheSameImage) {
  const std::string twoPlanes = "v -40 -40 -20\nv 40 -40 -20\nv 0 40 -20\n"
                                "v -3 -3 -10\nv 3 -3 -10\nv 0 3 -10\nf 1 2 3\nf 4 5 6\n";
  const std::string twoPlanesReversed = "v -3 -3 -10\nv 3 -3 -10\nv 0 3 -10\n"
                                        "v -40 -40 -20\nv 40 -40 -20\nv 0 40 -20\nf 1 2 3\nf 4 5 6\n";
  for (const std::string& obj : {twoPlanes, twoPlanesReversed}) {
    raster::Framebuffer reference(32, 24);
    coveredPixels(parseWithMesh(sceneText(""), obj), reference);
    for (const char* convention : {R"(, "clip_depth": "zero_to_one")", R"(, "reversed_z": true)",
                                   R"(, "clip_depth": "zero_to_one", "reversed_z": true)"}) {
      raster::Framebuffer fb(32, 24);
      coveredPixels(parseWithMesh(sceneText(convention), obj), fb);
      EXPECT_EQ(fb.primitiveIds(), reference.primitiveIds()) << convention;
      EXPECT_EQ(fb.colors(), reference.colors()) << convention;
    }
    // Both triangles are visible: the test is not vacuous.
    int near = 0, far = 0;
    for (std::uint32_t id : reference.primitiveIds()) {
      near += id == (obj == twoPlanes ? 1u : 0u) ? 1 : 0;
      far += id == (obj == twoPlanes ? 0u : 1u) ? 1 : 0;
    }
    EXPECT_GT(near, 20);
    EXPECT_GT(far, 100);
  }
}

}  // namespace
}  // namespace tessera::scenes
