// shapes.cpp — procedural meshes; see shapes.h.
#include "scenes/shapes.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <glm/vec3.hpp>

namespace tessera::scenes {
namespace {

void requireCount(const char* what, int value, int lo) {
  if (value < lo || value > kMaxShapeSegments) {
    throw std::invalid_argument(std::string(what) + " = " + std::to_string(value) + " is outside " +
                                std::to_string(lo) + ".." + std::to_string(kMaxShapeSegments));
  }
}

void requirePositive(const char* what, float value) {
  if (!(std::isfinite(value) && value > 0.0f)) {
    throw std::invalid_argument(std::string(what) + " must be a finite number > 0");
  }
}

void requireVertexCount(std::int64_t vertices) {
  if (vertices > kMaxShapeVertices) {
    throw std::invalid_argument("the shape would have " + std::to_string(vertices) + " vertices, more than " +
                                std::to_string(kMaxShapeVertices));
  }
}

void addTriangle(shading::Mesh& mesh, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  mesh.indices.insert(mesh.indices.end(), {a, b, c});
}

}  // namespace

ShapeCounts shapeCounts(const SphereParams& p) {
  const std::uint64_t stacks = std::uint64_t(std::max(p.stacks, 2)), slices = std::uint64_t(std::max(p.slices, 3));
  return {2 + (stacks - 1) * slices, 2 * slices * (stacks - 1)};
}
ShapeCounts shapeCounts(const CubeParams&) { return {24, 12}; }
ShapeCounts shapeCounts(const PlaneParams& p) {
  const std::uint64_t n = std::uint64_t(std::max(p.subdivisions, 1));
  return {(n + 1) * (n + 1), 2 * n * n};
}
ShapeCounts shapeCounts(const TorusParams& p) {
  const std::uint64_t cells = std::uint64_t(std::max(p.majorSegments, 3)) * std::uint64_t(std::max(p.minorSegments, 3));
  return {cells, 2 * cells};
}

shading::Mesh makeSphere(const SphereParams& params) {
  requireCount("stacks", params.stacks, 2);
  requireCount("slices", params.slices, 3);
  requirePositive("radius", params.radius);
  const int stacks = params.stacks;
  const int slices = params.slices;
  requireVertexCount(2 + std::int64_t(stacks - 1) * slices);

  // Lecture, "parametric form": x = cos u sin v, y = cos u cos v, z = sin u,
  // -pi/2 < u < pi/2, -pi < v < pi. Stack i sits at u_i = -pi/2 + pi i / stacks
  // (i = 0 and i = stacks are the poles, the closure of the open interval),
  // slice j at v_j = -pi + 2 pi j / slices.
  //
  // DEVIATION (lecture, "At point p(u,v) the normal vector"): the lecture's
  // first line of dp/du x dp/dv is right, but its factored form writes the
  // third component as sin u sin^2 v + cos^2 v; it is sin u (sin^2 v + cos^2 v)
  // = sin u, so dp/du x dp/dv = cos u (cos u sin v, cos u cos v, sin u)
  // = cos u * p. Since cos u > 0 on the open interval, that order (u, then v)
  // points OUTWARD, and the normal is the unit position itself, computed here
  // directly (no cross product, so no loss at the poles where cos u -> 0).
  // A triangle p(u,v) -> p(u+du,v) -> p(u,v+dv) has face normal
  // ~ du dv (dp/du x dp/dv), i.e. outward: that vertex order is counter-clockwise
  // seen from outside (the lecture's right-hand rule), and is used below.
  shading::Mesh mesh;
  const std::size_t vertexCount = 2 + std::size_t(stacks - 1) * std::size_t(slices);
  mesh.positions.reserve(vertexCount);
  mesh.normals.reserve(vertexCount);
  const double r = params.radius;
  auto addVertex = [&](double u, double v) {
    const glm::dvec3 n(std::cos(u) * std::sin(v), std::cos(u) * std::cos(v), std::sin(u));
    mesh.positions.push_back(glm::vec3(r * n));
    mesh.normals.push_back(glm::vec3(n));
  };
  // Poles exactly on the axis: cos(+-pi/2) is ~6e-17 in double, not 0.
  mesh.positions.push_back({0.0f, 0.0f, -params.radius});
  mesh.normals.push_back({0.0f, 0.0f, -1.0f});
  for (int i = 1; i < stacks; ++i) {
    const double u = -std::numbers::pi / 2 + std::numbers::pi * i / stacks;
    for (int j = 0; j < slices; ++j) addVertex(u, -std::numbers::pi + 2 * std::numbers::pi * j / slices);
  }
  mesh.positions.push_back({0.0f, 0.0f, params.radius});
  mesh.normals.push_back({0.0f, 0.0f, 1.0f});

  const auto southPole = std::uint32_t(0);
  const auto northPole = std::uint32_t(vertexCount - 1);
  // Ring i = 1..stacks-1; slice j wraps, so the seam at v = +-pi shares vertices.
  auto ring = [&](int i, int j) { return std::uint32_t(1 + std::size_t(i - 1) * slices + (j % slices)); };
  mesh.indices.reserve(std::size_t(6) * slices * (stacks - 1));
  for (int j = 0; j < slices; ++j) {
    // Quad (i,j) (i+1,j) (i,j+1) (i+1,j+1) with i = 0 collapses to one triangle at the south pole.
    addTriangle(mesh, ring(1, j), ring(1, j + 1), southPole);
  }
  for (int i = 1; i + 1 < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const std::uint32_t a = ring(i, j), b = ring(i + 1, j), c = ring(i, j + 1), d = ring(i + 1, j + 1);
      addTriangle(mesh, a, b, c);
      addTriangle(mesh, b, d, c);
    }
  }
  for (int j = 0; j < slices; ++j) addTriangle(mesh, ring(stacks - 1, j), northPole, ring(stacks - 1, j + 1));
  return mesh;
}

shading::Mesh makeCube(const CubeParams& params) {
  requirePositive("size", params.size);
  const float h = 0.5f * params.size;
  // Each face: outward normal n and tangents s, t with s x t = n, so the
  // corners n + a s + b t for (a, b) = (-1,-1), (1,-1), (1,1), (-1,1) run
  // counter-clockwise seen from outside.
  struct Face {
    glm::vec3 n, s, t;
  };
  constexpr Face kFaces[6] = {
      {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}},  {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
      {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}},  {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
      {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}},
  };
  constexpr float kCorners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  shading::Mesh mesh;
  for (const Face& face : kFaces) {
    const auto base = std::uint32_t(mesh.positions.size());
    for (const auto& c : kCorners) {
      mesh.positions.push_back(h * (face.n + c[0] * face.s + c[1] * face.t));
      mesh.normals.push_back(face.n);
    }
    addTriangle(mesh, base, base + 1, base + 2);
    addTriangle(mesh, base, base + 2, base + 3);
  }
  return mesh;
}

shading::Mesh makePlane(const PlaneParams& params) {
  requirePositive("size", params.size);
  requireCount("subdivisions", params.subdivisions, 1);
  const int n = params.subdivisions;
  requireVertexCount(std::int64_t(n + 1) * (n + 1));
  shading::Mesh mesh;
  const auto columns = std::uint32_t(n + 1);
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      // i = n lands exactly on +size/2 (no accumulated steps).
      mesh.positions.push_back({params.size * (float(i) / float(n) - 0.5f), params.size * (float(j) / float(n) - 0.5f), 0.0f});
      mesh.normals.push_back({0.0f, 0.0f, 1.0f});
    }
  }
  for (std::uint32_t j = 0; j < std::uint32_t(n); ++j) {
    for (std::uint32_t i = 0; i < std::uint32_t(n); ++i) {
      const std::uint32_t a = j * columns + i, b = a + 1, c = a + 1 + columns, d = a + columns;
      addTriangle(mesh, a, b, c);  // counter-clockwise seen from +z
      addTriangle(mesh, a, c, d);
    }
  }
  return mesh;
}

shading::Mesh makeTorus(const TorusParams& params) {
  requirePositive("minor_radius", params.minorRadius);
  requirePositive("major_radius", params.majorRadius);
  if (!(params.minorRadius < params.majorRadius)) {
    // A horn or spindle torus passes through the axis: self-intersecting, and
    // the "outward" tube normal points inside the solid there.
    throw std::invalid_argument("minor_radius must be smaller than major_radius");
  }
  requireCount("major_segments", params.majorSegments, 3);
  requireCount("minor_segments", params.minorSegments, 3);
  const int m = params.majorSegments;
  const int k = params.minorSegments;
  requireVertexCount(std::int64_t(m) * k);

  // p(s, t) = ((R + r cos t) cos s, (R + r cos t) sin s, r sin t);
  // dp/ds x dp/dt = r (R + r cos t) (cos t cos s, cos t sin s, sin t): the unit
  // tube normal, outward, so p(s,t) -> p(s+ds,t) -> p(s,t+dt) is
  // counter-clockwise seen from outside (as for the sphere).
  shading::Mesh mesh;
  const double bigR = params.majorRadius, smallR = params.minorRadius;
  for (int i = 0; i < m; ++i) {
    const double s = 2 * std::numbers::pi * i / m;
    for (int j = 0; j < k; ++j) {
      const double t = 2 * std::numbers::pi * j / k;
      const glm::dvec3 n(std::cos(t) * std::cos(s), std::cos(t) * std::sin(s), std::sin(t));
      const glm::dvec3 centre(bigR * std::cos(s), bigR * std::sin(s), 0.0);
      mesh.positions.push_back(glm::vec3(centre + smallR * n));
      mesh.normals.push_back(glm::vec3(n));
    }
  }
  auto index = [&](int i, int j) { return std::uint32_t((i % m) * k + (j % k)); };
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < k; ++j) {
      const std::uint32_t a = index(i, j), b = index(i + 1, j), c = index(i, j + 1), d = index(i + 1, j + 1);
      addTriangle(mesh, a, b, c);
      addTriangle(mesh, b, d, c);
    }
  }
  return mesh;
}

}  // namespace tessera::scenes
