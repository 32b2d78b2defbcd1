// parse_camera.cpp — a scene file's image, camera and depth sections, and
// the camera's matrices (cameraMatrices, scene_file.h); see FORMAT.md.
// Inputs: the "image", "camera" and "depth" fields -> ImageSettings,
// CameraSettings and raster::DepthState, or an InputError naming the field;
// a camera is refused unless its matrices are finite in float.
// Does not: parse the other sections (scene_file.cpp, parse_*.cpp).
#include "scenes/scene_parse.h"

#include <cmath>
#include <string>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include "scenes/scene_file.h"

namespace tessera::scenes {
namespace detail {
namespace {

// The smallest normal float (FLT_MIN).
constexpr float kMinNormalFloat = 1.17549435e-38f;

}  // namespace

ImageSettings parseImage(const Field& f) {
  f.expectObject({"width", "height", "background"});
  ImageSettings image;
  if (auto w = f.find("width")) image.width = w->integer(1, kMaxImageSize);
  if (auto h = f.find("height")) image.height = h->integer(1, kMaxImageSize);
  if (auto b = f.find("background")) image.background = b->colour();
  return image;
}

CameraSettings parseCamera(const Field& f) {
  if (!f.value().is_object()) f.fail(std::string("expected an object, got ") + typeName(f.value()));
  CameraSettings cam;
  cam.type = f.require("type").choice<ProjectionType>(
      {{"perspective", ProjectionType::Perspective}, {"orthographic", ProjectionType::Orthographic}});
  if (cam.type == ProjectionType::Perspective) {
    f.expectObject({"type", "eye", "target", "up", "fovy", "near", "far", "clip_depth", "reversed_z"});
  } else {
    f.expectObject(
        {"type", "eye", "target", "up", "left", "right", "bottom", "top", "near", "far", "clip_depth", "reversed_z"});
    cam.zNear = -1.0f;  // glOrtho's usual unit cube, z_eye in [-1, 1]
    cam.zFar = 1.0f;
  }
  if (auto e = f.find("eye")) cam.eye = e->vec3();
  if (auto t = f.find("target")) cam.target = t->vec3();
  if (auto u = f.find("up")) cam.up = u->nonZeroVec3();
  const glm::vec3 forward = cam.target - cam.eye;
  auto targetField = [&] { return f.find("target") ? *f.find("target") : f; };
  if (forward == glm::vec3(0.0f)) targetField().fail("target equals eye: no viewing direction");
  // glm::lookAt normalizes target - eye in float, squaring its length: the
  // square must be a normal float, else the view is 0 / 0 (and used to be
  // reported as "up is parallel to the viewing direction").
  if (const float squared = glm::dot(forward, forward); !(squared >= kMinNormalFloat && std::isfinite(squared))) {
    targetField().fail("target - eye has length " + formatNumber(glm::length(glm::dvec3(forward))) +
                       " (in float: must be in [1.1e-19, 1.8e19], since glm::lookAt squares it)");
  }
  // |forward x up| / (|forward| |up|) is sin of their angle. Below 1e-6
  // (float rounding of the unit vectors is ~6e-8) glm::lookAt's
  // normalize(cross) would amplify rounding into an arbitrary basis. `up`
  // is scaled by a power of two first (any length works, 1e-45 included).
  const float sine = glm::length(glm::cross(glm::normalize(forward), glm::normalize(unitScale(cam.up))));
  if (!(sine > 1e-6f)) (f.find("up") ? *f.find("up") : f).fail("up is parallel to the viewing direction");

  if (auto c = f.find("clip_depth")) {
    cam.depth.range = c->choice<raster::ClipDepthRange>(
        {{"negative_one_to_one", raster::ClipDepthRange::NegativeOneToOne},
         {"zero_to_one", raster::ClipDepthRange::ZeroToOne}});
  }
  if (auto r = f.find("reversed_z")) cam.depth.reversed = r->boolean();
  if (auto n = f.find("near")) cam.zNear = n->numberFloat();
  if (auto fa = f.find("far")) cam.zFar = fa->numberFloat();
  auto farField = [&] { return f.find("far") ? *f.find("far") : f; };
  if (cam.type == ProjectionType::Perspective) {
    if (auto fovy = f.find("fovy")) {
      cam.fovyDegrees = fovy->numberFloat();
      if (!(cam.fovyDegrees > 0.0f && cam.fovyDegrees < 180.0f)) fovy->fail("fovy must be in (0, 180) degrees");
    }
    if (!(cam.zNear > 0.0f)) (f.find("near") ? *f.find("near") : f).fail("near must be > 0 for a perspective camera");
    if (!(cam.zFar > cam.zNear)) farField().fail("far must be > near");
    // No lower limit on near / far: a near far below far renders as an
    // OpenGL driver renders it, with a warning (depth_precision.h).
  } else {
    if (auto l = f.find("left")) cam.left = l->numberFloat();
    if (auto r = f.find("right")) cam.right = r->numberFloat();
    if (auto b = f.find("bottom")) cam.bottom = b->numberFloat();
    if (auto t = f.find("top")) cam.top = t->numberFloat();
    if (cam.left == cam.right) (f.find("right") ? *f.find("right") : f).fail("left equals right");
    if (cam.bottom == cam.top) (f.find("top") ? *f.find("top") : f).fail("bottom equals top");
    if (cam.zNear == cam.zFar) farField().fail("near equals far");
  }
  // The matrices as the renderer will use them, in float: an entry that
  // overflows (far * near beyond FLT_MAX / 2, an orthographic window 1e-45
  // wide, right - left overflowing, a fovy that underflows) would draw
  // nothing or garbage, so it is refused naming the field it comes from.
  // Column-major: [0] and [3][0] come from fovy/left/right, [1] and [3][1]
  // from fovy/bottom/top, [2] and [3][2] from near/far; the view from eye.
  // The narrowest image (1 x kMaxImageSize) gives the largest x scale.
  const shading::Camera m = cameraMatrices(cam, 1, kMaxImageSize);
  // A diagonal entry of 0 (right - left overflowing to infinity gives
  // 2 / inf) flattens the view as surely as an infinite one.
  auto finiteColumn = [](const glm::mat4& a, int c) {
    return std::isfinite(a[c][0]) && std::isfinite(a[c][1]) && std::isfinite(a[c][2]) && std::isfinite(a[c][3]) &&
           (c == 3 || a[c][c] != 0.0f);
  };
  auto fieldOf = [&](const char* a, const char* b) { return f.find(b) ? *f.find(b) : f.find(a) ? *f.find(a) : f; };
  const bool persp = cam.type == ProjectionType::Perspective;
  const glm::mat4& p = m.clipFromEye;
  if (!finiteColumn(p, 0) || !std::isfinite(p[3][0])) {
    (persp ? fieldOf("fovy", "fovy") : fieldOf("left", "right"))
        .fail(persp ? "fovy is too small: the projection's 1 / tan(fovy / 2) overflows a float"
                    : "2 / (right - left) or (right + left) / (right - left) overflows a float (or right - left does)");
  }
  if (!finiteColumn(p, 1) || !std::isfinite(p[3][1])) {
    (persp ? fieldOf("fovy", "fovy") : fieldOf("bottom", "top"))
        .fail(persp ? "fovy is too small: the projection's 1 / tan(fovy / 2) overflows a float"
                    : "2 / (top - bottom) or (top + bottom) / (top - bottom) overflows a float (or top - bottom does)");
  }
  if (!finiteColumn(p, 2) || !std::isfinite(p[3][2])) {
    fieldOf("near", "far")
        .fail(persp ? "2 * far * near overflows a float in the projection (far must be at most 1.7e38 = FLT_MAX / 2, "
                      "and far * near at most that)"
                    : "2 / (far - near) or (far + near) / (far - near) overflows a float (or far - near does)");
  }
  for (int c = 0; c < 4; ++c) {
    if (!finiteColumn(m.eyeFromWorld, c)) {
      (f.find("eye") ? *f.find("eye") : f).fail("eye is too far from the origin: the view matrix overflows a float");
    }
  }
  return cam;
}

// `nearer` is the default func: "less", or "greater" for reversed depth.
raster::DepthState parseDepth(const Field& f, raster::DepthFunc nearer) {
  f.expectObject({"test", "func", "write"});
  using raster::DepthFunc;
  raster::DepthState depth;
  depth.func = nearer;
  if (auto t = f.find("test")) depth.test = t->boolean();
  if (auto fn = f.find("func")) {
    depth.func = fn->choice<DepthFunc>({{"never", DepthFunc::Never},
                                        {"less", DepthFunc::Less},
                                        {"lequal", DepthFunc::LEqual},
                                        {"equal", DepthFunc::Equal},
                                        {"greater", DepthFunc::Greater},
                                        {"gequal", DepthFunc::GEqual},
                                        {"notequal", DepthFunc::NotEqual},
                                        {"always", DepthFunc::Always}});
  }
  if (auto w = f.find("write")) depth.write = w->boolean();
  return depth;
}

}  // namespace detail

shading::Camera cameraMatrices(const CameraSettings& s, int width, int height) {
  shading::Camera camera;
  // up scaled by a power of two: the same view (glm::lookAt only uses its
  // direction, and the scaling is exact), for any length of up.
  camera.eyeFromWorld = glm::lookAt(s.eye, s.target, detail::unitScale(s.up));
  if (s.type == ProjectionType::Perspective) {
    camera.clipFromEye = raster::perspectiveProjection(glm::radians(s.fovyDegrees), float(width) / float(height),
                                                       s.zNear, s.zFar, s.depth);
  } else {
    camera.clipFromEye = raster::orthographicProjection(s.left, s.right, s.bottom, s.top, s.zNear, s.zFar, s.depth);
  }
  return camera;
}

}  // namespace tessera::scenes
