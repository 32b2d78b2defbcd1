// depth_interval_test.cpp — shading::windowDepthInterval against the window
// depth of OpenGL's perspective projection evaluated in double, and the
// vertices that must make it unknown (behind the eye, outside the guard
// band, beyond the far plane, non-finite).
#include <cmath>
#include <limits>
#include <optional>

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/ext/matrix_transform.hpp>
#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include "shading/prepared_mesh.h"

namespace tessera::shading {
namespace {

constexpr double kNear = 0.5, kFar = 20.0;

// z_window = z_ndc / 2 + 1/2 with z_ndc = (f + n) / (f - n) + 2 f n / ((f - n) z_eye)
// (the OpenGL perspective matrix's third and fourth rows; w_clip = -z_eye).
double windowDepthOf(double zEye) {
  const double zNdc = (kFar + kNear) / (kFar - kNear) + 2.0 * kFar * kNear / ((kFar - kNear) * zEye);
  return 0.5 * zNdc + 0.5;
}

Mesh triangleAt(float zNear, float zFar) {
  Mesh mesh;
  mesh.positions = {{-0.5f, -0.5f, zNear}, {0.5f, -0.5f, zFar}, {0.0f, 0.5f, zFar}};
  mesh.indices = {0, 1, 2};
  return mesh;
}

std::optional<DepthInterval> intervalOf(const Mesh& mesh, const glm::mat4& worldFromModel = glm::mat4(1.0f)) {
  Camera camera;
  camera.clipFromEye = glm::perspective(glm::radians(60.0f), 4.0f / 3.0f, float(kNear), float(kFar));
  raster::Renderer renderer({.threads = 2});
  const raster::Framebuffer fb(64, 48);
  const PreparedMesh prepared(mesh);
  return windowDepthInterval(renderer, fb, raster::RasterState{}, prepared, worldFromModel, camera);
}

TEST(WindowDepthInterval, IsTheProjectionsWindowDepthOfTheNearestAndFarthestVertex) {
  const std::optional<DepthInterval> interval = intervalOf(triangleAt(-2.0f, -6.0f));
  ASSERT_TRUE(interval.has_value());
  // Float transform and snapVertex against the double formula: a few ulps
  // of depths near 0.5..0.95.
  EXPECT_NEAR(interval->lowest, windowDepthOf(-2.0), 1e-6);
  EXPECT_NEAR(interval->highest, windowDepthOf(-6.0), 1e-6);
  // The model transform counts: the same triangle moved 2 units away.
  const std::optional<DepthInterval> moved =
      intervalOf(triangleAt(-2.0f, -6.0f), glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, -2.0f)));
  ASSERT_TRUE(moved.has_value());
  EXPECT_NEAR(moved->lowest, windowDepthOf(-4.0), 1e-6);
  EXPECT_NEAR(moved->highest, windowDepthOf(-8.0), 1e-6);
  // Many vertices, over several of the function's ranges of 16384: the
  // extremes wherever they are.
  Mesh many;
  for (int i = 0; i < 40000; ++i) {
    const float z = -3.0f - float(i % 997) * 0.001f - (i == 31111 ? 5.0f : 0.0f) + (i == 20001 ? 1.0f : 0.0f);
    many.positions.push_back({0.0f, 0.0f, z});
  }
  many.indices = {0, 1, 2};
  const std::optional<DepthInterval> wide = intervalOf(many);
  ASSERT_TRUE(wide.has_value());
  EXPECT_NEAR(wide->lowest, windowDepthOf(-3.0f - float(20001 % 997) * 0.001f + 1.0f), 1e-6);
  EXPECT_NEAR(wide->highest, windowDepthOf(-3.0f - float(31111 % 997) * 0.001f - 5.0f), 1e-6);
}

TEST(WindowDepthInterval, UnknownWhereAVertexWouldBeClipped) {
  EXPECT_FALSE(intervalOf(triangleAt(1.0f, -6.0f)).has_value());    // behind the eye (w < 0)
  EXPECT_FALSE(intervalOf(triangleAt(-0.25f, -6.0f)).has_value());  // in front of the near plane
  EXPECT_FALSE(intervalOf(triangleAt(-2.0f, -30.0f)).has_value());  // beyond the far plane
  Mesh outside = triangleAt(-2.0f, -6.0f);
  outside.positions[1].x = 1e6f;  // far outside the guard band (2^14 pixels)
  EXPECT_FALSE(intervalOf(outside).has_value());
  Mesh nan = triangleAt(-2.0f, -6.0f);
  nan.positions[2].y = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(intervalOf(nan).has_value());
  // A vertex no triangle uses counts too (the interval is over all of them).
  Mesh unused = triangleAt(-2.0f, -6.0f);
  unused.positions.push_back({0.0f, 0.0f, 5.0f});
  EXPECT_FALSE(intervalOf(unused).has_value());
}

}  // namespace
}  // namespace tessera::shading
