// extremes_test.cpp — extreme geometry and cameras, rendered or refused
// (scenes/FORMAT.md, "Extremes"): a triangle covering the screen covers
// every pixel however far its corners lie (1e10 to 1e37 scene units), and
// each camera or transform limit is tested on both sides: just inside it
// renders what it should, just outside it is an InputError naming the field.
// Meshes come from memory through parseScene's MeshSource.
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

// Pixels the scene's triangles cover (primitive ID set), after rendering
// with two threads; every colour must be finite.
int coveredPixels(const Scene& scene) {
  raster::Renderer renderer({.threads = 2, .tileSize = 16});
  raster::Framebuffer fb(scene.image.width, scene.image.height);
  renderScene(scene, renderer, fb);
  int covered = 0;
  for (int y = 0; y < fb.height(); ++y) {
    for (int x = 0; x < fb.width(); ++x) {
      covered += fb.primitiveId(x, y) != raster::kNoPrimitive ? 1 : 0;
      const glm::vec4 c = fb.color(x, y);
      EXPECT_TRUE(std::isfinite(c.r) && std::isfinite(c.g) && std::isfinite(c.b) && std::isfinite(c.a))
          << "pixel " << x << "," << y;
    }
  }
  return covered;
}

std::string sceneText(const std::string& camera, const std::string& image = R"({"width": 64, "height": 48})") {
  return R"({"image": )" + image + R"(, "camera": )" + camera + R"(, "objects": [{"mesh": "tri.obj"}]})";
}

const std::string kLookDownZ = R"("type": "perspective", "eye": [0, 0, 0], "target": [0, 0, -1], "up": [0, 1, 0])";

// The issue's case: corners 1e10 away drew only half of the image, from
// about 1e20 on the guard-band cut of the top edge landed at y = 0 (float
// cancellation in raster/clip.cpp), so the top half stayed empty.
TEST(Extremes, WholeScreenTriangleCoversEveryPixelHoweverFar) {
  for (const char* image : {R"({"width": 64, "height": 48})", R"({"width": 640, "height": 480})",
                            R"({"width": 16384, "height": 2})"}) {
    for (double s : {1e6, 1e10, 1e20, 1e30, 1e37}) {
      const Scene scene = parseWithMesh(sceneText("{" + kLookDownZ + "}", image), triangleObj(s, -5));
      EXPECT_EQ(coveredPixels(scene), scene.image.width * scene.image.height) << "corners at " << s << ", " << image;
    }
  }
}

// glm::perspective computes 2 * far * near in float: with near at its
// least (far * 2^-20, below) that stays finite up to far of about 1.3e22.
// Beyond, the camera is refused naming far, where far above 1.7e38 used to
// be accepted and draw nothing.
TEST(Extremes, FarPlaneLimit) {
  const std::string inside = "{" + kLookDownZ + R"(, "near": 9.63e15, "far": 1e22})";
  const Scene scene = parseWithMesh(sceneText(inside), triangleObj(1e24, -5e21));
  EXPECT_EQ(coveredPixels(scene), 64 * 48);
  expectRefused(sceneText("{" + kLookDownZ + R"(, "near": 1.445e16, "far": 1.5e22})"), "camera.far", "overflows");
  expectRefused(sceneText("{" + kLookDownZ + R"(, "near": 2e32, "far": 1.8e38})"), "camera.far", "1.7e38");
  // glm forms 2 * far first: far 3e38 overflows whatever near is.
  expectRefused(sceneText("{" + kLookDownZ + R"(, "near": 0.1, "far": 3e38})"), "camera.far", "1.7e38");
}

// Float depth separates depths only up to about near * 2^24: beyond it they
// all round to 1, the far plane, and a "less" test drops them, as an OpenGL
// driver does. Below near = far * 2^-20 part of [near, far] is lost, so the
// scene renders with a warning (scenes/depth_precision.h); only near <= 0
// is refused. A near of 1e-45 (denormal) renders too, its depths rounding
// to the far plane's value (the warning says so).
TEST(Extremes, NearPlaneLimit) {
  const double far = 100;
  const double limit = std::ldexp(far, -20);
  std::ostringstream ok, low;
  ok.precision(17);
  low.precision(17);
  ok << "{" << kLookDownZ << R"(, "near": )" << limit * 1.01 << R"(, "far": )" << far << "}";
  low << "{" << kLookDownZ << R"(, "near": )" << limit * 0.99 << R"(, "far": )" << far << "}";
  const Scene inside = parseWithMesh(sceneText(ok.str()), triangleObj(1e3, -50));
  EXPECT_EQ(coveredPixels(inside), 64 * 48);
  EXPECT_TRUE(inside.warnings.empty());
  // d = 50 lies well before the collapse at ~near 2^25 = 3168: still drawn.
  const Scene below = parseWithMesh(sceneText(low.str()), triangleObj(1e3, -50));
  EXPECT_EQ(coveredPixels(below), 64 * 48);
  ASSERT_EQ(below.warnings.size(), 1u);
  EXPECT_NE(below.warnings[0].find("camera.near"), std::string::npos) << below.warnings[0];
  const Scene denormal = parseWithMesh(sceneText("{" + kLookDownZ + R"(, "near": 1e-45})"), triangleObj(100, -5));
  EXPECT_LE(coveredPixels(denormal), 64 * 48);  // finite colours (coveredPixels checks), no crash
  ASSERT_EQ(denormal.warnings.size(), 1u);
  EXPECT_NE(denormal.warnings[0].find("depth rounds to the far plane"), std::string::npos) << denormal.warnings[0];
  expectRefused(sceneText("{" + kLookDownZ + R"(, "near": 0})"), "camera.near", "near must be > 0");
  expectRefused(sceneText("{" + kLookDownZ + R"(, "near": -1e-45})"), "camera.near", "near must be > 0");
}

// An orthographic window 1e-45 wide used to pass and draw nothing
// (2 / (right - left) overflows); the narrowest window that works is
// refused one step below.
TEST(Extremes, OrthographicWindowLimit) {
  auto ortho = [](const std::string& lr, const std::string& bt) {
    return R"({"type": "orthographic", "eye": [0, 0, 1], "target": [0, 0, 0], "near": 0, "far": 10, )" + lr + ", " +
           bt + "}";
  };
  // A window 1e-20 wide still works (scene units of 1e-20): a plane 1e-12
  // across covers it.
  const std::string okText = R"({"image": {"width": 64, "height": 48}, "camera": )" +
                             ortho(R"("left": -1e-20, "right": 1e-20)", R"("bottom": -1e-20, "top": 1e-20)") +
                             R"(, "objects": [{"mesh": {"plane": {"size": 1e-12}}}]})";
  EXPECT_EQ(coveredPixels(parseScene(okText, "ortho.json")), 64 * 48);
  expectRefused(sceneText(ortho(R"("left": 0, "right": 1e-45)", R"("bottom": -1, "top": 1)")), "camera.right",
                "overflows");
  expectRefused(sceneText(ortho(R"("left": -1, "right": 1)", R"("bottom": 0, "top": 1e-45)")), "camera.top",
                "overflows");
  expectRefused(sceneText(ortho(R"("left": -3e38, "right": 3e38)", R"("bottom": -1, "top": 1)")), "camera.right",
                "overflows");
  expectRefused(sceneText(R"({"type": "orthographic", "near": -3e38, "far": 3e38})"), "camera.far", "overflows");
}

void expectNear(const glm::mat4& a, const glm::mat4& b, const char* what) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(a[c][r], b[c][r], 1e-6f) << what << " [" << c << "][" << r << "]";
}

// A rotation axis or an up vector of any non-zero length works: 1e-45
// (denormal, its squared length underflows) and 1e30 (overflows) rotate
// exactly as a unit axis does. They used to give NaN matrices.
TEST(Extremes, DenormalAndHugeDirectionsWork) {
  const std::string unit = R"({"image": {"width": 64, "height": 48}, "camera": {"type": "perspective", "eye": [0, 0, 5], "target": [0, 0, 0], "up": [0, 1, 0]}, "objects": [{"mesh": {"cube": {}}, "transform": {"rotate": {"axis": [0, 1, 0], "degrees": 30}}}]})";
  const Scene reference = parseScene(unit, "unit.json");
  for (const char* axis : {"[0, 1e-45, 0]", "[0, 1e30, 0]", "[0, 3e38, 0]"}) {
    std::string text = unit;
    text.replace(text.find("[0, 1, 0], \"degrees\""), 9, axis);
    const Scene scene = parseScene(text, "axis.json");
    expectNear(scene.objects[0].worldFromModel, reference.objects[0].worldFromModel, axis);
  }
  for (const char* up : {"[0, 1e-45, 0]", "[0, 1e30, 0]"}) {
    std::string text = unit;
    text.replace(text.find("\"up\": [0, 1, 0]") + 6, 9, up);
    const Scene scene = parseScene(text, "up.json");
    expectNear(scene.camera.eyeFromWorld, reference.camera.eyeFromWorld, up);
  }
}

// Eye and target so far apart that glm::lookAt's squared length overflows
// (or so close that it underflows) are refused as such, not as "up is
// parallel to the viewing direction".
TEST(Extremes, EyeTargetDistanceLimit) {
  auto camera = [](const char* eye) {
    return std::string(R"({"type": "perspective", "eye": )") + eye + R"(, "target": [0, 0, 0], "near": 1, "far": 1e5})";
  };
  EXPECT_NO_THROW(parseWithMesh(sceneText(camera("[0, 0, 1.8e19]")), triangleObj(1, 0)));
  expectRefused(sceneText(camera("[0, 0, 1.9e19]")), "camera.target", "target - eye");
  expectRefused(sceneText(camera("[0, 0, 3e38]")), "camera.target", "target - eye");
  auto close = [](const char* z) {
    return std::string(R"({"type": "perspective", "eye": [0, 0, )") + z + R"(], "target": [0, 0, 0], "near": 1e-25, "far": 1e-20})";
  };
  EXPECT_NO_THROW(parseWithMesh(sceneText(close("1.1e-19")), triangleObj(1, 0)));
  expectRefused(sceneText(close("1e-19")), "camera.target", "target - eye");
}

}  // namespace
}  // namespace tessera::scenes
