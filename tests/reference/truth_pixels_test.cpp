// Pins reference/truth_renderer.cpp against pixels computed here by hand:
// each expected value is the lecture's equation written out term by term
//   I = emission + global_ambient k_a + sum_i [ k_a L_ia
//       + f(d_i) spot_i (k_d L_id max(l.n, 0) + k_s L_is max(r.v or n.h, 0)^alpha) ]
// with the pixel's ray and surface point solved by a textbook quadratic (or
// read off an orthographic camera), never by calling the code under test.
#include "reference/truth_renderer.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>

#include "scenes/scene_file.h"

namespace tessera::reference {
namespace {

using glm::dvec3;
using scenes::Scene;
using scenes::SceneObject;
using shading::Light;
using shading::Material;

constexpr double kPi = 3.14159265358979323846;

// The scene's inputs are floats: the hand computations use their exact values.
const dvec3 kKa(double(0.2f));                      // gold's k_a
const dvec3 kKd(1.0, double(0.8f), 0.0);            // gold's k_d
const dvec3 kGlobalAmbient(double(0.2f));           // OpenGL's default
const dvec3 kLightAmbient(double(0.1f));            // pointLight's L_a
const dvec3 kAmbient = kGlobalAmbient * kKa + kKa * kLightAmbient;  // ga k_a + k_a L_a

// A scene of nothing yet: size, camera, global ambient 0.2 (OpenGL's default).
Scene emptyScene(int width, int height, const scenes::CameraSettings& camera) {
  Scene scene;
  scene.image.width = width;
  scene.image.height = height;
  scene.image.background = {0.1f, 0.2f, 0.3f, 1.0f};
  scene.cameraSettings = camera;
  scene.camera = scenes::cameraMatrices(camera, width, height);
  scene.lighting.globalAmbient = {0.2f, 0.2f, 0.2f, 1.0f};
  return scene;
}

scenes::CameraSettings perspective(const glm::vec3& eye, float fovy = 45.0f) {
  scenes::CameraSettings c;
  c.type = scenes::ProjectionType::Perspective;
  c.eye = eye;
  c.target = {0.0f, 0.0f, 0.0f};
  c.fovyDegrees = fovy;
  c.zNear = 0.1f;
  c.zFar = 100.0f;
  return c;
}

SceneObject shapeObject(const scenes::ShapeDescription& shape, const Material& front) {
  SceneObject o;
  o.name = "shape";
  o.shape = shape;
  o.surface.front = front;
  return o;
}

Material gold(float shininess = 100.0f) {
  Material m;
  m.ambient = {0.2f, 0.2f, 0.2f, 1.0f};
  m.diffuse = {1.0f, 0.8f, 0.0f, 1.0f};
  m.specular = {1.0f, 1.0f, 1.0f, 1.0f};
  m.shininess = shininess;
  return m;
}

Light pointLight(const glm::vec4& position, shading::LightFrame frame = shading::LightFrame::Camera) {
  Light l;
  l.position = position;
  l.ambient = {0.1f, 0.1f, 0.1f, 1.0f};
  l.diffuse = {1.0f, 1.0f, 1.0f, 1.0f};
  l.specular = {1.0f, 1.0f, 1.0f, 1.0f};
  l.frame = frame;
  return l;
}

dvec3 d3(const glm::vec4& v) { return dvec3(v.x, v.y, v.z); }

// The eye-space direction of the ray through pixel (x, y) of a symmetric
// perspective projection P: x_ndc = x_eye / (-z_eye) P00, so at z_eye = -1
// x_eye = x_ndc / P00 (and likewise y with P11).
dvec3 perspectiveRay(const Scene& scene, int x, int y) {
  const double xNdc = 2.0 * (x + 0.5) / scene.image.width - 1.0;
  const double yNdc = 1.0 - 2.0 * (y + 0.5) / scene.image.height;
  return {xNdc / double(scene.camera.clipFromEye[0][0]), yNdc / double(scene.camera.clipFromEye[1][1]), -1.0};
}

// Nearest t > 0 of |t dir - centre| = r (eye at the origin), by the textbook
// quadratic t^2 (d.d) - 2 t (d.c) + (c.c - r^2) = 0.
double nearestSphereT(const dvec3& dir, const dvec3& centre, double r) {
  const double a = glm::dot(dir, dir), b = glm::dot(dir, centre), c = glm::dot(centre, centre) - r * r;
  return (b - std::sqrt(b * b - a * c)) / a;
}

void expectColorNear(const glm::dvec4& actual, const dvec3& expected, double tolerance) {
  EXPECT_NEAR(actual.r, expected.r, tolerance);
  EXPECT_NEAR(actual.g, expected.g, tolerance);
  EXPECT_NEAR(actual.b, expected.b, tolerance);
}

// The lit sphere of the lecture: r = 1 at the origin, eye at (0, 0, 4), 65 x
// 65 pixels so that the centre pixel's ray is the optical axis exactly.
Scene litSphere(const Light& light, const Material& material = gold()) {
  Scene scene = emptyScene(65, 65, perspective({0.0f, 0.0f, 4.0f}));
  scene.lighting.lights = {light};
  scene.objects.push_back(shapeObject(scenes::SphereParams{.radius = 1.0f}, material));
  return scene;
}

TEST(TruthPixels, SphereCentreUnderAPointLight) {
  const Scene scene = litSphere(pointLight({1.0f, 2.0f, 3.0f, 1.0f}));
  const TruthSample s = TruthRenderer(scene).trace(32.5, 32.5);
  ASSERT_TRUE(s.covered);
  EXPECT_TRUE(s.frontFacing);
  // Surface point (0, 0, 1) world = (0, 0, -3) eye; n = v = (0, 0, 1).
  EXPECT_NEAR(s.posEye.z, -3.0, 1e-12);
  const dvec3 p(0, 0, -3), n(0, 0, 1), v(0, 0, 1);
  const dvec3 l = glm::normalize(dvec3(1, 2, 3) - p);  // (1, 2, 6) / sqrt(41)
  const dvec3 h = glm::normalize(l + v);
  const dvec3 ks(1), ld(1), ls(1);
  const dvec3 expected =
      kGlobalAmbient * kKa + kKa * kLightAmbient + kKd * ld * glm::dot(l, n) + ks * ls * std::pow(glm::dot(n, h), 100.0);
  expectColorNear(s.color, expected, 1e-12);
  EXPECT_NEAR(glm::dot(l, n), 6.0 / std::sqrt(41.0), 1e-15);  // the hand value of l.n
  // The rendered pixel is the same, clamped (red saturates), alpha = coverage.
  raster::Framebuffer fb(65, 65);
  TruthRenderer(scene).render(fb, 1);
  EXPECT_GT(expected.r, 1.0);
  EXPECT_FLOAT_EQ(fb.color(32, 32).r, 1.0f);
  EXPECT_FLOAT_EQ(fb.color(32, 32).g, float(std::min(expected.g, 1.0)));
  EXPECT_FLOAT_EQ(fb.color(32, 32).b, float(expected.b));
  EXPECT_FLOAT_EQ(fb.color(32, 32).a, 1.0f);
  EXPECT_FLOAT_EQ(fb.color(0, 0).a, 0.0f);
  EXPECT_FLOAT_EQ(fb.color(0, 0).b, 0.3f);  // the background
}

TEST(TruthPixels, TerminatorGetsOnlyAmbientAndDirectionalLightIsLambert) {
  // Directional light towards +x (camera frame). The centre column's rays lie
  // in the plane x = 0, so their surface points have n.x = 0 = l.n: the terminator.
  Light light = pointLight({1.0f, 0.0f, 0.0f, 0.0f});
  const Scene scene = litSphere(light);
  const TruthRenderer truth(scene);
  const dvec3 ambient = kAmbient;
  const TruthSample onTerminator = truth.trace(32.5, 20.5);
  ASSERT_TRUE(onTerminator.covered);
  EXPECT_EQ(onTerminator.normalEye.x, 0.0);
  expectColorNear(onTerminator.color, ambient, 1e-15);
  // Left of it (x < 0): in shadow, also ambient only (no specular either).
  expectColorNear(truth.trace(20.5, 32.5).color, ambient, 1e-15);
  // Right of it: ambient + k_d L_d (l.n) + k_s L_s (n.h)^alpha with l = (1, 0, 0).
  const dvec3 dir = perspectiveRay(scene, 40, 30);
  const dvec3 p = nearestSphereT(dir, {0, 0, -4}, 1.0) * dir;
  const dvec3 n = p - dvec3(0, 0, -4), l(1, 0, 0), v = glm::normalize(-p);
  const dvec3 h = glm::normalize(l + v);
  const dvec3 expected = ambient + kKd * n.x + dvec3(std::pow(glm::dot(n, h), 100.0));
  const TruthSample lit = truth.trace(40.5, 30.5);
  expectColorNear(lit.color, expected, 1e-7);  // the float projection matrix vs its double inverse
  EXPECT_GT(n.x, 0.1);
}

TEST(TruthPixels, InsideAndOutsideASpotCone) {
  // A spotlight at the eye, along the view axis, cutoff 8 degrees, exponent
  // 10: the angle between the axis and the light-to-point ray is the pixel's
  // ray angle. Row 28 of the centre column is ~2.9 degrees off axis, row 14
  // ~12.9 degrees (still on the sphere, which subtends asin(1/4) = 14.5).
  Light light = pointLight({0.0f, 0.0f, 0.0f, 1.0f});
  light.spot = shading::Spot{.direction = {0.0f, 0.0f, -1.0f}, .cutoffDegrees = 8.0f, .exponent = 10.0f};
  const Scene scene = litSphere(light);
  const TruthRenderer truth(scene);
  const dvec3 ambient = kAmbient;
  for (int row : {28, 14}) {
    const dvec3 dir = perspectiveRay(scene, 32, row);
    const dvec3 p = nearestSphereT(dir, {0, 0, -4}, 1.0) * dir;
    const dvec3 n = p - dvec3(0, 0, -4), l = glm::normalize(-p);  // v = l: the light is at the eye
    const double cosTheta = glm::dot(-l, dvec3(0, 0, -1));
    const bool inside = cosTheta >= std::cos(8.0 * kPi / 180.0);
    EXPECT_EQ(inside, row == 28);
    const double spot = inside ? std::pow(cosTheta, 10.0) : 0.0;
    const double lDotN = glm::dot(l, n);
    const dvec3 expected = ambient + spot * (kKd * lDotN + dvec3(std::pow(lDotN, 100.0)));
    const TruthSample s = truth.trace(32.5, row + 0.5);
    ASSERT_TRUE(s.covered) << row;
    expectColorNear(s.color, expected, 1e-7);
    if (!inside) expectColorNear(s.color, ambient, 1e-15);
  }
}

TEST(TruthPixels, Attenuation) {
  Light light = pointLight({1.0f, 2.0f, 3.0f, 1.0f});
  light.attenuation = {0.5f, 0.25f, 0.125f};
  const TruthSample s = TruthRenderer(litSphere(light)).trace(32.5, 32.5);
  const double d = std::sqrt(41.0);  // |(1, 2, 3) - (0, 0, -3)|
  const double f = 1.0 / (0.5 + 0.25 * d + 0.125 * d * d);
  const dvec3 l = dvec3(1, 2, 6) / d, n(0, 0, 1), h = glm::normalize(l + n);
  const dvec3 expected =
      kAmbient + f * (kKd * l.z + dvec3(std::pow(glm::dot(n, h), 100.0)));
  expectColorNear(s.color, expected, 1e-12);
}

TEST(TruthPixels, PhongAndBlinnAtAKnownAngle) {
  // Centre pixel, light straight above the surface point at 45 degrees:
  // l = (0, 1, 1)/sqrt2, n = v = (0, 0, 1). Phong: r = 2(l.n)n - l =
  // (0, -1, 1)/sqrt2, r.v = cos 45; Blinn: h halves the angle, n.h = cos 22.5.
  const double shininess = 10.0;
  for (shading::SpecularModel model : {shading::SpecularModel::Phong, shading::SpecularModel::Blinn}) {
    Scene scene = litSphere(pointLight({0.0f, 3.0f, 0.0f, 1.0f}), gold(float(shininess)));
    scene.lighting.specularModel = model;
    const double cosine = model == shading::SpecularModel::Phong ? std::cos(kPi / 4) : std::cos(kPi / 8);
    const dvec3 expected = kAmbient + kKd * std::cos(kPi / 4) + dvec3(std::pow(cosine, shininess));
    expectColorNear(TruthRenderer(scene).trace(32.5, 32.5).color, expected, 1e-12);
  }
  EXPECT_NEAR(std::pow(std::cos(kPi / 4), 10.0), 1.0 / 32.0, 1e-15);  // the Phong value, 0.03125
}

TEST(TruthPixels, EmissionAndGlobalAmbient) {
  Material m = gold();
  m.emission = {0.3f, 0.1f, 0.05f, 1.0f};
  Scene scene = litSphere(pointLight({1.0f, 2.0f, 3.0f, 1.0f}), m);
  scene.lighting.lights.clear();  // no lights: I = emission + global_ambient k_a
  scene.lighting.globalAmbient = {0.5f, 0.25f, 1.0f, 1.0f};
  const dvec3 emission = d3(m.emission), ga = d3(scene.lighting.globalAmbient), ka = d3(m.ambient);
  expectColorNear(TruthRenderer(scene).trace(32.5, 32.5).color, emission + ga * ka, 1e-15);
  expectColorNear(TruthRenderer(scene).trace(30.5, 40.5).color, emission + ga * ka, 1e-15);
}

TEST(TruthPixels, WorldFrameAndCameraFrameLights) {
  // Eye at (4, 0, 0) looking at the sphere: eye space x = -z_world, y = y,
  // z = x_world - 4. A world-frame light at (10, 0, 0) sits right behind the
  // eye (eye space (0, 0, 6)), so l = n at the centre; the same numbers as a
  // camera-frame light are eye-space (10, 0, 0), off to the right.
  for (shading::LightFrame frame : {shading::LightFrame::World, shading::LightFrame::Camera}) {
    Scene scene = emptyScene(65, 65, perspective({4.0f, 0.0f, 0.0f}));
    Material m = gold();
    m.specular = {0.0f, 0.0f, 0.0f, 1.0f};
    scene.lighting.lights = {pointLight({10.0f, 0.0f, 0.0f, 1.0f}, frame)};
    scene.objects.push_back(shapeObject(scenes::SphereParams{.radius = 1.0f}, m));
    const dvec3 lightEye = frame == shading::LightFrame::World ? dvec3(0, 0, 6) : dvec3(10, 0, 0);
    const dvec3 l = glm::normalize(lightEye - dvec3(0, 0, -3));
    const dvec3 expected = kAmbient + kKd * l.z;
    expectColorNear(TruthRenderer(scene).trace(32.5, 32.5).color, expected, 1e-12);
  }
}

TEST(TruthPixels, OrthographicEllipsoidNormalsByTheInverseTranspose) {
  // Orthographic, 20 pixels per unit: the pixel centre is the surface point's
  // (x, y). The unit sphere scaled by (2, 1, 1) is the ellipsoid
  // (x/2)^2 + y^2 + z^2 = 1 with normal ~ (x/4, y, z).
  scenes::CameraSettings camera;
  camera.type = scenes::ProjectionType::Orthographic;
  camera.eye = {0.0f, 0.0f, 4.0f};
  camera.left = -2.5f;
  camera.right = 2.5f;
  camera.bottom = -1.5f;
  camera.top = 1.5f;
  camera.zNear = 0.1f;
  camera.zFar = 10.0f;
  Scene scene = emptyScene(100, 60, camera);
  Light light = pointLight({0.0f, 1.0f, 1.0f, 0.0f}, shading::LightFrame::World);
  scene.lighting.lights = {light};
  SceneObject o = shapeObject(scenes::SphereParams{.radius = 1.0f}, gold(20.0f));
  o.worldFromModel = glm::scale(glm::mat4(1.0f), glm::vec3(2.0f, 1.0f, 1.0f));
  scene.objects.push_back(o);
  const TruthRenderer truth(scene);
  // x_ndc = P00 x_eye + P30 (glm::ortho's float entries; 2/5 is not a float).
  const glm::mat4& p = scene.camera.clipFromEye;
  for (auto [px, py] : {std::pair{70, 25}, std::pair{30, 40}, std::pair{50, 12}}) {
    const double xNdc = 2.0 * (px + 0.5) / 100.0 - 1.0, yNdc = 1.0 - 2.0 * (py + 0.5) / 60.0;
    const double x = (xNdc - double(p[3][0])) / double(p[0][0]), y = (yNdc - double(p[3][1])) / double(p[1][1]);
    const double z = std::sqrt(1.0 - x * x / 4.0 - y * y);
    const dvec3 pEye(x, y, z - 4.0), n = glm::normalize(dvec3(x / 4.0, y, z));
    const dvec3 l = glm::normalize(dvec3(0, 1, 1)), v = glm::normalize(-pEye), h = glm::normalize(l + v);
    const double lDotN = glm::dot(l, n);
    const dvec3 expected =
        kAmbient + (lDotN > 0 ? kKd * lDotN + dvec3(std::pow(glm::dot(n, h), 20.0)) : dvec3(0.0));
    const TruthSample s = truth.trace(px + 0.5, py + 0.5);
    ASSERT_TRUE(s.covered) << px << "," << py;
    EXPECT_NEAR(s.posEye.z, z - 4.0, 1e-12);
    EXPECT_NEAR(glm::dot(s.normalEye, n), 1.0, 1e-12);
    expectColorNear(s.color, expected, 1e-10);
  }
}

// A square plane facing +z seen from behind (eye at (0, 0, -4)), a light at the eye.
Scene planeFromBehind(bool twoSided, raster::CullMode cull) {
  Scene scene = emptyScene(65, 65, perspective({0.0f, 0.0f, -4.0f}));
  scene.raster.cull = cull;
  scene.lighting.lights = {pointLight({0.0f, 0.0f, 0.0f, 1.0f})};
  SceneObject plane = shapeObject(scenes::PlaneParams{.size = 2.0f}, gold());
  if (twoSided) {
    Material blue;
    blue.ambient = {0.0f, 0.0f, 0.4f, 1.0f};
    blue.diffuse = {0.1f, 0.2f, 0.9f, 1.0f};
    blue.specular = {0.5f, 0.5f, 0.5f, 1.0f};
    blue.shininess = 8.0f;
    plane.surface.back = blue;
  }
  scene.objects.push_back(plane);
  return scene;
}

TEST(TruthPixels, PlaneBackFaceWithTheBackMaterial) {
  // Eye space: the plane is at z = -4, its outward (+z world) normal points
  // away from the viewer: (0, 0, -1) eye. Two-sided: the back material with
  // the flipped normal (0, 0, 1) = l = v = h at the centre pixel.
  const TruthSample back = TruthRenderer(planeFromBehind(true, raster::CullMode::None)).trace(32.5, 32.5);
  ASSERT_TRUE(back.covered);
  EXPECT_FALSE(back.frontFacing);
  EXPECT_NEAR(back.normalEye.z, 1.0, 1e-15);
  const dvec3 kaBack(0, 0, double(0.4f)), kdBack(double(0.1f), double(0.2f), double(0.9f)), ksBack(0.5);
  expectColorNear(back.color, kGlobalAmbient * kaBack + kaBack * kLightAmbient + kdBack * 1.0 + ksBack * 1.0, 1e-12);
  // One-sided: the front material and the unflipped normal, l.n = -1: ambient only.
  const TruthSample oneSided = TruthRenderer(planeFromBehind(false, raster::CullMode::None)).trace(32.5, 32.5);
  ASSERT_TRUE(oneSided.covered);
  EXPECT_NEAR(oneSided.normalEye.z, -1.0, 1e-15);
  expectColorNear(oneSided.color, kAmbient, 1e-15);
  // Back-face culling removes it; front-face culling keeps it.
  EXPECT_FALSE(TruthRenderer(planeFromBehind(true, raster::CullMode::Back)).trace(32.5, 32.5).covered);
  EXPECT_TRUE(TruthRenderer(planeFromBehind(true, raster::CullMode::Front)).trace(32.5, 32.5).covered);
}

TEST(TruthPixels, ACulledFaceRevealsTheNextSurface) {
  // The back-facing plane in front of a sphere: with back-face culling the
  // ray goes on to the sphere; culling front faces instead shows the plane,
  // and past a culled sphere front the sphere's inside (its far half).
  Scene scene = planeFromBehind(true, raster::CullMode::Back);
  SceneObject sphere = shapeObject(scenes::SphereParams{.radius = 0.5f}, gold());
  sphere.worldFromModel = glm::translate(glm::mat4(1.0f), glm::vec3(0.0f, 0.0f, 2.0f));
  scene.objects.push_back(sphere);
  const TruthSample s = TruthRenderer(scene).trace(32.5, 32.5);
  ASSERT_TRUE(s.covered);
  EXPECT_EQ(s.object, 1);
  EXPECT_NEAR(s.posEye.z, -5.5, 1e-12);  // the sphere's near side, z_world = 1.5
  scene.raster.cull = raster::CullMode::Front;
  EXPECT_EQ(TruthRenderer(scene).trace(32.5, 32.5).object, 0);
  scene.objects.erase(scene.objects.begin());
  const TruthSample inside = TruthRenderer(scene).trace(32.5, 32.5);
  EXPECT_FALSE(inside.frontFacing);
  EXPECT_NEAR(inside.posEye.z, -6.5, 1e-12);  // the far side, z_world = 2.5
}

TEST(TruthPixels, CubeFaceThroughAScale) {
  Scene scene = emptyScene(65, 65, perspective({0.0f, 0.0f, 4.0f}));
  scene.lighting.lights = {pointLight({0.0f, 0.0f, 0.0f, 1.0f})};
  SceneObject cube = shapeObject(scenes::CubeParams{.size = 1.0f}, gold());
  cube.worldFromModel = glm::scale(glm::mat4(1.0f), glm::vec3(1.0f, 1.0f, 2.0f));  // front face at z = 1
  scene.objects.push_back(cube);
  const TruthSample s = TruthRenderer(scene).trace(32.5, 32.5);
  ASSERT_TRUE(s.covered);
  EXPECT_NEAR(s.posEye.z, -3.0, 1e-12);
  EXPECT_NEAR(s.normalEye.z, 1.0, 1e-15);
  expectColorNear(s.color, kAmbient + kKd + dvec3(1.0), 1e-12);
}

TEST(TruthCoverage, PerspectiveSilhouetteJustInsideAndJustOutside) {
  // The sphere (radius r, centre at distance D on the axis) covers a pixel
  // centre iff the angle theta between its ray and the axis has
  // sin(theta) <= r / D. Choose r so that the disc's edge passes ~0.005 px
  // inside, then outside, of pixel (80, 50) of a 101 x 101 image.
  const double distance = 5.0;
  for (double side : {+1.0, -1.0}) {
    Scene scene = emptyScene(101, 101, perspective({0.0f, 0.0f, float(distance)}, 30.0f));
    const dvec3 dir = perspectiveRay(scene, 80, 50);
    const double sinTheta = std::abs(dir.x) / glm::length(dir);
    const float radius = float(distance * sinTheta * (1.0 + side * 1e-4));
    scene.objects.push_back(shapeObject(scenes::SphereParams{.radius = radius}, gold()));
    raster::Framebuffer fb(101, 101);
    TruthRenderer(scene).render(fb, 2);
    EXPECT_EQ(truthCovers(fb, 80, 50), side > 0) << "radius " << radius;
    // Every pixel of the image against the analytic test.
    for (int y = 0; y < 101; ++y) {
      for (int x = 0; x < 101; ++x) {
        const dvec3 d = perspectiveRay(scene, x, y);
        const double sine = std::hypot(d.x, d.y) / glm::length(d);
        if (std::abs(sine - double(radius) / distance) < 1e-12) continue;  // on the edge to rounding
        ASSERT_EQ(truthCovers(fb, x, y), sine <= double(radius) / distance) << x << "," << y;
      }
    }
  }
}

TEST(TruthCoverage, OrthographicDiscIsExact) {
  scenes::CameraSettings camera;
  camera.type = scenes::ProjectionType::Orthographic;
  camera.eye = {0.0f, 0.0f, 4.0f};
  camera.left = -1.6f;
  camera.right = 1.6f;
  camera.bottom = -1.2f;
  camera.top = 1.2f;
  camera.zNear = 0.1f;
  camera.zFar = 10.0f;
  Scene scene = emptyScene(160, 120, camera);
  scene.objects.push_back(shapeObject(scenes::SphereParams{.radius = 1.0f}, gold()));
  raster::Framebuffer fb(160, 120);
  TruthRenderer(scene).render(fb, 2);
  int covered = 0;
  for (int y = 0; y < 120; ++y) {
    for (int x = 0; x < 160; ++x) {
      const double wx = -1.6 + (x + 0.5) / 50.0, wy = 1.2 - (y + 0.5) / 50.0;
      const double r2 = wx * wx + wy * wy;
      if (std::abs(r2 - 1.0) < 1e-9) continue;  // on the circle to rounding: either is right
      ASSERT_EQ(truthCovers(fb, x, y), r2 < 1.0) << x << "," << y;
      covered += r2 < 1.0;
    }
  }
  EXPECT_NEAR(covered, kPi * 50 * 50, 60);  // the disc's area in pixels
}

TEST(TruthRenderer, RejectsMeshObjectsAndOtherDepthStates) {
  Scene scene = litSphere(pointLight({1.0f, 2.0f, 3.0f, 1.0f}));
  SceneObject mesh;
  mesh.name = "bunny.obj";
  scene.objects.push_back(mesh);
  try {
    TruthRenderer truth(scene);
    FAIL() << "expected an InputError";
  } catch (const scenes::InputError& e) {
    EXPECT_EQ(e.field, "objects[1].mesh");
    EXPECT_NE(std::string(e.what()).find("ground truth supports sphere, plane, cube, torus; not mesh files"),
              std::string::npos);
  }
  Scene depth = litSphere(pointLight({1.0f, 2.0f, 3.0f, 1.0f}));
  depth.raster.depth.func = raster::DepthFunc::Greater;
  EXPECT_THROW(TruthRenderer truth(depth), scenes::InputError);
}

}  // namespace
}  // namespace tessera::reference
