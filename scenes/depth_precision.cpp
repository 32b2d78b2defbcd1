// depth_precision.cpp — depth steps by the formulas of depth_precision.h,
// and the warning built from them.
#include "scenes/depth_precision.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include <glm/vec4.hpp>

#include "scenes/json_fields.h"

namespace tessera::scenes {

namespace {

bool reversedZeroToOne(const CameraSettings& c) {
  return c.depth.reversed && c.depth.range == raster::ClipDepthRange::ZeroToOne;
}

// One float step above |v| (the spacing of floats there).
double floatStep(double v) {
  const float f = float(std::fabs(v));
  return double(std::nextafter(f, std::numeric_limits<float>::infinity())) - double(f);
}

}  // namespace

double depthCollapseDistance(const CameraSettings& c) {
  if (reversedZeroToOne(c)) return std::numeric_limits<double>::infinity();
  // Standard depth f (d - n) / ((f - n) d) = 1 - n / d (f >> n) rounds to 1
  // once n / d is below half a step of floats under 1 (2^-25).
  return double(c.zNear) * std::ldexp(1.0, 25) * double(c.zFar - c.zNear) / double(c.zFar);
}

double depthStepAt(const CameraSettings& c, double d) {
  const double n = c.zNear, f = c.zFar;
  if (d >= depthCollapseDistance(c)) return std::numeric_limits<double>::infinity();
  const double slope = f * n / ((f - n) * d * d);  // |dz_window / dd|, every convention
  double quantum;
  if (reversedZeroToOne(c)) {
    quantum = floatStep(n * (f - d) / ((f - n) * d));  // stored z = n (f - d) / ((f - n) d)
  } else if (c.depth.range == raster::ClipDepthRange::ZeroToOne) {
    quantum = floatStep(f * (d - n) / ((f - n) * d));  // stored z = f (d - n) / ((f - n) d)
  } else {
    // z_ndc = 2 z - 1 (or its negative, reversed) is rounded, then mapped
    // to z = z_ndc / 2 + 1/2 and rounded again: the coarser of the two.
    const double z = f * (d - n) / ((f - n) * d);
    quantum = std::max(floatStep(2.0 * z - 1.0) / 2.0, floatStep(c.depth.reversed ? 1.0 - z : z));
  }
  return quantum / slope;
}

std::vector<std::string> depthPrecisionWarnings(const Scene& scene) {
  const CameraSettings& c = scene.cameraSettings;
  if (c.type != ProjectionType::Perspective) return {};
  const bool reversed = reversedZeroToOne(c);
  const int exponent = reversed ? -100 : -20;
  const double limit = std::ldexp(double(c.zFar), exponent);
  if (double(c.zNear) >= limit) return {};

  // The objects' distances along the view axis (clip w = -z_eye), from the
  // corners of each mesh's bounding box, within [near, far].
  double nearest = std::numeric_limits<double>::infinity(), farthest = 0;
  for (const SceneObject& object : scene.objects) {
    if (object.mesh.positions.empty()) continue;
    glm::vec3 lo = object.mesh.positions.front(), hi = lo;
    for (const glm::vec3& p : object.mesh.positions) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
    const glm::mat4 eyeFromModel = scene.camera.eyeFromWorld * object.worldFromModel;
    for (int k = 0; k < 8; ++k) {
      const glm::vec4 corner(k & 1 ? hi.x : lo.x, k & 2 ? hi.y : lo.y, k & 4 ? hi.z : lo.z, 1.0f);
      const double d = std::clamp(-double((eyeFromModel * corner).z), double(c.zNear), double(c.zFar));
      nearest = std::min(nearest, d);
      farthest = std::max(farthest, d);
    }
  }

  std::ostringstream s;
  s << "near " << detail::formatNumber(c.zNear) << " is below far * 2^" << exponent << " = " << detail::formatNumber(limit)
    << ": rendered, but float depth ";
  auto at = [&](double d, const char* what) {
    const double step = depthStepAt(c, d);
    s << (std::isinf(step) ? std::string("none") : detail::formatNumber(step)) << " at d = " << detail::formatNumber(d)
      << " (" << what << ")";
  };
  s << "separates distances at least this far apart: ";
  if (farthest > 0) {
    at(nearest, "nearest object");
    if (farthest > nearest) {
      s << " and ";
      at(farthest, "farthest object");
    }
  } else {
    s << "has no object to resolve";
  }
  const double collapse = depthCollapseDistance(c);
  if (collapse < double(c.zFar)) {
    s << "; beyond d = " << detail::formatNumber(collapse)
      << " depth rounds to the far plane's value, and the depth test drops what lies there";
  }
  s << (reversed ? "; near / far is not a normal float there (no convention resolves more)"
                 : "; \"reversed_z\": true with \"clip_depth\": \"zero_to_one\" separates about 1.2e-7 of the "
                   "distance everywhere")
    << " (docs/numerics.md, \"Depth precision\")";
  return {scene.file.string() + ": camera.near: " + s.str()};
}

}  // namespace tessera::scenes
