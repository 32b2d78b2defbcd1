// geometry_export.h — the exact vertex and index data Tessera draws for an
// object, in the layout its emitted shaders read, as the little-endian
// binary file `tessera glsl` writes beside them (object<i>.bin) and the
// buffer views uniforms.json describes it with (glTF's bufferView/accessor
// vocabulary): a host uploads the bytes and draws, with no geometry code.
// Inputs: a scene object and its GlslProgram (emitter.h) -> VertexData, its
// bytes, and where each array lies in them.
// Does not: write files (glsl_command.cpp) or emit JSON (emitter.cpp's
// uniformsJson prints GeometryLayout).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "glsl/emitter.h"
#include "scenes/scene.h"

namespace tessera::glsl {

struct VertexData {
  std::vector<float> vertices;         // interleaved, layout.floatsPerVertex per vertex
  std::vector<std::uint32_t> indices;  // empty when !layout.indexed
};

// The vertex data of `object` in `program.layout`: positions and the
// normals Tessera lights with (shading::litVertices: the mesh's, or its
// angle-weighted smooth normals), drawn with the mesh's indices; or for the
// flat paths the mesh expanded to 3 vertices per triangle in Tessera's
// triangle order (vertex 3t + k = corner k of triangle t, so gl_PrimitiveID
// is the triangle's index), with shading::faceNormal per face (and its
// centroid for flat_constant) computed as Tessera's application side does.
VertexData buildVertexData(const scenes::SceneObject& object, const GlslProgram& program);

// Where the arrays lie in the object's binary file: the vertex array at
// byte 0, then (indexed layouts) the uint32 index array right after it.
struct GeometryLayout {
  std::string uri;                 // the file name, relative to the export folder: "object<i>.bin"
  std::size_t vertexCount = 0;     // vertices in the vertex array
  std::size_t vertexStride = 0;    // bytes per vertex (layout.floatsPerVertex * 4)
  std::size_t indexCount = 0;      // 0 for the flat paths (drawn as arrays)
  std::size_t vertexBytes() const { return vertexCount * vertexStride; }
  std::size_t indexBytes() const { return indexCount * 4; }
  std::size_t totalBytes() const { return vertexBytes() + indexBytes(); }
};
GeometryLayout geometryLayout(const scenes::SceneObject& object, const GlslProgram& program);

// The file's bytes: every float and index little-endian, whatever the host.
std::string geometryBytes(const VertexData& data);

}  // namespace tessera::glsl
