// shapes.h — procedural meshes with analytic normals: the lecture's
// parametric sphere, a cube, a subdivided plane and a torus.
// Parameters -> shading::Mesh in the model frame, counter-clockwise front
// faces seen from outside, one unit normal per vertex.
// Does not: read scene files (parse_objects.cpp checks each parameter against
// the limits below and names the field), transform or texture.
#pragma once

#include <cstdint>

#include "shading/draw_inputs.h"

namespace tessera::scenes {

// Limits on tessellation counts. They keep a typo such as "stacks": 1e6 an
// error instead of an out-of-memory: 4096 x 4096 grid points is 16.8 M
// vertices, about 0.8 GB with normals and indices, so the product is capped too.
inline constexpr int kMaxShapeSegments = 4096;
// 2^23: a sphere of 10M triangles (2237 x 2237 stacks x slices, 5.0 M
// vertices; docs/numerics.md, "Big cases") fits, at ~1.5 GB for one frame.
inline constexpr std::int64_t kMaxShapeVertices = std::int64_t(1) << 23;  // ~8.4 M vertices, ~400 MB of mesh

struct SphereParams {
  int stacks = 32;   // bands along u (latitude), 2..kMaxShapeSegments
  int slices = 64;   // segments along v (longitude), 3..kMaxShapeSegments
  float radius = 1.0f;  // > 0
};

struct CubeParams {
  float size = 1.0f;  // edge length (glutSolidCube's size), > 0; centred at the origin
};

struct PlaneParams {
  float size = 1.0f;     // edge length of the square in the x-y plane, > 0; centred at the origin
  int subdivisions = 1;  // cells along each edge, 1..kMaxShapeSegments
};

struct TorusParams {
  float majorRadius = 1.0f;   // centre of the tube to the z axis, > minorRadius
  float minorRadius = 0.25f;  // radius of the tube, > 0
  int majorSegments = 64;     // around the z axis, 3..kMaxShapeSegments
  int minorSegments = 32;     // around the tube, 3..kMaxShapeSegments
};

// The vertex and triangle counts each make* below will produce, from the
// parameters alone (as each one's comment states), so that the memory a shape
// needs can be checked before it is built. Parameters are not validated.
struct ShapeCounts {
  std::uint64_t vertices = 0;
  std::uint64_t triangles = 0;
};
ShapeCounts shapeCounts(const SphereParams& params);
ShapeCounts shapeCounts(const CubeParams& params);
ShapeCounts shapeCounts(const PlaneParams& params);
ShapeCounts shapeCounts(const TorusParams& params);

// Each throws std::invalid_argument when a parameter is outside its limits
// (including the vertex-count cap).
//
// Sphere: the lecture's parametric form p(u, v) = r (cos u sin v, cos u cos v,
// sin u), poles on the z axis. One vertex per pole, rings shared across the
// v = +-pi seam, so the mesh is closed: 2 + (stacks - 1) * slices vertices,
// 2 * slices * (stacks - 1) triangles.
shading::Mesh makeSphere(const SphereParams& params);
// 24 vertices (4 per face, so each face has its own normal), 12 triangles.
shading::Mesh makeCube(const CubeParams& params);
// Faces +z; (subdivisions + 1)^2 vertices, 2 * subdivisions^2 triangles. Open.
shading::Mesh makePlane(const PlaneParams& params);
// Axis z: p(s, t) = ((R + r cos t) cos s, (R + r cos t) sin s, r sin t).
// Closed: majorSegments * minorSegments vertices, twice as many triangles.
shading::Mesh makeTorus(const TorusParams& params);

}  // namespace tessera::scenes
