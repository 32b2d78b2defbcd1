// depth_precision_test.cpp — scenes/depth_precision.h: the depth step
// against the hand formula 2^-24 d^2 / n (standard depth, f >> n) and the
// relative 2^-23-ish step of reversed [0, w] depth; a game-style camera
// (near 1e-3, far 1e5) renders with one warning naming camera.near and the
// step where its object is; cameras within the limits get no warning.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "raster/framebuffer.h"
#include "raster/renderer.h"
#include "scenes/depth_precision.h"
#include "scenes/render.h"
#include "tests/scenes/mesh_in_memory.h"

namespace tessera::scenes {
namespace {

using mesh_in_memory::parseWithMesh;
using mesh_in_memory::triangleObj;

std::string sceneText(const std::string& camera) {
  return R"({"image": {"width": 32, "height": 24}, "camera": {"type": "perspective", "eye": [0, 0, 0], )"
         R"("target": [0, 0, -1])" +
         camera + R"(}, "objects": [{"mesh": "tri.obj"}]})";
}

int coveredPixels(const Scene& scene) {
  raster::Renderer renderer({.threads = 2, .tileSize = 16});
  raster::Framebuffer fb(scene.image.width, scene.image.height);
  renderScene(scene, renderer, fb);
  int covered = 0;
  for (std::uint32_t id : fb.primitiveIds()) covered += id != raster::kNoPrimitive ? 1 : 0;
  return covered;
}

CameraSettings perspective(float zNear, float zFar, bool reversedZeroToOne = false) {
  CameraSettings c;
  c.zNear = zNear;
  c.zFar = zFar;
  if (reversedZeroToOne) {
    c.depth.reversed = true;
    c.depth.range = raster::ClipDepthRange::ZeroToOne;
  }
  return c;
}

TEST(DepthPrecision, StandardStepIsTwoToTheMinus24TimesDSquaredOverNear) {
  // f >> n: z = 1 - n / d lies in [1/2, 1) for d >= 2n, where floats are
  // 2^-24 apart, and |dz/dd| = n / d^2: one step is 2^-24 d^2 / n.
  for (const bool zeroToOne : {false, true}) {
    CameraSettings c = perspective(1e-4f, 1e6f);
    if (zeroToOne) c.depth.range = raster::ClipDepthRange::ZeroToOne;
    for (double d : {1.0, 10.0, 100.0, 1000.0}) {
      const double expected = std::ldexp(1.0, -24) * d * d / 1e-4;
      EXPECT_NEAR(depthStepAt(c, d), expected, expected * 0.01) << "d " << d << " zero_to_one " << zeroToOne;
    }
    // Beyond about n 2^25 the depth is the far plane's: no step at all.
    EXPECT_TRUE(std::isinf(depthStepAt(c, 1e-4 * std::ldexp(1.0, 25) * 1.01)));
    EXPECT_NEAR(depthCollapseDistance(c), 1e-4 * std::ldexp(1.0, 25), 1.0);
  }
}

TEST(DepthPrecision, ReversedZeroToOneStepIsRelative) {
  // z ~ n / d, stored with float's relative precision 2^-24 .. 2^-23:
  // the step is between 2^-24 d and 2^-23 d (n << d << f).
  const CameraSettings c = perspective(1e-4f, 1e6f, true);
  for (double d : {1.0, 100.0, 1e4}) {
    const double step = depthStepAt(c, d);
    EXPECT_GE(step, std::ldexp(d, -24) * 0.99) << d;
    EXPECT_LE(step, std::ldexp(d, -23) * 1.01) << d;
  }
  EXPECT_TRUE(std::isinf(depthCollapseDistance(c)));
}

// The issue's game-style camera: near 1e-3, far 1e5, a triangle at
// distance 4 (covering the view). OpenGL renders it; so does Tessera, and
// says that depth there resolves about 2^-24 * 16 / 1e-3 = 9.5e-4.
TEST(DepthPrecision, GameCameraRendersWithAWarning) {
  const Scene scene = parseWithMesh(sceneText(R"(, "near": 1e-3, "far": 1e5)"), triangleObj(100, -4));
  EXPECT_EQ(coveredPixels(scene), 32 * 24);
  ASSERT_EQ(scene.warnings.size(), 1u);
  const std::string& w = scene.warnings[0];
  EXPECT_EQ(w.rfind("scene.json: camera.near: ", 0), 0u) << w;
  EXPECT_NE(w.find("at d = 4 (nearest object)"), std::string::npos) << w;
  EXPECT_NE(w.find("docs/numerics.md"), std::string::npos) << w;
  EXPECT_NE(w.find("reversed_z"), std::string::npos) << w;
  const double step = depthStepAt(scene.cameraSettings, 4.0);
  EXPECT_NEAR(step, std::ldexp(1.0, -24) * 16 / 1e-3, 1e-5);
}

TEST(DepthPrecision, NoWarningWithinTheLimits) {
  EXPECT_TRUE(parseWithMesh(sceneText(R"(, "near": 0.1, "far": 100)"), triangleObj(100, -5)).warnings.empty());
  EXPECT_TRUE(parseWithMesh(sceneText(R"(, "near": 1e-4, "far": 1e6, "clip_depth": "zero_to_one", "reversed_z": true)"),
                            triangleObj(100, -5))
                  .warnings.empty());
  const std::string ortho = R"({"image": {"width": 32, "height": 24}, "camera": {"type": "orthographic", )"
                            R"("eye": [0, 0, 0], "target": [0, 0, -1], "left": -1, "right": 1, "bottom": -1, )"
                            R"("top": 1, "near": 1e-30, "far": 1e30}, "objects": [{"mesh": "tri.obj"}]})";
  EXPECT_TRUE(parseWithMesh(ortho, triangleObj(100, -5)).warnings.empty());
}

}  // namespace
}  // namespace tessera::scenes
