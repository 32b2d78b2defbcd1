// normals.cpp — face normals, angle-weighted smooth normals, normal matrix.
#include "shading/normals.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <glm/geometric.hpp>

#include "raster/index_validation.h"

namespace tessera::shading {

glm::vec3 faceNormal(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2) {
  const glm::vec3 n = glm::cross(p1 - p0, p2 - p0);
  const float lengthSquared = glm::dot(n, n);
  // Exactly zero for a degenerate triangle; any positive value (denormals
  // included) has a finite 1/sqrt, so no epsilon is needed to avoid NaN.
  if (!(lengthSquared > 0.0f)) return glm::vec3(0.0f);
  return n / std::sqrt(lengthSquared);
}

std::vector<glm::vec3> smoothNormals(std::span<const glm::vec3> positions, std::span<const std::uint32_t> indices) {
  raster::validateTriangleIndices(indices, positions.size());
  std::vector<glm::vec3> sums(positions.size(), glm::vec3(0.0f));
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    const std::uint32_t corner[3] = {indices[t], indices[t + 1], indices[t + 2]};
    const glm::vec3 n = faceNormal(positions[corner[0]], positions[corner[1]], positions[corner[2]]);
    if (n == glm::vec3(0.0f)) continue;
    for (int k = 0; k < 3; ++k) {
      const glm::vec3& p = positions[corner[k]];
      const glm::vec3 e1 = positions[corner[(k + 1) % 3]] - p;
      const glm::vec3 e2 = positions[corner[(k + 2) % 3]] - p;
      // Interior angle by atan2(|e1 x e2|, e1.e2): accurate for small and
      // near-180-degree angles where acos of a normalized dot is not, and
      // defined (0) when an edge has zero length.
      const float angle = std::atan2(glm::length(glm::cross(e1, e2)), glm::dot(e1, e2));
      sums[corner[k]] += angle * n;
    }
  }
  for (glm::vec3& s : sums) {
    const float lengthSquared = glm::dot(s, s);
    s = lengthSquared > 0.0f ? s / std::sqrt(lengthSquared) : glm::vec3(0.0f);
  }
  return sums;
}

glm::mat3 normalMatrix(const glm::mat4& eyeFromModel) {
  const glm::mat3 m(eyeFromModel);
  // Columns of inverse(m)^T are (b x c, c x a, a x b) / det for columns a, b, c of m.
  const glm::mat3 cofactor(glm::cross(m[1], m[2]), glm::cross(m[2], m[0]), glm::cross(m[0], m[1]));
  const float det = glm::dot(m[0], cofactor[0]);
  return det < 0.0f ? -cofactor : cofactor;
}

DrawTransforms drawTransformsFor(const glm::mat4& worldFromModel, const Camera& camera) {
  DrawTransforms transforms;
  transforms.eyeFromModel = camera.eyeFromWorld * worldFromModel;
  transforms.clipFromModel = camera.clipFromEye * transforms.eyeFromModel;
  transforms.normalMatrix = normalMatrix(transforms.eyeFromModel);
  return transforms;
}

void checkNormalCount(const Mesh& mesh) {
  if (!mesh.normals.empty() && mesh.normals.size() != mesh.positions.size()) {
    throw std::invalid_argument("mesh has " + std::to_string(mesh.normals.size()) + " normals for " +
                                std::to_string(mesh.positions.size()) + " positions");
  }
}

std::vector<glm::vec3> vertexNormals(const Mesh& mesh) {
  checkNormalCount(mesh);
  return mesh.normals.empty() ? smoothNormals(mesh.positions, mesh.indices) : mesh.normals;
}

std::vector<LitVertex> litVertices(const Mesh& mesh) {
  const std::vector<glm::vec3> normals = vertexNormals(mesh);
  std::vector<LitVertex> vertices(mesh.positions.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) vertices[i] = {mesh.positions[i], normals[i]};
  return vertices;
}

}  // namespace tessera::shading
