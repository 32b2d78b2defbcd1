// shapes_test.cpp — procedural meshes: analytic normals against the closed
// formulas (evaluated here in double), closedness (every edge shared by
// exactly two triangles, with opposite directions), outward winding (signed
// volume against the analytic volume), vertex and triangle counts.
#include "scenes/shapes.h"

#include <cmath>
#include <map>
#include <numbers>
#include <stdexcept>
#include <tuple>
#include <utility>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

namespace tessera::scenes {
namespace {

using glm::dvec3;

// Welds vertices by exact position (the cube repeats corners with different
// normals), so topology checks see the surface, not the vertex split.
std::vector<std::uint32_t> weldByPosition(const shading::Mesh& mesh) {
  std::map<std::tuple<float, float, float>, std::uint32_t> ids;
  std::vector<std::uint32_t> weld(mesh.positions.size());
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const auto& p = mesh.positions[i];
    weld[i] = ids.emplace(std::tuple{p.x, p.y, p.z}, std::uint32_t(ids.size())).first->second;
  }
  return weld;
}

// Every directed edge appears exactly once and its reverse exactly once:
// closed (each edge in two triangles) and consistently oriented.
void expectClosedAndConsistent(const shading::Mesh& mesh) {
  const auto weld = weldByPosition(mesh);
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t a = weld[mesh.indices[t + k]], b = weld[mesh.indices[t + (k + 1) % 3]];
      ASSERT_NE(a, b) << "degenerate triangle " << t / 3;
      ++directed[{a, b}];
    }
  }
  for (const auto& [edge, count] : directed) {
    ASSERT_EQ(count, 1) << "directed edge " << edge.first << "->" << edge.second << " used " << count << " times";
    ASSERT_EQ(directed.count({edge.second, edge.first}), 1u)
        << "edge " << edge.first << "-" << edge.second << " has no opposite (open or inconsistently wound)";
  }
}

// Divergence theorem: sum over triangles of p0 . (p1 x p2) / 6; positive
// exactly when counter-clockwise triangles face outward.
double signedVolume(const shading::Mesh& mesh) {
  double v = 0;
  for (std::size_t t = 0; t < mesh.indices.size(); t += 3) {
    const dvec3 a(mesh.positions[mesh.indices[t]]), b(mesh.positions[mesh.indices[t + 1]]),
        c(mesh.positions[mesh.indices[t + 2]]);
    v += glm::dot(a, glm::cross(b, c)) / 6.0;
  }
  return v;
}

void expectUnitNormals(const shading::Mesh& mesh) {
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  for (const auto& n : mesh.normals) {
    // float normal of a double unit vector: rounding ~1e-7 per component.
    ASSERT_NEAR(glm::length(dvec3(n)), 1.0, 1e-6);
  }
}

void expectValidIndices(const shading::Mesh& mesh) {
  ASSERT_EQ(mesh.indices.size() % 3, 0u);
  for (auto i : mesh.indices) ASSERT_LT(i, mesh.positions.size());
}

TEST(Sphere, CountsAndClosed) {
  for (auto [stacks, slices] : {std::pair{2, 3}, std::pair{3, 4}, std::pair{16, 32}, std::pair{64, 128}}) {
    const shading::Mesh m = makeSphere({.stacks = stacks, .slices = slices, .radius = 1.0f});
    EXPECT_EQ(m.positions.size(), std::size_t(2 + (stacks - 1) * slices));
    EXPECT_EQ(m.indices.size() / 3, std::size_t(2 * slices * (stacks - 1)));
    expectValidIndices(m);
    expectClosedAndConsistent(m);
  }
}

TEST(Sphere, NormalsAreTheAnalyticUnitPosition) {
  const float radius = 2.5f;
  const int stacks = 12, slices = 20;
  const shading::Mesh m = makeSphere({.stacks = stacks, .slices = slices, .radius = radius});
  expectUnitNormals(m);
  // The lecture's p(u, v) = (cos u sin v, cos u cos v, sin u), at the
  // documented parameter grid; normal = normalized dp/du x dp/dv, taken here
  // by finite differences of p in double (independent of the code's closed form).
  auto p = [](double u, double v) { return dvec3(std::cos(u) * std::sin(v), std::cos(u) * std::cos(v), std::sin(u)); };
  for (int i = 1; i < stacks; ++i) {
    for (int j = 0; j < slices; ++j) {
      const double u = -std::numbers::pi / 2 + std::numbers::pi * i / stacks;
      const double v = -std::numbers::pi + 2 * std::numbers::pi * j / slices;
      const std::size_t index = 1 + std::size_t(i - 1) * slices + j;
      const double h = 1e-6;  // central differences: error ~h^2, far below float rounding
      const dvec3 du = (p(u + h, v) - p(u - h, v)) / (2 * h);
      const dvec3 dv = (p(u, v + h) - p(u, v - h)) / (2 * h);
      const dvec3 expectedNormal = glm::normalize(glm::cross(du, dv));
      for (int c = 0; c < 3; ++c) {
        EXPECT_NEAR(m.positions[index][c], radius * p(u, v)[c], 1e-6 * radius);
        EXPECT_NEAR(m.normals[index][c], expectedNormal[c], 1e-6);  // float rounding of a unit vector
      }
    }
  }
  // Poles.
  EXPECT_EQ(m.positions.front(), glm::vec3(0, 0, -radius));
  EXPECT_EQ(m.normals.front(), glm::vec3(0, 0, -1));
  EXPECT_EQ(m.positions.back(), glm::vec3(0, 0, radius));
  EXPECT_EQ(m.normals.back(), glm::vec3(0, 0, 1));
}

TEST(Sphere, OutwardWindingAndFaceNormalsAgreeWithVertexNormals) {
  const float radius = 1.5f;
  const int stacks = 32, slices = 64;
  const shading::Mesh m = makeSphere({.stacks = stacks, .slices = slices, .radius = radius});
  // Inscribed polyhedron: volume below 4/3 pi r^3 but close (within 2% at 32 x 64).
  const double exact = 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const double v = signedVolume(m);
  EXPECT_GT(v, 0.98 * exact);
  EXPECT_LT(v, exact);
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const dvec3 a(m.positions[m.indices[t]]), b(m.positions[m.indices[t + 1]]), c(m.positions[m.indices[t + 2]]);
    const dvec3 face = glm::normalize(glm::cross(b - a, c - a));
    const dvec3 vertexNormals = dvec3(m.normals[m.indices[t]]) + dvec3(m.normals[m.indices[t + 1]]) +
                                dvec3(m.normals[m.indices[t + 2]]);
    ASSERT_GT(glm::dot(face, glm::normalize(vertexNormals)), 0.99) << "triangle " << t / 3;
  }
}

TEST(Cube, TwentyFourVerticesFlatFacesClosedOutward) {
  const float size = 3.0f;
  const shading::Mesh m = makeCube({.size = size});
  EXPECT_EQ(m.positions.size(), 24u);
  EXPECT_EQ(m.indices.size(), 36u);
  expectValidIndices(m);
  expectUnitNormals(m);
  expectClosedAndConsistent(m);
  EXPECT_NEAR(signedVolume(m), double(size) * size * size, 1e-4);
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const dvec3 a(m.positions[m.indices[t]]), b(m.positions[m.indices[t + 1]]), c(m.positions[m.indices[t + 2]]);
    const dvec3 face = glm::normalize(glm::cross(b - a, c - a));
    for (int k = 0; k < 3; ++k) {
      const dvec3 n(m.normals[m.indices[t + k]]);
      EXPECT_EQ(n, face) << "triangle " << t / 3;  // axis-aligned: exact
      // The face lies in the plane n . p = size / 2.
      EXPECT_EQ(glm::dot(n, dvec3(m.positions[m.indices[t + k]])), size / 2.0);
    }
  }
}

TEST(Plane, FacesPlusZWithSubdivisions) {
  const shading::Mesh m = makePlane({.size = 4.0f, .subdivisions = 3});
  EXPECT_EQ(m.positions.size(), 16u);
  EXPECT_EQ(m.indices.size() / 3, 18u);
  expectValidIndices(m);
  expectUnitNormals(m);
  double area = 0;
  for (std::size_t t = 0; t < m.indices.size(); t += 3) {
    const dvec3 a(m.positions[m.indices[t]]), b(m.positions[m.indices[t + 1]]), c(m.positions[m.indices[t + 2]]);
    const dvec3 cross = glm::cross(b - a, c - a);
    EXPECT_GT(cross.z, 0.0) << "triangle " << t / 3 << " not counter-clockwise seen from +z";
    area += cross.z / 2;
  }
  EXPECT_NEAR(area, 16.0, 1e-5);
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    EXPECT_EQ(m.normals[i], glm::vec3(0, 0, 1));
    EXPECT_EQ(m.positions[i].z, 0.0f);
    EXPECT_LE(std::abs(m.positions[i].x), 2.0f);
    EXPECT_LE(std::abs(m.positions[i].y), 2.0f);
  }
}

TEST(Torus, AnalyticNormalsClosedOutward) {
  const TorusParams params{.majorRadius = 2.0f, .minorRadius = 0.5f, .majorSegments = 48, .minorSegments = 24};
  const shading::Mesh m = makeTorus(params);
  EXPECT_EQ(m.positions.size(), std::size_t(48 * 24));
  EXPECT_EQ(m.indices.size() / 3, std::size_t(2 * 48 * 24));
  expectValidIndices(m);
  expectUnitNormals(m);
  expectClosedAndConsistent(m);
  // Volume 2 pi^2 R r^2; the polyhedron is inscribed in the tube, within 2% at this tessellation.
  const double exact = 2 * std::numbers::pi * std::numbers::pi * 2.0 * 0.25;
  EXPECT_GT(signedVolume(m), 0.97 * exact);
  EXPECT_LT(signedVolume(m), 1.01 * exact);
  // Analytic normal: from the tube's centre circle to the point, normalized.
  for (std::size_t i = 0; i < m.positions.size(); i += 7) {
    const dvec3 p(m.positions[i]);
    const dvec3 centre = 2.0 * glm::normalize(dvec3(p.x, p.y, 0.0));
    const dvec3 expected = glm::normalize(p - centre);
    EXPECT_NEAR(glm::length(p - centre), 0.5, 1e-6);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(m.normals[i][c], expected[c], 1e-5);  // float positions, ~1e-7 relative
  }
}

TEST(Shapes, RejectParametersOutsideTheirLimits) {
  EXPECT_THROW(makeSphere({.stacks = 1}), std::invalid_argument);
  EXPECT_THROW(makeSphere({.slices = 2}), std::invalid_argument);
  EXPECT_THROW(makeSphere({.stacks = kMaxShapeSegments + 1}), std::invalid_argument);
  EXPECT_THROW(makeSphere({.stacks = 4096, .slices = 4096}), std::invalid_argument);  // vertex cap
  EXPECT_THROW(makeSphere({.radius = 0.0f}), std::invalid_argument);
  EXPECT_THROW(makeSphere({.radius = std::nanf("")}), std::invalid_argument);
  EXPECT_THROW(makeCube({.size = -1.0f}), std::invalid_argument);
  EXPECT_THROW(makePlane({.subdivisions = 0}), std::invalid_argument);
  EXPECT_THROW(makeTorus({.majorRadius = 1.0f, .minorRadius = 1.0f}), std::invalid_argument);
  EXPECT_THROW(makeTorus({.majorSegments = 2}), std::invalid_argument);
}

}  // namespace
}  // namespace tessera::scenes
