// default_scene.cpp — the lecture's lit sphere; see default_scene.h.
// Keep in step with scenes/default.json (a test compares the two).
#include "scenes/default_scene.h"

#include <glm/gtc/matrix_transform.hpp>

#include "scenes/scene_file.h"
#include "scenes/shapes.h"

namespace tessera::scenes {

Scene defaultScene() {
  Scene scene;
  scene.image.width = 800;
  scene.image.height = 600;
  scene.image.background = {0.1f, 0.1f, 0.1f, 1.0f};  // dark grey

  scene.cameraSettings.type = ProjectionType::Perspective;
  scene.cameraSettings.eye = {0.0f, 0.0f, 4.0f};
  scene.cameraSettings.target = {0.0f, 0.0f, 0.0f};
  scene.cameraSettings.up = {0.0f, 1.0f, 0.0f};
  scene.cameraSettings.fovyDegrees = 45.0f;
  scene.cameraSettings.zNear = 0.1f;
  scene.cameraSettings.zFar = 100.0f;
  scene.camera = cameraMatrices(scene.cameraSettings, scene.image.width, scene.image.height);

  // Lecture, "Specifying Lighting Parameter": light_ambient {0.1, 0.1, 0.1, 1},
  // diffuse and specular white, light_position {1, 2, 3, 1}. Fixed in the
  // camera frame (the lecture's first case): eye-space (1, 2, 3) is up, right
  // and behind the viewer (who sits at the eye-space origin, looking down -z),
  // so the sphere is lit from the front upper right and the highlight sits
  // in its upper right quadrant, whatever the camera does.
  shading::Light light;
  light.position = {1.0f, 2.0f, 3.0f, 1.0f};
  light.ambient = {0.1f, 0.1f, 0.1f, 1.0f};
  light.diffuse = {1.0f, 1.0f, 1.0f, 1.0f};
  light.specular = {1.0f, 1.0f, 1.0f, 1.0f};
  light.frame = shading::LightFrame::Camera;
  scene.lighting.lights = {light};
  scene.lighting.globalAmbient = {0.2f, 0.2f, 0.2f, 1.0f};  // OpenGL's default
  scene.lighting.specularModel = shading::SpecularModel::Blinn;

  SceneObject sphere;
  sphere.name = "sphere";
  const SphereParams sphereParams{.stacks = 64, .slices = 128, .radius = 1.0f};
  sphere.mesh = makeSphere(sphereParams);
  sphere.shape = sphereParams;
  // The parametric sphere's poles lie on z, towards the viewer; turn them to
  // +-y so the stacks run as horizontal latitude bands (matters for "flat").
  sphere.worldFromModel = glm::rotate(glm::mat4(1.0f), glm::radians(-90.0f), glm::vec3(1.0f, 0.0f, 0.0f));
  // Lecture, "material": reflect_ambient {0.2, 0.2, 0.2, 1}, reflect_diffuse
  // {1.0, 0.8, 0.0, 1} (yellow), reflect_specular {1, 1, 1, 1}. Shininess 100,
  // the low end of the lecture's "100-500 for metallic": a small, clearly
  // visible highlight with the Blinn (n.h) term.
  sphere.surface.front.ambient = {0.2f, 0.2f, 0.2f, 1.0f};
  sphere.surface.front.diffuse = {1.0f, 0.8f, 0.0f, 1.0f};
  sphere.surface.front.specular = {1.0f, 1.0f, 1.0f, 1.0f};
  sphere.surface.front.emission = {0.0f, 0.0f, 0.0f, 1.0f};
  sphere.surface.front.shininess = 100.0f;
  sphere.surface.path = shading::ShadingPath::Phong;
  scene.objects.push_back(std::move(sphere));
  return scene;
}

}  // namespace tessera::scenes
