// truth_renderer.cpp — the analytic ground truth; see truth_renderer.h.
#include "reference/truth_renderer.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>

#include <glm/geometric.hpp>
#include <glm/matrix.hpp>

#include "raster/lane_vec.h"
#include "raster/parallel.h"

namespace tessera::reference {
namespace {

std::string sceneName(const scenes::Scene& scene) {
  return scene.file.empty() ? std::string("<default scene>") : scene.file.string();
}

ShapeHits intersectShape(const scenes::ShapeDescription& shape, const Ray& ray, double tMin, double tMax) {
  return std::visit(
      [&](const auto& params) -> ShapeHits {
        using P = std::decay_t<decltype(params)>;
        if constexpr (std::is_same_v<P, scenes::SphereParams>) return intersectSphere(params, ray, tMin, tMax);
        if constexpr (std::is_same_v<P, scenes::CubeParams>) return intersectCube(params, ray, tMin, tMax);
        if constexpr (std::is_same_v<P, scenes::PlaneParams>) return intersectPlane(params, ray, tMin, tMax);
        if constexpr (std::is_same_v<P, scenes::TorusParams>) return intersectTorus(params, ray, tMin, tMax);
        return {};  // std::monostate: rejected by the constructor
      },
      shape);
}

// Facing exactly as raster/setup defines it — counter-clockwise in NDC —
// evaluated for the infinitesimal surface element at pModel. With clip
// coordinates (X, Y, W) = clipFromModel * p and rows r0, r1, r3 of its 3x3
// part, the Jacobian of (X/W, Y/W) is (1/W^2) [W r0 - X r3; W r1 - Y r3] =
// (1/W^2) [a; b]. A tangent pair (t1, t2) wound counter-clockwise about the
// outward normal (t1 x t2 = n, the meshes' winding, scenes/shapes.h) maps to
// an NDC parallelogram of signed area (1/W^4) (a.t1 b.t2 - a.t2 b.t1) =
// (1/W^4) (a x b).(t1 x t2), so front facing <=> (a x b).n > 0. This needs no
// epsilon and follows any transform: a mirroring worldFromModel or a
// left-handed projection flips it as it flips the mesh's triangles.
bool frontFacing(const glm::dmat4& clipFromModel, const glm::dvec3& pModel, const glm::dvec3& normalModel) {
  const glm::dvec4 clip = clipFromModel * glm::dvec4(pModel, 1.0);
  auto row = [&](int i) { return glm::dvec3(clipFromModel[0][i], clipFromModel[1][i], clipFromModel[2][i]); };
  const glm::dvec3 a = clip.w * row(0) - clip.x * row(3);
  const glm::dvec3 b = clip.w * row(1) - clip.y * row(3);
  return glm::dot(glm::cross(a, b), normalModel) > 0.0;
}

bool culled(raster::CullMode cull, bool front) {
  return (cull == raster::CullMode::Back && !front) || (cull == raster::CullMode::Front && front);
}

// The framebuffer write's clamp (raster/interpolation.h clampUnit): [0, 1], NaN -> 0.
float clampUnit(double v) { return float(v > 0.0 ? (v < 1.0 ? v : 1.0) : 0.0); }

}  // namespace

TruthRenderer::TruthRenderer(const scenes::Scene& scene)
    : width_(scene.image.width),
      height_(scene.image.height),
      cull_(scene.raster.cull),
      background_(scene.image.background) {
  const raster::DepthState& depth = scene.raster.depth;
  const raster::DepthConvention& convention = scene.cameraSettings.depth;
  using raster::DepthFunc;
  const bool nearest = convention.reversed ? depth.func == DepthFunc::Greater || depth.func == DepthFunc::GEqual
                                           : depth.func == DepthFunc::Less || depth.func == DepthFunc::LEqual;
  if (!(depth.test && depth.write && nearest)) {
    throw scenes::InputError(sceneName(scene), "depth",
                             convention.reversed
                                 ? "ground truth shows the nearest surface only: with reversed_z needs test on, func "
                                   "\"greater\" or \"gequal\" and write on"
                                 : "ground truth shows the nearest surface only: needs test on, func \"less\" or "
                                   "\"lequal\" and write on");
  }
  nearNdcZ_ = raster::nearNdcZ(convention);
  farNdcZ_ = raster::farNdcZ(convention);
  // The rasterizer's own float matrices (scenes/render.cpp draws with
  // scene.camera), widened exactly to double and inverted in double, so the
  // truth lines up with the rasterized image pixel for pixel.
  const glm::dmat4 eyeFromWorld(scene.camera.eyeFromWorld);
  const glm::dmat4 clipFromEye(scene.camera.clipFromEye);
  eyeFromClip_ = glm::inverse(clipFromEye);

  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const scenes::SceneObject& object = scene.objects[i];
    const std::string field = "objects[" + std::to_string(i) + "]";
    if (std::holds_alternative<std::monostate>(object.shape)) {
      throw scenes::InputError(sceneName(scene), field + ".mesh",
                               "ground truth supports sphere, plane, cube, torus; not mesh files ('" + object.name +
                                   "')");
    }
    TracedObject traced;
    traced.shape = object.shape;
    const glm::dmat4 eyeFromModel = eyeFromWorld * glm::dmat4(object.worldFromModel);
    traced.modelFromEye = glm::inverse(eyeFromModel);
    traced.clipFromModel = clipFromEye * eyeFromModel;
    // Normals by the inverse transpose, as the shaders' normal matrix
    // (shading/normals.h: the cofactor matrix times sign(det), which is the
    // inverse transpose up to a positive factor that normalization removes).
    traced.normalMatrix = glm::transpose(glm::inverse(glm::dmat3(eyeFromModel)));
    try {
      traced.lighting = shading::prepareLighting<double>(scene.lighting, eyeFromWorld, object.surface.front,
                                                         object.surface.back);
    } catch (const std::invalid_argument& e) {
      throw scenes::InputError(sceneName(scene), field, "cannot light '" + object.name + "': " + e.what());
    }
    objects_.push_back(std::move(traced));
  }
}

TruthSample TruthRenderer::trace(double xWindow, double yWindow) const {
  TruthSample sample;
  sample.color = background_;

  // Window -> NDC (inverse of raster/setup's viewport: y down, NDC +1 at row 0's top).
  const double xNdc = 2.0 * xWindow / double(width_) - 1.0;
  const double yNdc = 1.0 - 2.0 * yWindow / double(height_);
  // The eye-space points of this pixel on the near (z_ndc = -1; 0 or 1 in
  // the other depth conventions) and far (z_ndc = +1; -1 or 0) planes. The
  // segment o + t d, t in [0, 1], between them is
  // exactly what survives near/far clipping, for perspective and
  // orthographic projections alike; t is kept through the affine change to
  // each model frame, so hits of different objects compare directly.
  glm::dvec4 nearEye = eyeFromClip_ * glm::dvec4(xNdc, yNdc, nearNdcZ_, 1.0);
  glm::dvec4 farEye = eyeFromClip_ * glm::dvec4(xNdc, yNdc, farNdcZ_, 1.0);
  const glm::dvec3 origin = glm::dvec3(nearEye) / nearEye.w;
  const glm::dvec3 direction = glm::dvec3(farEye) / farEye.w - origin;

  double bestT = std::numeric_limits<double>::infinity();
  glm::dvec3 bestNormalModel(0.0);
  for (std::size_t i = 0; i < objects_.size(); ++i) {
    const TracedObject& object = objects_[i];
    const Ray rayModel{glm::dvec3(object.modelFromEye * glm::dvec4(origin, 1.0)),
                       glm::dvec3(object.modelFromEye * glm::dvec4(direction, 0.0))};
    const ShapeHits hits = intersectShape(object.shape, rayModel, 0.0, 1.0);
    for (int h = 0; h < hits.count; ++h) {
      const ShapeHit& hit = hits.hits[std::size_t(h)];
      if (!(hit.t < bestT)) break;  // ascending: the rest are farther; ties keep the earlier object (depth less)
      const bool front =
          frontFacing(object.clipFromModel, rayModel.origin + hit.t * rayModel.direction, hit.normalModel);
      if (culled(cull_, front)) continue;  // a culled face is not there; the next surface along the ray may be
      bestT = hit.t;
      bestNormalModel = hit.normalModel;
      sample.covered = true;
      sample.object = int(i);
      sample.frontFacing = front;
      break;
    }
  }
  if (!sample.covered) return sample;

  const TracedObject& object = objects_[std::size_t(sample.object)];
  sample.posEye = origin + bestT * direction;
  glm::dvec3 n = glm::normalize(object.normalMatrix * bestNormalModel);
  // As shading/phong_shader.h: two-sided lighting lights a back face with
  // the back material and the flipped normal; one-sided lighting lights
  // every face with the front material and the unflipped normal.
  const bool useBack = object.lighting.back.has_value() && !sample.frontFacing;
  if (useBack) n = -n;
  sample.normalEye = n;
  using V3 = raster::LaneVec3<double>;
  const raster::LaneVec4<double> c = shading::evaluateLighting<shading::kAllLightingFeatures, double>(
      object.lighting, useBack ? *object.lighting.back : object.lighting.front,
      V3{sample.posEye.x, sample.posEye.y, sample.posEye.z}, V3{n.x, n.y, n.z});
  sample.color = glm::dvec4(c.x, c.y, c.z, c.w);
  return sample;
}

void TruthRenderer::render(raster::Framebuffer& fb, int threads) const {
  if (fb.width() != width_ || fb.height() != height_) {
    throw std::invalid_argument("truth framebuffer is " + std::to_string(fb.width()) + "x" +
                                std::to_string(fb.height()) + ", the scene " + std::to_string(width_) + "x" +
                                std::to_string(height_));
  }
  raster::TaskArena arena(threads);
  arena.parallelFor(std::size_t(height_), 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t y = begin; y < end; ++y) {
      for (int x = 0; x < width_; ++x) {
        const TruthSample s = trace(double(x) + 0.5, double(y) + 0.5);
        // Alpha is the coverage mask, not the material's alpha: 1 covered, 0 not.
        fb.color(x, int(y)) = s.covered ? glm::vec4(clampUnit(s.color.r), clampUnit(s.color.g), clampUnit(s.color.b), 1.0f)
                                        : glm::vec4(glm::vec3(background_), 0.0f);  // as fb.clear writes it
      }
    }
  });
}

}  // namespace tessera::reference
