// scenes/render: the --size projection rule against GLM's own projections
// for the new aspect ratio, the frame summary's median/min, and the stats
// JSON's keys.
#include "scenes/render.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <vector>

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "scenes/scene_file.h"

namespace tessera::scenes {
namespace {

void expectMatricesNear(const glm::mat4& a, const glm::mat4& b) {
  // 1e-6 relative: the two are computed by different float expressions
  // (one scaling, one dividing) of entries of order 1.
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) EXPECT_NEAR(a[c][r], b[c][r], 1e-6f * (1.0f + std::abs(b[c][r]))) << c << "," << r;
}

TEST(SetImageSize, PerspectiveEqualsProjectionBuiltForNewAspect) {
  const float fovy = glm::radians(50.0f);
  for (const auto& [w, h] : {std::pair{1920, 1080}, std::pair{100, 400}, std::pair{640, 480}}) {
    Scene scene;
    scene.image.width = 800;
    scene.image.height = 600;
    scene.camera.clipFromEye = glm::perspective(fovy, 800.0f / 600.0f, 0.1f, 50.0f);
    setImageSize(scene, w, h);
    EXPECT_EQ(scene.image.width, w);
    EXPECT_EQ(scene.image.height, h);
    expectMatricesNear(scene.camera.clipFromEye, glm::perspective(fovy, float(w) / float(h), 0.1f, 50.0f));
  }
}

TEST(SetImageSize, OrthographicKeepsVerticalExtentAndCentre) {
  Scene scene;
  scene.image.width = 24;
  scene.image.height = 16;
  scene.camera.clipFromEye = glm::ortho(0.0f, 24.0f, 0.0f, 16.0f, -1.0f, 1.0f);
  setImageSize(scene, 48, 16);
  // Aspect 3 instead of 1.5: height 0..16 kept, width 48 about centre x = 12.
  expectMatricesNear(scene.camera.clipFromEye, glm::ortho(-12.0f, 36.0f, 0.0f, 16.0f, -1.0f, 1.0f));
  EXPECT_THROW(setImageSize(scene, 0, 16), std::invalid_argument);
}

TEST(SetImageSize, CameraSettingsStayInStepWithMatrices) {
  for (ProjectionType type : {ProjectionType::Perspective, ProjectionType::Orthographic}) {
    Scene scene;
    scene.image.width = 30;
    scene.image.height = 20;
    scene.cameraSettings.type = type;
    scene.cameraSettings.left = 2.0f;
    scene.cameraSettings.right = 8.0f;
    scene.camera = cameraMatrices(scene.cameraSettings, 30, 20);
    setImageSize(scene, 10, 40);
    expectMatricesNear(scene.camera.clipFromEye, cameraMatrices(scene.cameraSettings, 10, 40).clipFromEye);
  }
}

TEST(SummarizeFrames, MedianMinAndStageMedians) {
  std::vector<RenderResult> frames(4);
  const double total[4] = {9.0, 3.0, 5.0, 100.0};
  const double vertex[4] = {1.0, 4.0, 2.0, 3.0};
  for (int i = 0; i < 4; ++i) {
    frames[i].msFrame = total[i];
    frames[i].stats.msVertex = vertex[i];
    frames[i].stats.trianglesIn = 7;
  }
  const FrameSummary s = summarizeFrames(frames);
  EXPECT_EQ(s.frames, 4);
  EXPECT_DOUBLE_EQ(s.msMedian, 7.0);  // (5 + 9) / 2
  EXPECT_DOUBLE_EQ(s.msMin, 3.0);
  EXPECT_DOUBLE_EQ(s.stats.msVertex, 2.5);  // (2 + 3) / 2
  EXPECT_EQ(s.stats.trianglesIn, 7u);       // one frame's count, not the sum
  const double odd[3] = {4.0, 1.0, 2.0};
  EXPECT_DOUBLE_EQ(median(odd), 2.0);
  EXPECT_THROW(median(std::span<const double>()), std::invalid_argument);
}

TEST(StatsJson, HasDocumentedKeys) {
  StatsReport report;
  report.width = 3;
  report.height = 2;
  report.frames.stats.fragmentsShaded = 5;
  report.output = "a \"quoted\" name.png";  // must survive JSON escaping
  const nlohmann::json j = nlohmann::json::parse(statsJson(report));
  for (const char* key : {"version", "scene", "objects", "width", "height", "threads", "tile_size", "frames",
                          "triangles_in", "vertices_shaded", "triangles_rasterized", "fragments_shaded", "tiles_behind", "tiles_clean", "ms_median", "ms_min",
                          "ms_per_stage", "output", "primitive_ids", "encoding"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  for (const char* stage : {"clear", "application", "vertex", "setup", "raster", "output"}) {
    EXPECT_TRUE(j["ms_per_stage"].contains(stage)) << stage;
  }
  EXPECT_EQ(j["width"], 3);
  EXPECT_EQ(j["fragments_shaded"], 5);
  EXPECT_EQ(j["output"], "a \"quoted\" name.png");
  EXPECT_TRUE(j["scene"].is_null());
}

template <class T>
bool sameBytes(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// Prepare once, draw many: frames of a prepared scene, repeated into the same
// framebuffer on 2 threads (reused buffers, the flat paths' parallel per-face
// lighting), give the bytes of an unprepared one-thread frame, on every path
// and with two-sided lighting (multi-object.json has a back material).
TEST(PrepareObjects, PreparedFramesEqualUnpreparedOnEveryPath) {
  Scene scene = loadSceneFile(std::filesystem::path(TESSERA_SOURCE_DIR) / "scenes" / "multi-object.json");
  setImageSize(scene, 157, 93);
  for (shading::ShadingPath path : {shading::ShadingPath::FlatConstant, shading::ShadingPath::Flat,
                                    shading::ShadingPath::Gouraud, shading::ShadingPath::Phong}) {
    for (SceneObject& object : scene.objects) {
      object.surface.path = path;
      object.prepared.reset();
    }
    raster::Renderer one(raster::RenderOptions{.threads = 1});
    raster::Framebuffer reference(157, 93);
    renderScene(scene, one, reference);
    prepareObjects(scene);
    for (const SceneObject& object : scene.objects) ASSERT_TRUE(object.prepared && object.prepared->matches(object.mesh));
    raster::Renderer two(raster::RenderOptions{.threads = 2, .tileSize = 16});
    raster::Framebuffer fb(157, 93);
    for (int frame = 0; frame < 2; ++frame) {
      renderScene(scene, two, fb);
      EXPECT_TRUE(sameBytes(fb.colors(), reference.colors())) << int(path) << " frame " << frame;
      EXPECT_TRUE(sameBytes(fb.depths(), reference.depths())) << int(path) << " frame " << frame;
      EXPECT_TRUE(sameBytes(fb.primitiveIds(), reference.primitiveIds())) << int(path) << " frame " << frame;
    }
  }
  // A copied object has its own mesh storage: its prepared data does not match it.
  const SceneObject copy = scene.objects.front();
  EXPECT_FALSE(copy.prepared->matches(copy.mesh));
}

const std::filesystem::path kLayersBackToFront =
    std::filesystem::path(TESSERA_SOURCE_DIR) / "bench" / "scenes" / "layers8-back-to-front.json";

// DrawOrder::FrontToBack on the benchmark's eight layers drawn back to
// front: the bytes of the file order on every path, and (independently of
// it) the counters of drawing only the nearest layer's fragments, the seven
// others left out in every tile.
TEST(DrawOrder, FrontToBackGivesTheFileOrdersBytesAndShadesOnlyTheNearestLayer) {
  const int w = 203, h = 149, tile = 16;
  Scene scene = loadSceneFile(kLayersBackToFront);
  setImageSize(scene, w, h);
  ASSERT_EQ(scene.objects.size(), 8u);
  for (shading::ShadingPath path : {shading::ShadingPath::FlatConstant, shading::ShadingPath::Flat,
                                    shading::ShadingPath::Gouraud, shading::ShadingPath::Phong}) {
    for (SceneObject& object : scene.objects) {
      object.surface.path = path;
      object.prepared.reset();
    }
    prepareObjects(scene);
    raster::Renderer renderer(raster::RenderOptions{.threads = 2, .tileSize = tile});
    raster::Framebuffer asWritten(w, h), nearestFirst(w, h);
    const RenderResult file = renderScene(scene, renderer, asWritten, DrawOrder::File);
    const RenderResult depth = renderScene(scene, renderer, nearestFirst, DrawOrder::FrontToBack);
    EXPECT_TRUE(sameBytes(asWritten.colors(), nearestFirst.colors())) << int(path);
    EXPECT_TRUE(sameBytes(asWritten.depths(), nearestFirst.depths())) << int(path);
    EXPECT_TRUE(sameBytes(asWritten.primitiveIds(), nearestFirst.primitiveIds())) << int(path);
    const std::uint64_t pixels = std::uint64_t(w) * h;
    const std::uint64_t tiles = std::uint64_t((w + tile - 1) / tile) * ((h + tile - 1) / tile);
    EXPECT_EQ(file.stats.fragmentsShaded, 8 * pixels) << int(path);
    EXPECT_EQ(file.stats.tilesBehind, 0u) << int(path);
    EXPECT_EQ(depth.stats.fragmentsShaded, pixels) << int(path);
    EXPECT_EQ(depth.stats.tilesBehind, 7 * tiles) << int(path);
    // The last object of the file, the nearest, owns every pixel (its two
    // triangles' IDs, 14 and 15).
    for (std::uint32_t id : nearestFirst.primitiveIds()) ASSERT_TRUE(id == 14 || id == 15) << id;
  }
}

// Depth intervals that touch keep the file order: here object B is nearer
// than A (its lowest depth is smaller: a small quad in front) but also holds
// A's plane exactly, so A (drawn first in the file) must win there under
// Less; drawn nearest first, B would.
TEST(DrawOrder, OverlappingDepthIntervalsKeepTheFileOrder) {
  const int w = 96, h = 64;
  Scene scene = loadSceneFile(kLayersBackToFront);
  setImageSize(scene, w, h);
  SceneObject a = scene.objects[6];  // the plane at z = -2
  SceneObject b = a;
  const std::uint32_t planeVertices = std::uint32_t(b.mesh.positions.size());
  for (const glm::vec3& corner : {glm::vec3(-0.1f, -0.1f, 0.5f), glm::vec3(0.1f, -0.1f, 0.5f),
                                  glm::vec3(0.1f, 0.1f, 0.5f), glm::vec3(-0.1f, 0.1f, 0.5f)}) {
    b.mesh.positions.push_back(corner);  // a small quad 0.5 nearer, at the centre
    if (!b.mesh.normals.empty()) b.mesh.normals.push_back({0.0f, 0.0f, 1.0f});
  }
  for (std::uint32_t k : {0u, 1u, 2u, 0u, 2u, 3u}) b.mesh.indices.push_back(planeVertices + k);
  const std::uint32_t aTriangles = std::uint32_t(a.mesh.indices.size() / 3);
  scene.objects = {a, b};
  for (SceneObject& object : scene.objects) object.prepared.reset();
  prepareObjects(scene);
  raster::Renderer renderer(raster::RenderOptions{.threads = 2, .tileSize = 16});
  raster::Framebuffer asWritten(w, h), nearestFirst(w, h);
  renderScene(scene, renderer, asWritten, DrawOrder::File);
  renderScene(scene, renderer, nearestFirst, DrawOrder::FrontToBack);
  EXPECT_TRUE(sameBytes(asWritten.colors(), nearestFirst.colors()));
  EXPECT_TRUE(sameBytes(asWritten.primitiveIds(), nearestFirst.primitiveIds()));
  // Independently: A's IDs in a corner (where B ties with it), B's small quad
  // at the centre.
  EXPECT_LT(nearestFirst.primitiveId(2, 2), aTriangles);
  EXPECT_GE(nearestFirst.primitiveId(w / 2, h / 2), 2 * aTriangles);
}

}  // namespace
}  // namespace tessera::scenes
