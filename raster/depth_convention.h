// depth_convention.h — which depths the framebuffer holds: the clip-space
// depth range (raster_state.h, ClipDepthRange) and whether depth is
// reversed (near -> 1, far -> 0), with the projection matrices, depth test
// and clear value that belong to each.
//
// Window depth of a point at eye distance d (d = -z_eye > 0), perspective,
// near n, far f, in exact arithmetic (the same for both depth ranges):
//   standard:  z_window = f (d - n) / ((f - n) d)   near 0, far 1, test less,    clear 1
//   reversed:  z_window = n (f - d) / ((f - n) d)   near 1, far 0, test greater, clear 0
// They differ in float. Standard depth crowds the far distances just below
// 1, where floats are 2^-24 apart: d is resolved to ~2^-24 d^2 / n. Reversed
// depth in the ZeroToOne range puts them at z_window ~ n / d, small floats
// of full relative precision: d is resolved to ~2^-23 d at every distance
// (docs/numerics.md, "Depth precision"). In the OpenGL range the clip z of
// either direction is +-(d - 2n) rounded to float, which loses 2n entirely
// beyond d ~ n 2^24 (depth = the far plane) in both directions; nearer than
// that, reversed depth resolves well here because setup divides and maps to
// the window in double, but not on a GPU, whose float z_ndc ~ -1 holds only
// 2^-24 absolute. Use ZeroToOne for reversed depth.
// Orthographic depth is linear in d; reversing it only mirrors it.
// Does not: decide the scene's convention (scenes/ reads it from the camera).
#pragma once

#include <glm/mat4x4.hpp>

#include "raster/raster_state.h"

namespace tessera::raster {

struct DepthConvention {
  ClipDepthRange range = ClipDepthRange::NegativeOneToOne;
  bool reversed = false;  // near -> window depth 1, far -> 0
};

// The depth buffer's clear value: the far plane's window depth (1, or 0 reversed).
float clearDepth(const DepthConvention& convention);
// The depth test that keeps the nearer fragment: Less, or Greater reversed.
DepthFunc nearerPasses(const DepthConvention& convention);
// z_ndc of the near and far planes: -1 / 0 and 1 (standard), 1 and -1 / 0 (reversed).
double nearNdcZ(const DepthConvention& convention);
double farNdcZ(const DepthConvention& convention);

// The right-handed projections of glm::perspective / glm::ortho (eye looks
// down -z), with the depth row for the convention. The default convention
// returns glm's own float matrix bit for bit; the others take glm's x, y and
// w rows and compute the depth row in double, rounded once to float.
glm::mat4 perspectiveProjection(float fovyRadians, float aspect, float zNear, float zFar,
                                const DepthConvention& convention);
glm::mat4 orthographicProjection(float left, float right, float bottom, float top, float zNear, float zFar,
                                 const DepthConvention& convention);

}  // namespace tessera::raster
