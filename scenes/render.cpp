#include "scenes/render.h"

#include <algorithm>
#include <chrono>
#include <numeric>
#include <optional>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "raster/depth_bounds.h"
#include "raster/stage_timer.h"
#include "shading/lit_draw.h"
#include "shading/prepared_mesh.h"

namespace tessera::scenes {
namespace {

std::string sceneName(const Scene& scene) {
  return scene.file.empty() ? std::string("<default scene>") : scene.file.string();
}

// DrawOrder::FrontToBack's order, or std::nullopt where it would not be
// the file order's bytes for sure (render.h says when).
std::optional<std::vector<std::size_t>> frontToBackOrder(const Scene& scene, raster::Renderer& renderer,
                                                         const raster::Framebuffer& fb) {
  const raster::DepthState& depth = scene.raster.depth;
  if (scene.objects.size() < 2 || !depth.test || !depth.write ||
      (depth.func != raster::DepthFunc::Less && depth.func != raster::DepthFunc::LEqual)) {
    return std::nullopt;
  }
  std::vector<shading::DepthInterval> intervals;
  for (const SceneObject& object : scene.objects) {
    if (!object.prepared || !object.prepared->matches(object.mesh) ||
        object.surface.precision != shading::Precision::Float) {
      return std::nullopt;
    }
    const std::optional<shading::DepthInterval> interval =
        shading::windowDepthInterval(renderer, fb, scene.raster, *object.prepared, object.worldFromModel, scene.camera);
    if (!interval) return std::nullopt;
    intervals.push_back(*interval);
  }
  std::vector<std::size_t> order(scene.objects.size());
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return intervals[a].lowest < intervals[b].lowest; });
  // Fragments lie within [lowest (1 - 2^-20), highest (1 + 2^-20)] of their
  // object's vertex depths (windowDepthInterval, raster::kDepthRoundingMargin);
  // 4x that, 2^-18, leaves room for a few ulps should a target ever compute
  // a vertex's depth differently.
  constexpr double kMargin = 4.0 * raster::kDepthRoundingMargin;
  for (std::size_t k = 1; k < order.size(); ++k) {
    const double nearerHighest = double(intervals[order[k - 1]].highest) * (1.0 + kMargin);
    if (!(double(intervals[order[k]].lowest) * (1.0 - kMargin) > nearerHighest)) return std::nullopt;
  }
  return order;
}

}  // namespace

void prepareObjects(Scene& scene) {
  for (SceneObject& object : scene.objects) {
    if (object.prepared && object.prepared->matches(object.mesh)) continue;
    try {
      object.prepared = std::make_shared<const shading::PreparedMesh>(object.mesh);
    } catch (const std::invalid_argument&) {
      object.prepared.reset();  // renderScene reports it, naming the object
    }
  }
}

std::uint64_t triangleCount(const Scene& scene) {
  std::uint64_t n = 0;
  for (const SceneObject& object : scene.objects) n += object.mesh.indices.size() / 3;
  return n;
}

RenderResult renderScene(const Scene& scene, raster::Renderer& renderer, raster::Framebuffer& fb, DrawOrder order) {
  // kNoPrimitive is reserved for "no triangle", so the largest usable ID is
  // one below it.
  if (triangleCount(scene) >= std::uint64_t(raster::kNoPrimitive)) {
    throw InputError(sceneName(scene), "objects",
                     std::to_string(triangleCount(scene)) + " triangles do not fit 32-bit primitive IDs");
  }
  renderer.resetStats();
  const auto start = std::chrono::steady_clock::now();
  // Deferred: the first draw clears each tile while it has it in cache.
  renderer.clearAtNextDraw(fb, scene.image.background, raster::clearDepth(scene.cameraSettings.depth));
  std::vector<std::uint32_t> firstPrimitiveIds;  // per object, counted in the scene's order
  std::uint32_t firstPrimitiveId = 0;
  for (const SceneObject& object : scene.objects) {
    firstPrimitiveIds.push_back(firstPrimitiveId);
    firstPrimitiveId += std::uint32_t(object.mesh.indices.size() / 3);
  }
  std::vector<std::size_t> drawOrder(scene.objects.size());
  std::iota(drawOrder.begin(), drawOrder.end(), std::size_t(0));
  if (order == DrawOrder::FrontToBack) {
    raster::StageTimer timer;  // the vertex pass of windowDepthInterval: application-side work
    if (std::optional<std::vector<std::size_t>> sorted = frontToBackOrder(scene, renderer, fb)) drawOrder = *sorted;
    renderer.addApplicationMs(timer.lapMs());
  }
  for (const std::size_t i : drawOrder) {
    const SceneObject& object = scene.objects[i];
    const std::uint32_t firstPrimitiveId = firstPrimitiveIds[i];
    try {
      // Double precision (the reference path) draws from the Mesh itself.
      if (object.prepared && object.prepared->matches(object.mesh) &&
          object.surface.precision == shading::Precision::Float) {
        shading::drawLitMesh(renderer, fb, scene.raster, *object.prepared, object.worldFromModel, scene.camera,
                             scene.lighting, object.surface, firstPrimitiveId);
      } else {  // prepares the mesh for this draw only (timed as application-side work)
        shading::drawLitMesh(renderer, fb, scene.raster, object.mesh, object.worldFromModel, scene.camera,
                             scene.lighting, object.surface, firstPrimitiveId);
      }
    } catch (const std::invalid_argument& e) {
      // The library reports the mesh; the user needs to know which object.
      throw InputError(sceneName(scene), "objects[" + std::to_string(i) + "]",
                       "cannot draw '" + object.name + "': " + e.what());
    }
  }
  renderer.applyPendingClear(fb);  // a scene with no objects: no draw applied it
  RenderResult result;
  result.msFrame = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  result.stats = renderer.stats();
  return result;
}

void setImageSize(Scene& scene, int width, int height) {
  if (width < 1 || height < 1) {
    throw std::invalid_argument("image size " + std::to_string(width) + "x" + std::to_string(height) +
                                " must be at least 1x1");
  }
  // A perspective matrix has x_clip = (f / aspect) x_eye and an orthographic
  // one x_clip = 2 / (right - left) x_eye + c; neither mixes x into the other
  // rows. Scaling row 0 by oldAspect / newAspect therefore equals rebuilding
  // the projection for the new aspect with the vertical extent kept (for the
  // orthographic case about the view's centre, where x_clip = 0).
  const double oldAspect = double(scene.image.width) / double(scene.image.height);
  const double newAspect = double(width) / double(height);
  const float sx = float(oldAspect / newAspect);
  for (int column = 0; column < 4; ++column) scene.camera.clipFromEye[column][0] *= sx;
  // Keep the stated camera in step, so that
  // scene.camera == cameraMatrices(scene.cameraSettings, width, height) still
  // holds: a perspective camera's fovy is unchanged; an orthographic one's
  // left..right widens or narrows about its centre.
  CameraSettings& cam = scene.cameraSettings;
  if (cam.type == ProjectionType::Orthographic) {
    const double centre = 0.5 * (double(cam.left) + double(cam.right));
    const double half = 0.5 * (double(cam.right) - double(cam.left)) / sx;
    cam.left = float(centre - half);
    cam.right = float(centre + half);
  }
  scene.image.width = width;
  scene.image.height = height;
}

double median(std::span<const double> values) {
  if (values.empty()) throw std::invalid_argument("median of no values");
  std::vector<double> sorted(values.begin(), values.end());
  std::sort(sorted.begin(), sorted.end());
  const std::size_t n = sorted.size();
  return n % 2 == 1 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
}

FrameSummary summarizeFrames(std::span<const RenderResult> frames) {
  if (frames.empty()) throw std::invalid_argument("no frames to summarize");
  FrameSummary summary;
  summary.frames = int(frames.size());
  // Counters are the same every frame (same scene, deterministic pipeline);
  // report the last frame's.
  summary.stats = frames.back().stats;
  std::vector<double> total, clear, application, vertex, setup, raster;
  for (const RenderResult& f : frames) {
    total.push_back(f.msFrame);
    clear.push_back(f.stats.msClear);
    application.push_back(f.stats.msApplication);
    vertex.push_back(f.stats.msVertex);
    setup.push_back(f.stats.msSetup);
    raster.push_back(f.stats.msRaster);
  }
  summary.msMedian = median(total);
  summary.msMin = *std::min_element(total.begin(), total.end());
  summary.stats.msClear = median(clear);
  summary.stats.msApplication = median(application);
  summary.stats.msVertex = median(vertex);
  summary.stats.msSetup = median(setup);
  summary.stats.msRaster = median(raster);
  return summary;
}

std::string statsJson(const StatsReport& report) {
  using json = nlohmann::ordered_json;  // keys in the order written, for people reading it
  const raster::FrameStats& s = report.frames.stats;
  json j;
  j["version"] = TESSERA_VERSION;
  j["scene"] = report.sceneFile.empty() ? json(nullptr) : json(report.sceneFile.string());
  j["objects"] = report.objects;
  j["width"] = report.width;
  j["height"] = report.height;
  j["threads"] = report.threads;
  j["tile_size"] = report.tileSize;
  j["isa"] = report.isa;
  j["frames"] = report.frames.frames;
  j["triangles_in"] = s.trianglesIn;
  j["vertices_shaded"] = s.verticesShaded;
  j["triangles_rasterized"] = s.trianglesRasterized;
  j["fragments_shaded"] = s.fragmentsShaded;
  j["tiles_behind"] = s.tilesBehind;
  j["tiles_clean"] = s.tilesClean;
  j["ms_median"] = report.frames.msMedian;
  j["ms_min"] = report.frames.msMin;
  j["ms_per_stage"] = {
      {"clear", s.msClear}, {"application", s.msApplication}, {"vertex", s.msVertex}, {"setup", s.msSetup}, {"raster", s.msRaster}, {"output", report.msOutput}};
  j["output"] = report.output.string();
  j["primitive_ids"] = report.primitiveIds.empty() ? json(nullptr) : json(report.primitiveIds.string());
  j["depth"] = report.depth.empty() ? json(nullptr) : json(report.depth.string());
  j["exr_layers"] = report.exrLayers.empty() ? json(nullptr) : json(report.exrLayers.string());
  j["encoding"] = report.srgb ? "srgb" : "linear";
  j["exr_color"] = report.halfFloat ? "half" : "float";
  return j.dump(2);
}

}  // namespace tessera::scenes
