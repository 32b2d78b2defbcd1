// cross_check.cpp — statistics via compare/, edge distances of coverage
// differences from the scene's geometry.
#include "glsl/cross_check.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tessera::glsl {

namespace {

compare::Image toImage(const scenes::Scene& scene, std::span<const float> rgba) {
  compare::Image image;
  image.width = scene.image.width;
  image.height = scene.image.height;
  image.channels = 4;
  image.channelNames = {"R", "G", "B", "A"};
  image.alphaChannel = 3;
  image.pixels.assign(rgba.begin(), rgba.end());
  return image;
}

compare::IdImage toIds(const scenes::Scene& scene, std::span<const std::uint32_t> ids) {
  return {scene.image.width, scene.image.height, std::vector<std::uint32_t>(ids.begin(), ids.end())};
}

// Window positions (Tessera's: x right, y down, pixel centres at +0.5) of
// the triangles' corners, or none when a corner is not in front of the eye.
class TriangleLocator {
 public:
  explicit TriangleLocator(const scenes::Scene& scene) : scene_(scene) {
    std::uint32_t first = 0;
    for (const scenes::SceneObject& object : scene.objects) {
      firsts_.push_back(first);
      first += std::uint32_t(object.mesh.indices.size() / 3);
    }
  }

  // Distance in pixels from the centre of (x, y) to the nearest edge of
  // triangle `id` (segments), or a negative value when it cannot be said.
  double edgeDistance(std::uint32_t id, int x, int y) const {
    if (id == compare::kNoId || firsts_.empty()) return -1;
    const std::size_t object = std::size_t(std::upper_bound(firsts_.begin(), firsts_.end(), id) - firsts_.begin()) - 1;
    const scenes::SceneObject& o = scene_.objects[object];
    const std::size_t t = id - firsts_[object];
    if (3 * t + 2 >= o.mesh.indices.size()) return -1;
    const glm::mat4 clipFromModel = scene_.camera.clipFromEye * scene_.camera.eyeFromWorld * o.worldFromModel;
    glm::dvec2 w[3];
    for (int k = 0; k < 3; ++k) {
      const glm::vec4 clip = clipFromModel * glm::vec4(o.mesh.positions[o.mesh.indices[3 * t + std::size_t(k)]], 1.0f);
      if (!(clip.w > 0.0f)) return -1;
      w[k] = {(double(clip.x) / clip.w + 1.0) * 0.5 * scene_.image.width,
              (1.0 - double(clip.y) / clip.w) * 0.5 * scene_.image.height};
    }
    const glm::dvec2 c(x + 0.5, y + 0.5);
    double nearest = std::numeric_limits<double>::infinity();
    for (int k = 0; k < 3; ++k) {
      const glm::dvec2 a = w[k], b = w[(k + 1) % 3];
      const glm::dvec2 ab = b - a;
      const double len2 = ab.x * ab.x + ab.y * ab.y;
      const double s = len2 > 0 ? std::clamp(((c - a).x * ab.x + (c - a).y * ab.y) / len2, 0.0, 1.0) : 0.0;
      const glm::dvec2 p = a + s * ab;
      nearest = std::min(nearest, std::hypot(c.x - p.x, c.y - p.y));
    }
    return nearest;
  }

 private:
  const scenes::Scene& scene_;
  std::vector<std::uint32_t> firsts_;
};

}  // namespace

std::vector<float> interleave(std::span<const glm::vec4> colors) {
  std::vector<float> out;
  out.reserve(colors.size() * 4);
  for (const glm::vec4& c : colors) out.insert(out.end(), {c.r, c.g, c.b, c.a});
  return out;
}

CrossCheck crossCheck(const scenes::Scene& scene, std::span<const float> rgbaA, std::span<const std::uint32_t> idsA,
                      std::span<const float> rgbaB, std::span<const std::uint32_t> idsB, double toleranceInPixels) {
  CrossCheck result;
  const compare::Image a = toImage(scene, rgbaA), b = toImage(scene, rgbaB);
  const compare::IdImage ia = toIds(scene, idsA), ib = toIds(scene, idsB);
  const compare::Mask mask = compare::maskFromIds(ia, ib, "tessera", "llvmpipe");
  const compare::NonFinite nonFinite = compare::findNonFiniteMismatches(a, b, mask);
  const double thresholds[] = {0.0, 1.0 / 255.0, 8.0 / 255.0};
  result.color = compare::computeStats(a, b, mask, nonFinite, thresholds);
  result.ids = compare::compareIds(ia, ib, "tessera", "llvmpipe");

  const TriangleLocator locator(scene);
  for (int y = 0; y < scene.image.height; ++y) {
    for (int x = 0; x < scene.image.width; ++x) {
      const std::uint32_t p = ia.at(x, y), q = ib.at(x, y);
      if (p == q) continue;
      if (p == compare::kNoId || q == compare::kNoId) {
        const double d = locator.edgeDistance(p != compare::kNoId ? p : q, x, y);
        if (d < 0) continue;
        ++result.coverageChecked;
        result.maxCoverageEdgeDistance = std::max(result.maxCoverageEdgeDistance, d);
        if (d > toleranceInPixels) ++result.coverageFar;
      } else {
        const double dp = locator.edgeDistance(p, x, y), dq = locator.edgeDistance(q, x, y);
        const bool near = (dp >= 0 && dp <= toleranceInPixels) || (dq >= 0 && dq <= toleranceInPixels);
        ++(near ? result.differentNearEdge : result.differentFar);
      }
    }
  }
  return result;
}

}  // namespace tessera::glsl
