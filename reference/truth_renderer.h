// truth_renderer.h — the analytic ground truth of a scene of procedural
// shapes: per pixel centre, a ray from the eye through the same camera as the
// rasterizer's (its float matrices, inverted in double), the exact nearest
// surface in the view volume (reference/intersect.h), the exact normal, and
// the lecture's lighting equation (shading/lighting.h, the ONE equation)
// evaluated in double.
// Scene -> linear RGBA per pixel: colour clamped to [0, 1] as the
// framebuffer write clamps it; alpha 1 where the exact surface covers the
// pixel centre, else 0 with the background's RGB.
// Does not: rasterize, tessellate, anti-alias (one sample per pixel centre),
// or trace mesh files (a clear InputError naming the object).
#pragma once

#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "raster/framebuffer.h"
#include "raster/raster_state.h"
#include "reference/intersect.h"
#include "scenes/scene.h"
#include "shading/lighting.h"

namespace tessera::reference {

// What the truth sees at one window position.
struct TruthSample {
  bool covered = false;           // an (unculled) surface lies on the ray inside the view volume
  int object = -1;                // index into scene.objects, -1 where not covered
  bool frontFacing = false;       // as the rasterizer defines it: counter-clockwise in NDC
  glm::dvec3 posEye{0.0};         // the exact surface point, eye space
  glm::dvec3 normalEye{0.0};      // the unit normal the equation used (flipped for a two-sided back face)
  glm::dvec4 color{0.0};          // the equation's result, unclamped; the background where not covered
};

class TruthRenderer {
 public:
  // Prepares the scene's transforms and lighting tables in double. Throws
  // scenes::InputError naming the object ("objects[2].mesh") for an object
  // that is not a procedural shape, naming "depth" for a depth state other
  // than "the nearest surface wins" (test on, less or lequal, write on), and
  // naming the object for lighting the equation rejects.
  explicit TruthRenderer(const scenes::Scene& scene);

  int width() const { return width_; }
  int height() const { return height_; }

  // The sample at window position (xWindow, yWindow): pixels are unit
  // squares, row 0 at the top, so pixel (x, y) has its centre at
  // (x + 0.5, y + 0.5), as in raster/setup.
  TruthSample trace(double xWindow, double yWindow) const;

  // Every pixel centre into fb (resized to the scene's image size by the
  // caller), rows in parallel on `threads` threads (0: all). Deterministic:
  // each pixel depends only on its own centre.
  void render(raster::Framebuffer& fb, int threads = 0) const;

 private:
  struct TracedObject {
    scenes::ShapeDescription shape;
    glm::dmat4 modelFromEye;   // inverse(eyeFromModel), in double
    glm::dmat4 clipFromModel;  // for facing
    glm::dmat3 normalMatrix;   // transpose(inverse(mat3(eyeFromModel)))
    shading::BasicPreparedLighting<double> lighting;
  };

  int width_, height_;
  raster::CullMode cull_;
  glm::dvec4 background_;
  glm::dmat4 eyeFromClip_;
  double nearNdcZ_ = -1.0, farNdcZ_ = 1.0;  // the camera's depth convention (raster/depth_convention.h)
  std::vector<TracedObject> objects_;
};

// Framebuffer alpha as a coverage mask: 1 where the truth covers the pixel.
inline bool truthCovers(const raster::Framebuffer& truth, int x, int y) { return truth.color(x, y).a > 0.5f; }

}  // namespace tessera::reference
