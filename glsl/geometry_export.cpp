// geometry_export.cpp — the vertex data of an object as Tessera draws it,
// and its little-endian bytes (geometry_export.h).
#include "glsl/geometry_export.h"

#include <bit>
#include <cstring>

#include <glm/vec3.hpp>

#include "shading/draw_transforms.h"
#include "shading/normals.h"

namespace tessera::glsl {

VertexData buildVertexData(const scenes::SceneObject& object, const GlslProgram& program) {
  const shading::Mesh& mesh = object.mesh;
  VertexData data;
  if (program.layout.indexed) {
    // The vertex array the Gouraud and Phong draws take (shading::litVertices).
    const std::vector<shading::LitVertex> vertices = shading::litVertices(mesh);
    data.vertices.reserve(vertices.size() * 6);
    for (const shading::LitVertex& v : vertices) {
      data.vertices.insert(data.vertices.end(), {v.position.x, v.position.y, v.position.z, v.normal.x, v.normal.y, v.normal.z});
    }
    data.indices = mesh.indices;
    return data;
  }
  // As shading/flat_shader.h buildFlatVertices and flat_constant_shader.h
  // buildFaceColors: the face normal and centroid in the model frame.
  const bool centroid = program.path == shading::ShadingPath::FlatConstant;
  data.vertices.reserve(mesh.indices.size() * std::size_t(program.layout.floatsPerVertex));
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const glm::vec3& p0 = mesh.positions.at(mesh.indices[t]);
    const glm::vec3& p1 = mesh.positions.at(mesh.indices[t + 1]);
    const glm::vec3& p2 = mesh.positions.at(mesh.indices[t + 2]);
    const glm::vec3 n = shading::faceNormal(p0, p1, p2);
    const glm::vec3 c = (p0 + p1 + p2) / 3.0f;
    for (const glm::vec3* p : {&p0, &p1, &p2}) {
      data.vertices.insert(data.vertices.end(), {p->x, p->y, p->z, n.x, n.y, n.z});
      if (centroid) data.vertices.insert(data.vertices.end(), {c.x, c.y, c.z});
    }
  }
  return data;
}

GeometryLayout geometryLayout(const scenes::SceneObject& object, const GlslProgram& program) {
  const shading::Mesh& mesh = object.mesh;
  GeometryLayout layout;
  layout.uri = programStem(program) + ".bin";
  layout.vertexStride = std::size_t(program.layout.floatsPerVertex) * 4;
  layout.vertexCount = program.layout.indexed ? mesh.positions.size() : mesh.indices.size();
  layout.indexCount = program.layout.indexed ? mesh.indices.size() : 0;
  return layout;
}

namespace {

void appendLittleEndian(std::string& bytes, std::uint32_t word) {
  const char b[4] = {char(word & 0xff), char((word >> 8) & 0xff), char((word >> 16) & 0xff), char(word >> 24)};
  bytes.append(b, 4);
}

}  // namespace

std::string geometryBytes(const VertexData& data) {
  std::string bytes;
  bytes.reserve(4 * (data.vertices.size() + data.indices.size()));
  for (float v : data.vertices) appendLittleEndian(bytes, std::bit_cast<std::uint32_t>(v));
  for (std::uint32_t i : data.indices) appendLittleEndian(bytes, i);
  return bytes;
}

}  // namespace tessera::glsl
