// The ground truth against Tessera's own rasterizer, a second and
// independent implementation: the lecture's sphere finely tessellated (256 x
// 512 stacks x slices) on the Phong path must agree with the exact sphere to
// > 80 dB PSNR over the pixels both cover, and their silhouettes to a few
// pixels (tessellation sag 2e-5 r and the 1/256-pixel snap).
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

struct Agreement {
  double psnr = 0;          // over RGB of pixels covered in both, peak 1
  double maxAbs = 0;
  int bothCovered = 0;
  int coverageDiffers = 0;  // covered in exactly one of the two
};

Agreement compare(const raster::Framebuffer& truth, const raster::Framebuffer& raster) {
  Agreement a;
  double sumSquared = 0;
  for (int y = 0; y < truth.height(); ++y) {
    for (int x = 0; x < truth.width(); ++x) {
      const bool t = truthCovers(truth, x, y), r = raster.primitiveId(x, y) != raster::kNoPrimitive;
      if (t != r) ++a.coverageDiffers;
      if (!(t && r)) continue;
      ++a.bothCovered;
      for (int c = 0; c < 3; ++c) {
        const double d = double(truth.color(x, y)[c]) - double(raster.color(x, y)[c]);
        sumSquared += d * d;
        a.maxAbs = std::max(a.maxAbs, std::abs(d));
      }
    }
  }
  a.psnr = 10.0 * std::log10(1.0 / (sumSquared / (3.0 * a.bothCovered)));
  return a;
}

// The default scene's sphere (lecture material, Blinn, light (1, 2, 3) in
// the camera frame) at 256 x 512, shininess 64, 240 x 180 pixels.
scenes::Scene lectureSphere(shading::SpecularModel model) {
  scenes::Scene scene;
  scene.image = {240, 180, {0.1f, 0.1f, 0.1f, 1.0f}};
  scene.cameraSettings.eye = {0.0f, 0.0f, 4.0f};
  scene.cameraSettings.target = {0.0f, 0.0f, 0.0f};
  scene.cameraSettings.fovyDegrees = 45.0f;
  scene.camera = scenes::cameraMatrices(scene.cameraSettings, 240, 180);
  shading::Light light;
  light.position = {1.0f, 2.0f, 3.0f, 1.0f};
  light.ambient = {0.1f, 0.1f, 0.1f, 1.0f};
  scene.lighting.lights = {light};
  scene.lighting.specularModel = model;
  scenes::SceneObject sphere;
  sphere.name = "sphere";
  const scenes::SphereParams params{.stacks = 256, .slices = 512, .radius = 1.0f};
  sphere.mesh = scenes::makeSphere(params);
  sphere.shape = params;
  sphere.worldFromModel = glm::rotate(glm::mat4(1.0f), glm::radians(-90.0f), glm::vec3(1.0f, 0.0f, 0.0f));
  sphere.surface.front.ambient = {0.2f, 0.2f, 0.2f, 1.0f};
  sphere.surface.front.diffuse = {1.0f, 0.8f, 0.0f, 1.0f};
  sphere.surface.front.specular = {1.0f, 1.0f, 1.0f, 1.0f};
  sphere.surface.front.shininess = model == shading::SpecularModel::Blinn ? 64.0f : 16.0f;
  sphere.surface.path = shading::ShadingPath::Phong;
  scene.objects.push_back(std::move(sphere));
  return scene;
}

TEST(TruthVsRaster, FinelyTessellatedPhongSphereAgreesBeyond80dB) {
  for (shading::SpecularModel model : {shading::SpecularModel::Blinn, shading::SpecularModel::Phong}) {
    const scenes::Scene scene = lectureSphere(model);
    raster::Framebuffer truth(scene.image.width, scene.image.height);
    TruthRenderer(scene).render(truth);
    raster::Renderer renderer(raster::RenderOptions{});
    raster::Framebuffer rasterized(scene.image.width, scene.image.height);
    scenes::renderScene(scene, renderer, rasterized);
    const Agreement a = compare(truth, rasterized);
    std::printf("[ truth vs raster, %s ] PSNR %.3f dB, max abs %.3e over %d pixels; coverage differs at %d\n",
                model == shading::SpecularModel::Blinn ? "Blinn 64" : "Phong 16", a.psnr, a.maxAbs, a.bothCovered,
                a.coverageDiffers);
    EXPECT_GT(a.bothCovered, 9000);
    EXPECT_GT(a.psnr, 80.0);
    EXPECT_LT(a.maxAbs, 1e-3);
    EXPECT_LE(a.coverageDiffers, 8);
  }
}

}  // namespace
}  // namespace tessera::reference
