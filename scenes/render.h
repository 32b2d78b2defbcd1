// render.h — draws a parsed scene into a framebuffer, one frame at a time,
// and summarizes repeated frames for `tessera render --repeat/--stats`.
// Scene -> cleared framebuffer, every object drawn in order with primitive
// IDs counted across objects; frames -> median/min times and a JSON report.
// Does not: parse scene files (scene_file.h) or write images (image_io.h).
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "raster/framebuffer.h"
#include "raster/renderer.h"
#include "scenes/scene.h"

namespace tessera::scenes {

struct RenderResult {
  raster::FrameStats stats;  // this frame only (the renderer's stats are reset first)
  double msFrame = 0;        // wall time of the whole frame: clear plus every draw
};

// The order renderScene draws the objects in (`tessera render --draw-order`).
// File: as the scene lists them. FrontToBack (the default): nearest first,
// but only where that gives the bytes of the file order for sure: the depth
// test is Less or LEqual with depth writes, every object is drawn in float
// from a prepared mesh, every vertex needs no clipping and its window depth
// is known (shading::windowDepthInterval), and the objects' depth
// intervals, widened by the rasterizer's margin, do not overlap. Then at
// every pixel each fragment of a nearer object is strictly in front of any
// fragment of a farther one, so the same fragment wins in either order,
// while the farther objects' tiles are left out unread (raster: tile depth
// bounds) instead of shaded and overwritten. Otherwise the file order.
enum class DrawOrder { File, FrontToBack };

// Clears `fb` to the scene's background (depth 1, or 0 for reversed depth;
// no primitive), then draws
// each object with shading::drawLitMesh in `order`; object i's triangles
// get primitive IDs starting at the number of triangles of objects 0..i-1
// (in the scene's order, whatever the drawing order).
// `fb` may have any size (the camera maps to the whole framebuffer).
// Throws InputError (file, "objects[i]") when an object cannot be drawn, or
// when the scene has too many triangles for 32-bit primitive IDs.
RenderResult renderScene(const Scene& scene, raster::Renderer& renderer, raster::Framebuffer& fb,
                         DrawOrder order = DrawOrder::FrontToBack);

// Prepares every object's mesh for drawing (SceneObject::prepared), once per
// scene: validated indices, the interleaved vertex arrays, face normals. An
// object whose mesh cannot be prepared is left unprepared, and renderScene
// reports its error as it draws.
void prepareObjects(Scene& scene);

// Total triangles over all objects.
std::uint64_t triangleCount(const Scene& scene);

// Sets the image size (`--size`) and adapts the projection to the new
// aspect ratio: the vertical extent (fovy, or bottom..top) and the view's
// centre are kept, the horizontal extent follows width/height. Exact for
// perspective and orthographic projections alike, as both scale x_clip by
// 1/aspect only. scene.cameraSettings is updated to match (orthographic
// left/right). Throws std::invalid_argument unless both are >= 1.
void setImageSize(Scene& scene, int width, int height);

// Per-frame numbers of a run of repeated frames.
struct FrameSummary {
  raster::FrameStats stats;  // counters of one frame (every frame draws the same);
                             // stage times: the median over frames of each stage
  double msMedian = 0;       // median of RenderResult::msFrame
  double msMin = 0;          // minimum of RenderResult::msFrame
  int frames = 0;
};

// Throws std::invalid_argument for an empty span.
FrameSummary summarizeFrames(std::span<const RenderResult> frames);

// Median of `values` (mean of the two middle values for an even count).
// Throws std::invalid_argument for an empty span.
double median(std::span<const double> values);

// Everything `--stats` reports.
struct StatsReport {
  std::filesystem::path sceneFile;  // empty: the built-in default scene
  std::size_t objects = 0;
  int width = 0, height = 0;
  int threads = 0, tileSize = 0;
  std::string isa;  // the back end's instruction set (raster/isa.h)
  FrameSummary frames;
  double msOutput = 0;  // writing the image (and primitive-ID) files, once, after the last frame
  std::filesystem::path output;
  std::filesystem::path primitiveIds;  // empty: not written
  std::filesystem::path depth;         // empty: not written
  std::filesystem::path exrLayers;     // empty: not written
  bool srgb = false;
  bool halfFloat = false;              // --half: EXR colour as half float
};

// The report as one JSON object, keys in this order:
// {"version", "scene" (string or null), "objects", "width", "height",
//  "threads", "tile_size", "isa", "frames", "triangles_in", "vertices_shaded",
//  "triangles_rasterized", "fragments_shaded", "tiles_behind", "tiles_clean",
//  "ms_median", "ms_min",
//  "ms_per_stage": {"clear", "application", "vertex", "setup", "raster", "output"},
//  "output" (string), "primitive_ids", "depth", "exr_layers" (each a string or
//  null), "encoding" ("linear"|"srgb"), "exr_color" ("float"|"half")}
// docs/cli.md documents each key for users.
std::string statsJson(const StatsReport& report);

}  // namespace tessera::scenes
