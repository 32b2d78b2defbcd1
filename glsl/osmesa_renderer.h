// osmesa_renderer.h — draws a scenes::Scene through Mesa's OSMesa on the
// llvmpipe driver with the GLSL 330 shaders of glsl/emitter.h: the same
// lighting as Tessera, run by another implementation.
// Scene -> (once) compiled programs, uniforms set, geometry uploaded into
// buffer objects; per frame: clear, one draw per object in scene order,
// glFinish; then read-back as Tessera lays images out (row 0 at the top,
// linear RGBA clamped to [0, 1], primitive IDs with 0xFFFFFFFF = none).
// Render target: a framebuffer object of the scene's size, RGBA8 or RGBA32F
// colour, 24- or 32-bit float depth, optional R32UI primitive-ID attachment;
// the scene's culling and depth state.
// Does not: share a context between threads, or change the driver once a
// context exists (GALLIUM_DRIVER and LP_NUM_THREADS are read when Mesa's
// llvmpipe screen is created, i.e. at the first context of the process).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "scenes/scene.h"

namespace tessera::glsl {

struct OsmesaTarget {
  bool floatColor = true;       // RGBA32F (exact comparison) or RGBA8 (what an application would use)
  int depthBits = 32;           // 32: DEPTH_COMPONENT32F; 24: DEPTH_COMPONENT24
  bool primitiveIds = true;     // an R32UI attachment for the shaders' primitiveId output
};

class OsmesaRenderer {
 public:
  // Sets GALLIUM_DRIVER=llvmpipe and, when threads > 0, LP_NUM_THREADS=threads
  // (effective only before the process's first OSMesa context), and makes a
  // core-profile 3.3 context current (Debian 12's Mesa 22.3 returns 4.5 core).
  // Returns nullptr with `why` set when OSMesa cannot make one or the
  // renderer is not llvmpipe.
  static std::unique_ptr<OsmesaRenderer> create(int threads, std::string& why);
  ~OsmesaRenderer();
  OsmesaRenderer(const OsmesaRenderer&) = delete;
  OsmesaRenderer& operator=(const OsmesaRenderer&) = delete;

  std::string rendererName() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string glVersion() const;     // GL_VERSION

  // Emits and compiles the scene's programs, sets their uniforms, uploads
  // the geometry, and creates the render target. Throws std::runtime_error
  // (with the GL info log) on a shader that does not compile or link, or a
  // framebuffer that is not complete.
  void prepare(const scenes::Scene& scene, const OsmesaTarget& target = {});
  // Replaces the render target (same scene).
  void setTarget(const OsmesaTarget& target);

  // One frame: clear, every object, glFinish.
  void renderFrame();

  int width() const { return width_; }
  int height() const { return height_; }
  // The last frame, rows top to bottom: RGBA floats clamped to [0, 1].
  std::vector<float> readColor() const;
  // Window depths of the last frame, rows top to bottom (32-bit float for a
  // depthBits 32 target; a 24-bit one is read back as floats).
  std::vector<float> readDepth() const;
  // Primitive IDs, rows top to bottom; requires target.primitiveIds.
  std::vector<std::uint32_t> readPrimitiveIds() const;

 private:
  OsmesaRenderer() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int width_ = 0, height_ = 0;
};

}  // namespace tessera::glsl
