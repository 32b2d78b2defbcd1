// lit_draw_test.cpp — rendered pixels of drawLitMesh, per light type and per
// term, against the lighting equation evaluated independently in double
// precision (lighting_reference.h) at each pixel centre's surface point,
// reconstructed analytically from the camera.
//
// Tolerance kOrthoTolerance = 3e-4: with the orthographic camera the quad's
// corners sit on pixel corners, so snapping moves nothing and the only
// position error is float interpolation (~1e-6 units); the float evaluation
// of the equation is within 3e-4 of its magnitude (see lighting_test.cpp);
// colours here are <= 1. kPerspectiveTolerance = 1e-3 adds the 1/512-pixel
// vertex snap of an arbitrary perspective projection: <= 3e-4 scene units
// at these depths, times colour gradients below 2 per unit.
#include <cmath>
#include <functional>
#include <optional>

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include "tests/shading/lighting_reference.h"
#include "tests/shading/render_fixture.h"

namespace tessera::shading {
namespace {

using testing::kHeight;
using testing::kWidth;

constexpr double kOrthoTolerance = 3e-4;
constexpr double kPerspectiveTolerance = 1e-3;
// Pixels whose surface point lies within this of a discontinuity of the
// equation (l.n = 0, spot edge; radians or cosine) may legitimately differ.
constexpr double kDiscontinuityMargin = 1e-3;

// Checks every covered pixel against `expected` (nullopt: skip); returns the
// number of pixels compared.
int expectPixels(const raster::Framebuffer& fb, const std::function<std::optional<glm::dvec4>(int, int)>& expected,
                 double tolerance) {
  int compared = 0, failures = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      if (!testing::covered(fb, x, y)) continue;
      const std::optional<glm::dvec4> want = expected(x, y);
      if (!want) continue;
      const glm::dvec4 c = testing::clampReference(*want);
      const glm::vec4 got = fb.color(x, y);
      for (int k = 0; k < 4; ++k) {
        if (std::abs(double(got[k]) - c[k]) > tolerance && ++failures <= 5) {
          ADD_FAILURE() << "pixel (" << x << ", " << y << ") channel " << k << ": got " << got[k] << ", want " << c[k];
        }
      }
      ++compared;
    }
  }
  EXPECT_EQ(failures, 0);
  return compared;
}

LightingEnvironment emptyEnvironment(glm::vec4 globalAmbient = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f)) {
  LightingEnvironment env;
  env.globalAmbient = globalAmbient;
  return env;
}

Light pointLight(glm::vec3 at, glm::vec3 attenuation = {1.0f, 0.0f, 0.0f}) {
  Light light;
  light.position = glm::vec4(at, 1.0f);
  light.attenuation = attenuation;
  return light;
}

Material matte(glm::vec4 diffuse, glm::vec4 ambient = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f)) {
  Material m;
  m.ambient = ambient;
  m.diffuse = diffuse;
  m.specular = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  return m;
}

// Renders the screen-filling quad at z = -3 along `path` with the
// orthographic camera and compares every pixel with the reference at its
// surface point. Returns the number of pixels compared.
int checkOrthoQuad(const LightingEnvironment& env, const Material& m, ShadingPath path = ShadingPath::Phong) {
  constexpr double kZ = -3.0;
  Surface surface;
  surface.front = m;
  surface.path = path;
  const raster::Framebuffer fb = testing::renderLit(testing::quadMesh(float(kZ)), env, surface, testing::orthoCamera());
  const int compared = expectPixels(
      fb,
      [&](int x, int y) -> std::optional<glm::dvec4> {
        const testing::ReferenceColor ref = testing::referenceLighting(
            env, glm::dmat4(1.0), m, testing::orthoSurfacePoint(x, y, kZ), glm::dvec3(0.0, 0.0, 1.0));
        if (ref.margin < kDiscontinuityMargin) return std::nullopt;
        return ref.color;
      },
      kOrthoTolerance);
  return compared;
}

TEST(LitDraw, AmbientGlobalAndPerLight) {
  LightingEnvironment env = emptyEnvironment({0.2f, 0.3f, 0.4f, 1.0f});
  Light light;
  light.position = {0.0f, 0.0f, 1.0f, 0.0f};
  light.ambient = {0.3f, 0.1f, 0.0f, 1.0f};
  light.diffuse = glm::vec4(0.0f);
  light.specular = glm::vec4(0.0f);
  env.lights = {light, light};
  const Material m = matte({0.0f, 0.0f, 0.0f, 0.5f}, {0.5f, 1.0f, 0.25f, 1.0f});
  EXPECT_EQ(checkOrthoQuad(env, m), kWidth * kHeight);
  // Hand-computed: red 0.5*(0.2 + 0.3 + 0.3) = 0.4, green 1*(0.3 + 0.1 + 0.1) = 0.5, blue 0.25*0.4 = 0.1.
  Surface surface;
  surface.front = m;
  const raster::Framebuffer fb = testing::renderLit(testing::quadMesh(-3.0f), env, surface, testing::orthoCamera());
  EXPECT_NEAR(fb.color(5, 7).r, 0.4f, 1e-6);
  EXPECT_NEAR(fb.color(5, 7).g, 0.5f, 1e-6);
  EXPECT_NEAR(fb.color(5, 7).b, 0.1f, 1e-6);
  EXPECT_EQ(fb.color(5, 7).a, 0.5f);  // alpha = diffuse alpha
}

// The lecture's color = ambient + attenuation * (diffuse + specular): the
// per-light ambient is neither attenuated nor spotted (unlike OpenGL).
TEST(LitDraw, PerLightAmbientIsNeitherAttenuatedNorSpotted) {
  LightingEnvironment env = emptyEnvironment();
  Light spot = pointLight({0.0f, 0.0f, 10.0f}, {0.0f, 0.0f, 4.0f});
  spot.ambient = {0.6f, 0.6f, 0.6f, 1.0f};
  spot.spot = Spot{{0.0f, 0.0f, 1.0f}, 5.0f, 1.0f};  // points away from the quad
  env.lights = {spot};
  const Material m = matte({1.0f, 1.0f, 1.0f, 1.0f}, {0.5f, 0.5f, 0.5f, 1.0f});
  EXPECT_EQ(checkOrthoQuad(env, m), kWidth * kHeight);
  Surface surface;
  surface.front = m;
  const raster::Framebuffer fb = testing::renderLit(testing::quadMesh(-3.0f), env, surface, testing::orthoCamera());
  EXPECT_NEAR(fb.color(30, 20).r, 0.3f, 1e-6);  // 0.5 * 0.6, whatever f(d) and the cone say
}

TEST(LitDraw, Emission) {
  LightingEnvironment env = emptyEnvironment();
  Material m = matte({0.0f, 0.0f, 0.0f, 1.0f});
  m.emission = {0.1f, 0.7f, 0.3f, 1.0f};
  EXPECT_EQ(checkOrthoQuad(env, m), kWidth * kHeight);
}

TEST(LitDraw, DiffuseDirectional) {
  LightingEnvironment env = emptyEnvironment({0.1f, 0.1f, 0.1f, 1.0f});
  Light sun;
  sun.position = {1.0f, 2.0f, 2.0f, 0.0f};  // towards the light; l.n = 2/3
  sun.diffuse = {0.9f, 0.6f, 0.3f, 1.0f};
  env.lights = {sun};
  EXPECT_EQ(checkOrthoQuad(env, matte({0.8f, 0.8f, 0.8f, 1.0f}, {0.2f, 0.2f, 0.2f, 1.0f})), kWidth * kHeight);
}

TEST(LitDraw, DiffusePoint) {
  LightingEnvironment env = emptyEnvironment();
  env.lights = {pointLight({1.0f, -0.5f, -1.0f})};
  EXPECT_GT(checkOrthoQuad(env, matte({0.9f, 0.7f, 0.5f, 1.0f})), kWidth * kHeight * 9 / 10);
}

TEST(LitDraw, Attenuation) {
  LightingEnvironment env = emptyEnvironment();
  env.lights = {pointLight({-1.0f, 0.5f, -1.0f}, {0.5f, 0.3f, 0.2f})};
  EXPECT_GT(checkOrthoQuad(env, matte({1.0f, 1.0f, 1.0f, 1.0f})), kWidth * kHeight * 9 / 10);
}

Material shiny() {
  Material m = matte({0.2f, 0.3f, 0.2f, 1.0f});
  m.specular = {0.8f, 0.8f, 0.6f, 1.0f};
  m.shininess = 12.0f;
  return m;
}

TEST(LitDraw, SpecularPhong) {
  LightingEnvironment env = emptyEnvironment();
  env.specularModel = SpecularModel::Phong;
  env.lights = {pointLight({1.0f, 1.0f, 0.0f})};
  EXPECT_GT(checkOrthoQuad(env, shiny()), kWidth * kHeight * 9 / 10);
}

TEST(LitDraw, SpecularBlinn) {
  LightingEnvironment env = emptyEnvironment();
  env.specularModel = SpecularModel::Blinn;
  env.lights = {pointLight({-1.0f, 1.0f, 0.0f})};
  Material m = shiny();
  m.shininess = convertShininess(m.shininess, SpecularModel::Phong, SpecularModel::Blinn);
  EXPECT_GT(checkOrthoQuad(env, m), kWidth * kHeight * 9 / 10);
}

TEST(LitDraw, SpotConeAndFalloffExactlyZeroOutside) {
  LightingEnvironment env = emptyEnvironment();
  Light spot = pointLight({0.5f, 0.0f, -1.0f});
  spot.spot = Spot{{0.0f, 0.0f, -1.0f}, 35.0f, 6.0f};  // cone radius 2 tan 35 = 1.4 units on the quad
  env.lights = {spot};
  env.specularModel = SpecularModel::Blinn;
  Material m = shiny();
  EXPECT_GT(checkOrthoQuad(env, m), kWidth * kHeight * 9 / 10);
  Surface surface;
  surface.front = m;
  const raster::Framebuffer fb = testing::renderLit(testing::quadMesh(-3.0f), env, surface, testing::orthoCamera());
  int inside = 0, outside = 0;
  for (int y = 0; y < kHeight; ++y) {
    for (int x = 0; x < kWidth; ++x) {
      const glm::dvec3 p = testing::orthoSurfacePoint(x, y, -3.0);
      const double angle = std::atan2(std::hypot(p.x - 0.5, p.y), 2.0) * 180.0 / M_PI;
      if (angle > 35.0 + 0.1) {
        EXPECT_EQ(fb.color(x, y), glm::vec4(0.0f, 0.0f, 0.0f, 1.0f)) << x << ", " << y;
        ++outside;
      } else if (angle < 35.0 - 0.1) {
        EXPECT_GT(fb.color(x, y).r, 0.0f);
        ++inside;
      }
    }
  }
  EXPECT_GT(inside, 100);
  EXPECT_GT(outside, 100);
}

// A light behind the face adds neither diffuse nor specular: the image is
// bit-identical to one where that light has no diffuse and specular colour.
TEST(LitDraw, LightBehindFaceContributesNoDiffuseOrSpecular) {
  for (SpecularModel model : {SpecularModel::Phong, SpecularModel::Blinn}) {
    LightingEnvironment env = emptyEnvironment({0.1f, 0.1f, 0.1f, 1.0f});
    env.specularModel = model;
    Light behind = pointLight({0.3f, 0.2f, -4.0f});  // quad at z = -3 faces +z
    behind.ambient = {0.1f, 0.0f, 0.0f, 1.0f};
    env.lights = {behind, pointLight({1.0f, 1.0f, 0.0f})};
    Material m = shiny();
    m.ambient = {0.5f, 0.5f, 0.5f, 1.0f};
    m.shininess = 1.0f;
    EXPECT_GT(checkOrthoQuad(env, m), kWidth * kHeight * 9 / 10);
    Surface surface;
    surface.front = m;
    const raster::Framebuffer with = testing::renderLit(testing::quadMesh(-3.0f), env, surface, testing::orthoCamera());
    env.lights[0].diffuse = glm::vec4(0.0f);
    env.lights[0].specular = glm::vec4(0.0f);
    const raster::Framebuffer without = testing::renderLit(testing::quadMesh(-3.0f), env, surface, testing::orthoCamera());
    EXPECT_EQ(with.colors(), without.colors());
  }
}

Material backMaterial() {
  Material m = matte({0.1f, 0.9f, 0.2f, 0.6f}, {0.1f, 0.1f, 0.1f, 1.0f});
  m.specular = {0.5f, 0.5f, 0.5f, 1.0f};
  m.shininess = 8.0f;
  return m;
}

// A quad wound clockwise as seen from the camera (a back face), cull none.
raster::Framebuffer renderBackFace(const LightingEnvironment& env, const Surface& surface) {
  return testing::renderLit(testing::quadMesh(-3.0f, 6.0f, /*reversed=*/true), env, surface, testing::orthoCamera(),
                            raster::CullMode::None);
}

TEST(LitDraw, TwoSidedBackFaceUsesBackMaterialAndFlippedNormal) {
  LightingEnvironment env = emptyEnvironment({0.2f, 0.2f, 0.2f, 1.0f});
  env.lights = {pointLight({0.5f, 0.5f, -1.0f})};  // on the camera's side
  for (ShadingPath path : {ShadingPath::Phong, ShadingPath::Gouraud, ShadingPath::Flat, ShadingPath::FlatConstant}) {
    Surface surface;
    surface.front = shiny();
    surface.back = backMaterial();
    surface.path = path;
    const raster::Framebuffer fb = renderBackFace(env, surface);
    if (path == ShadingPath::Phong) {
      const int compared = expectPixels(
          fb,
          [&](int x, int y) -> std::optional<glm::dvec4> {
            const testing::ReferenceColor ref = testing::referenceLighting(
                env, glm::dmat4(1.0), *surface.back, testing::orthoSurfacePoint(x, y, -3.0), glm::dvec3(0, 0, 1));
            if (ref.margin < kDiscontinuityMargin) return std::nullopt;
            return ref.color;
          },
          kOrthoTolerance);
      EXPECT_GT(compared, kWidth * kHeight * 9 / 10);
    }
    // Every path: the back material's alpha and a lit (not ambient-only) green.
    EXPECT_EQ(fb.color(32, 24).a, 0.6f) << int(path);
    EXPECT_GT(fb.color(32, 24).g, 0.1f * 0.2f + 0.05f) << int(path);
  }
}

TEST(LitDraw, OneSidedBackFaceUsesFrontMaterialAndUnflippedNormal) {
  LightingEnvironment env = emptyEnvironment({0.2f, 0.2f, 0.2f, 1.0f});
  env.lights = {pointLight({0.5f, 0.5f, -1.0f})};
  Surface surface;
  surface.front = shiny();
  surface.front.ambient = {0.3f, 0.4f, 0.5f, 1.0f};
  const raster::Framebuffer fb = renderBackFace(env, surface);
  // The unflipped normal (0, 0, -1) faces away from the light: ambient only.
  const int compared = expectPixels(
      fb,
      [&](int x, int y) -> std::optional<glm::dvec4> {
        return testing::referenceLighting(env, glm::dmat4(1.0), surface.front, testing::orthoSurfacePoint(x, y, -3.0),
                                          glm::dvec3(0, 0, -1))
            .color;
      },
      kOrthoTolerance);
  EXPECT_EQ(compared, kWidth * kHeight);
  EXPECT_NEAR(fb.color(10, 10).b, 0.5f * 0.2f, 1e-6);
}

// The lecture's two frames, under a perspective camera looking at a quad in
// the world plane z = 0: a world-frame light moves with the world, a
// camera-frame light (a headlight) with the camera.
TEST(LitDraw, CameraAndWorldFrameLights) {
  const Camera camera = testing::perspectiveCamera({1.0f, 1.5f, 6.0f}, {0.0f, 0.0f, 0.0f});
  LightingEnvironment env = emptyEnvironment({0.05f, 0.05f, 0.05f, 1.0f});
  env.specularModel = SpecularModel::Blinn;
  Light world = pointLight({0.5f, 1.0f, 2.0f}, {1.0f, 0.1f, 0.02f});
  world.frame = LightFrame::World;
  world.diffuse = {0.8f, 0.4f, 0.2f, 1.0f};
  world.specular = {0.3f, 0.3f, 0.3f, 1.0f};
  Light headlight = pointLight({0.0f, 0.0f, 0.0f});
  headlight.diffuse = {0.1f, 0.3f, 0.5f, 1.0f};
  headlight.specular = glm::vec4(0.0f);
  env.lights = {world, headlight};
  Material m = matte({0.9f, 0.9f, 0.9f, 1.0f}, {0.5f, 0.5f, 0.5f, 1.0f});
  m.specular = {0.5f, 0.5f, 0.5f, 1.0f};
  m.shininess = 4.0f;
  Surface surface;
  surface.front = m;
  const shading::Mesh quad = testing::quadMesh(0.0f, 3.0f);
  const raster::Framebuffer fb = testing::renderLit(quad, env, surface, camera);

  const glm::dmat4 eyeFromWorld(camera.eyeFromWorld);
  const glm::dvec3 planePoint = glm::dvec3(eyeFromWorld * glm::dvec4(0, 0, 0, 1));
  const glm::dvec3 planeNormal = glm::dmat3(eyeFromWorld) * glm::dvec3(0, 0, 1);
  const int compared = expectPixels(
      fb,
      [&](int x, int y) -> std::optional<glm::dvec4> {
        const glm::dvec3 p = testing::perspectiveSurfacePoint(camera, x, y, planePoint, planeNormal);
        const testing::ReferenceColor ref = testing::referenceLighting(env, eyeFromWorld, m, p, planeNormal);
        if (ref.margin < kDiscontinuityMargin) return std::nullopt;
        return ref.color;
      },
      kPerspectiveTolerance);
  EXPECT_GT(compared, kWidth * kHeight / 2);

  // The world light, re-expressed in the camera frame, lights identically.
  LightingEnvironment moved = env;
  moved.lights[0].frame = LightFrame::Camera;
  moved.lights[0].position = camera.eyeFromWorld * world.position;
  const raster::Framebuffer same = testing::renderLit(quad, moved, surface, camera);
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x)
      for (int k = 0; k < 4; ++k) EXPECT_NEAR(same.color(x, y)[k], fb.color(x, y)[k], 1e-5) << x << ", " << y;
  // Moving the camera moves the headlight with it but not the world light:
  // the images differ (a light stuck to one frame would make them equal).
  moved.lights[0].frame = LightFrame::World;
  moved.lights[0].position = world.position;
  moved.lights[1].frame = LightFrame::World;
  const raster::Framebuffer headlightInWorld = testing::renderLit(quad, moved, surface, camera);
  EXPECT_NE(headlightInWorld.colors(), fb.colors());
}

// Gouraud and flat: each pixel is the barycentric interpolation (linear on
// screen under the orthographic camera) of the reference at the triangle's
// vertices; flat_constant: the reference at the triangle's centroid.
TEST(LitDraw, PerVertexPathsInterpolateTheEquationAtTheVertices) {
  constexpr double kZ = -3.0;
  LightingEnvironment env = emptyEnvironment({0.1f, 0.1f, 0.1f, 1.0f});
  env.lights = {pointLight({1.0f, -0.5f, -1.0f}, {1.0f, 0.2f, 0.0f})};
  Material m = shiny();
  m.shininess = 3.0f;
  const shading::Mesh quad = testing::quadMesh(float(kZ), 4.0f);
  for (ShadingPath path : {ShadingPath::Gouraud, ShadingPath::Flat, ShadingPath::FlatConstant}) {
    Surface surface;
    surface.front = m;
    surface.path = path;
    const raster::Framebuffer fb = testing::renderLit(quad, env, surface, testing::orthoCamera());
    const auto at = [&](const glm::vec3& p) {
      return testing::referenceLighting(env, glm::dmat4(1.0), m, glm::dvec3(p), glm::dvec3(0, 0, 1)).color;
    };
    const int compared = expectPixels(
        fb,
        [&](int x, int y) -> std::optional<glm::dvec4> {
          const std::uint32_t t = fb.primitiveId(x, y);
          const glm::dvec3 a(quad.positions[quad.indices[3 * t]]), b(quad.positions[quad.indices[3 * t + 1]]),
              c(quad.positions[quad.indices[3 * t + 2]]);
          if (path == ShadingPath::FlatConstant) return at(glm::vec3((a + b + c) / 3.0));
          const glm::dvec3 p = testing::orthoSurfacePoint(x, y, kZ);
          const double area = glm::cross(b - a, c - a).z;
          const double wa = glm::cross(b - p, c - p).z / area, wb = glm::cross(c - p, a - p).z / area;
          return wa * at(glm::vec3(a)) + wb * at(glm::vec3(b)) + (1.0 - wa - wb) * at(glm::vec3(c));
        },
        kOrthoTolerance);
    EXPECT_EQ(compared, kWidth * kHeight) << int(path);
  }
}

TEST(LitDraw, RejectsMismatchedNormals) {
  shading::Mesh mesh = testing::quadMesh(-3.0f);
  mesh.normals.pop_back();
  raster::Renderer renderer(raster::RenderOptions{1, 16});
  raster::Framebuffer fb(8, 8);
  EXPECT_THROW(drawLitMesh(renderer, fb, {}, mesh, glm::mat4(1.0f), testing::orthoCamera(), {}, {}, 0),
               std::invalid_argument);
  mesh = testing::quadMesh(-3.0f);
  mesh.indices.push_back(9);
  EXPECT_THROW(drawLitMesh(renderer, fb, {}, mesh, glm::mat4(1.0f), testing::orthoCamera(), {}, {}, 0),
               std::invalid_argument);
}

}  // namespace
}  // namespace tessera::shading
