// stiff_truth_test.cpp — stiff lighting cases where the truth exists (issue
// 8, docs/numerics.md): a point light inside the object, on and 1e-3 above
// a surface; the rasterizer in both precisions against the ground truth, no
// NaN or Inf in the truth's samples, error bounded.
#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "raster/framebuffer.h"
#include "raster/renderer.h"
#include "reference/truth_renderer.h"
#include "scenes/render.h"
#include "scenes/scene_file.h"
#include "scenes/shapes.h"

namespace tessera::reference {
namespace {

scenes::Scene oneObject(scenes::SceneObject object, const shading::Light& light, int w = 80, int h = 60) {
  scenes::Scene scene;
  scene.image = {w, h, {0.0f, 0.0f, 0.0f, 1.0f}};
  scene.cameraSettings.eye = {0.0f, 0.0f, 4.0f};
  scene.cameraSettings.target = {0.0f, 0.0f, 0.0f};
  scene.cameraSettings.fovyDegrees = 45.0f;
  scene.camera = scenes::cameraMatrices(scene.cameraSettings, w, h);
  scene.lighting.globalAmbient = {0.0f, 0.0f, 0.0f, 1.0f};
  scene.lighting.lights = {light};
  object.surface.front.ambient = {1.0f, 1.0f, 1.0f, 1.0f};
  object.surface.front.diffuse = {0.6f, 0.6f, 0.6f, 1.0f};
  object.surface.front.specular = {1.0f, 1.0f, 1.0f, 1.0f};
  object.surface.front.shininess = 40.0f;
  scene.objects.push_back(std::move(object));
  return scene;
}

scenes::SceneObject sphere(int stacks = 32) {
  scenes::SceneObject o;
  o.name = "sphere";
  const scenes::SphereParams params{.stacks = stacks, .slices = 2 * stacks, .radius = 1.0f};
  o.mesh = scenes::makeSphere(params);
  o.shape = params;
  return o;
}

scenes::SceneObject plane() {
  scenes::SceneObject o;
  o.name = "plane";
  const scenes::PlaneParams params{.size = 3.0f, .subdivisions = 4};
  o.mesh = scenes::makePlane(params);
  o.shape = params;
  return o;
}

// Inside the sphere every surface point has l = -n (l.n < 0): diffuse and
// specular are 0 and the colour is the light's ambient k_a L_a = 0.25, for
// the truth and every path in both precisions; the truth's samples are finite.
TEST(StiffTruth, PointLightInsideTheSphereLeavesOnlyAmbient) {
  shading::Light light;
  light.position = {0.0f, 0.0f, 0.0f, 1.0f};
  light.ambient = {0.25f, 0.25f, 0.25f, 1.0f};
  light.attenuation = {0.0f, 0.0f, 1.0f};
  light.frame = shading::LightFrame::World;
  scenes::Scene scene = oneObject(sphere(), light);
  const TruthRenderer truth(scene);
  raster::Framebuffer t(scene.image.width, scene.image.height);
  truth.render(t, 1);
  const TruthSample centre = truth.trace(40.5, 30.5);
  ASSERT_TRUE(centre.covered);
  EXPECT_TRUE(std::isfinite(centre.color.r));
  EXPECT_DOUBLE_EQ(centre.color.r, 0.25);
  raster::Renderer renderer(raster::RenderOptions{1, 16});
  for (shading::ShadingPath path : {shading::ShadingPath::FlatConstant, shading::ShadingPath::Flat,
                                    shading::ShadingPath::Gouraud, shading::ShadingPath::Phong}) {
    for (shading::Precision precision : {shading::Precision::Float, shading::Precision::Double}) {
      scene.objects[0].surface.path = path;
      scene.objects[0].surface.precision = precision;
      raster::Framebuffer fb(scene.image.width, scene.image.height);
      scenes::renderScene(scene, renderer, fb);
      int covered = 0;
      for (int y = 0; y < fb.height(); ++y) {
        for (int x = 0; x < fb.width(); ++x) {
          if (fb.primitiveId(x, y) == raster::kNoPrimitive) continue;
          ++covered;
          // Flat and Gouraud interpolate 0.25 with barycentrics summing to 1 within float rounding.
          ASSERT_NEAR(fb.color(x, y).r, 0.25f, 1e-6f) << int(path) << " (" << x << ", " << y << ")";
        }
      }
      EXPECT_GT(covered, 500);
    }
  }
}

// A point light in the plane (d = 0 where it touches) and 1e-3 above it,
// attenuation 1/d^2: the truth's samples stay finite. 1e-3 above, the Phong
// path (exact positions on a plane, up to float interpolation) agrees with
// the truth within 1e-3 (measured 5.8e-4 float, 5.3e-4 double: the float
// interpolation of the position, which double shading cannot remove). In
// the plane, every point has l.n = 0 exactly in the truth but +-1e-8 after
// float rounding, and the `l.n > 0` select (docs/numerics.md G5) switches
// the highlight on or off: the error there is the grazing highlight itself,
// bounded by k_s L_s f(d) max(n.h, 0)^40 (measured 1.4e-2).
TEST(StiffTruth, PointLightOnAndJustAboveAPlane) {
  for (float height : {0.0f, 1e-3f}) {
    shading::Light light;
    light.position = {0.1f, 0.05f, height, 1.0f};
    light.ambient = {0.0f, 0.0f, 0.0f, 1.0f};
    light.attenuation = {0.0f, 0.0f, 1.0f};
    light.frame = shading::LightFrame::World;
    scenes::Scene scene = oneObject(plane(), light);
    scene.objects[0].surface.front.ambient = {0.0f, 0.0f, 0.0f, 1.0f};
    const TruthRenderer truth(scene);
    raster::Framebuffer t(scene.image.width, scene.image.height);
    truth.render(t, 1);
    for (int y = 0; y < t.height(); ++y) {
      for (int x = 0; x < t.width(); ++x) {
        const TruthSample s = truth.trace(x + 0.5, y + 0.5);
        ASSERT_TRUE(std::isfinite(s.color.r) && std::isfinite(s.color.g) && std::isfinite(s.color.b));
      }
    }
    raster::Renderer renderer(raster::RenderOptions{1, 16});
    for (shading::Precision precision : {shading::Precision::Float, shading::Precision::Double}) {
      scene.objects[0].surface.precision = precision;
      raster::Framebuffer fb(scene.image.width, scene.image.height);
      scenes::renderScene(scene, renderer, fb);
      double worst = 0;
      for (int y = 0; y < fb.height(); ++y) {
        for (int x = 0; x < fb.width(); ++x) {
          if (fb.primitiveId(x, y) == raster::kNoPrimitive || !truthCovers(t, x, y)) continue;
          worst = std::max(worst, double(std::abs(fb.color(x, y).r - t.color(x, y).r)));
        }
      }
      std::printf("[ light %g above the plane, %s ] max abs %.3e\n", double(height),
                  precision == shading::Precision::Float ? "float" : "double", worst);
      EXPECT_LT(worst, height > 0.0f ? 1e-3 : 3e-2);
    }
  }
}

}  // namespace
}  // namespace tessera::reference
