// raster_state.h — fixed-function state of a draw: face culling, the
// clip-space depth range and the depth test. Plain values; the pipeline
// reads them, nothing else.
#pragma once

namespace tessera::raster {

// Front faces are counter-clockwise in normalized device coordinates
// (y up), the lecture's right-hand rule and OpenGL's default glFrontFace(GL_CCW).
enum class CullMode { None, Back, Front };

// Fragment passes when  zFragment <func> zStored  (OpenGL glDepthFunc names).
enum class DepthFunc { Never, Less, LEqual, Equal, Greater, GEqual, NotEqual, Always };

// Which clip-space z survives near/far clipping and how it maps to window
// depth (glClipControl's depth modes; raster/depth_convention.h has the
// projections that target each):
//   NegativeOneToOne (OpenGL, the default): -w <= z <= w, z_window = z_ndc / 2 + 1/2
//   ZeroToOne (Vulkan, Direct3D):            0 <= z <= w, z_window = z_ndc
enum class ClipDepthRange { NegativeOneToOne, ZeroToOne };

struct DepthState {
  // With test == false every fragment passes and depth is not written,
  // as in OpenGL, where disabling GL_DEPTH_TEST also disables depth writes.
  bool test = true;
  DepthFunc func = DepthFunc::Less;
  bool write = true;
};

struct RasterState {
  CullMode cull = CullMode::Back;
  ClipDepthRange clipDepth = ClipDepthRange::NegativeOneToOne;
  DepthState depth;
};

inline bool depthPasses(DepthFunc func, float zFragment, float zStored) {
  switch (func) {
    case DepthFunc::Never: return false;
    case DepthFunc::Less: return zFragment < zStored;
    case DepthFunc::LEqual: return zFragment <= zStored;
    case DepthFunc::Equal: return zFragment == zStored;
    case DepthFunc::Greater: return zFragment > zStored;
    case DepthFunc::GEqual: return zFragment >= zStored;
    case DepthFunc::NotEqual: return zFragment != zStored;
    case DepthFunc::Always: return true;
  }
  return false;
}

}  // namespace tessera::raster
