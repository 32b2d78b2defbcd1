// mesh_loader.cpp — assimp -> shading::Mesh; see mesh_loader.h.
#include "scenes/mesh_loader.h"

#include <cmath>
#include <cstdint>
#include <algorithm>
#include <exception>
#include <fstream>
#include <limits>
#include <new>
#include <sstream>
#include <utility>
#include <vector>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>

#include "scenes/child_import.h"
#include "scenes/import_estimate.h"
#include "scenes/input_file.h"
#include "scenes/memory_budget.h"
#include "scenes/scene.h"
#include "shading/vec_finite.h"

namespace tessera::scenes {
namespace {

glm::dmat4 toGlm(const aiMatrix4x4& m) {
  // assimp stores rows (a1 a2 a3 a4 is the first row); glm indexes [column][row].
  const ai_real rows[4][4] = {{m.a1, m.a2, m.a3, m.a4}, {m.b1, m.b2, m.b3, m.b4},
                              {m.c1, m.c2, m.c3, m.c4}, {m.d1, m.d2, m.d3, m.d4}};
  glm::dmat4 out(1.0);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) out[c][r] = double(rows[r][c]);
  }
  return out;
}

// assimp 5.2.5's OFF reader reserves the header's vertex and face counts
// before reading any (its test file invalid/OutOfMemory.off asks for 3.5e9
// vertices; with Linux overcommit the reserve succeeds and the import runs
// for minutes). Every OFF vertex or face takes at least 2 bytes of the file
// (a digit and a separator), so larger counts are a lie: reject them first.
// Returns an error message, empty when the header is plausible or not OFF.
std::string checkOffHeader(std::istream& in, std::uintmax_t fileSize) {
  std::string keyword;
  if (!(in >> keyword)) return {};
  // [ST][C][N][4][n]OFF, as the OFF format's optional prefixes.
  if (keyword.size() < 3 || keyword.size() > 8 || keyword.compare(keyword.size() - 3, 3, "OFF") != 0) return {};
  double vertices = 0, faces = 0;
  if (!(in >> vertices >> faces)) return {};  // assimp reports a malformed header itself
  const double limit = double(fileSize) / 2.0;
  if (vertices > limit || faces > limit) {
    return "OFF header claims " + std::to_string(std::uint64_t(std::max(vertices, 0.0))) + " vertices and " +
           std::to_string(std::uint64_t(std::max(faces, 0.0))) + " faces, more than a " + std::to_string(fileSize) +
           "-byte file can hold";
  }
  return {};
}

// Triangulate: assimp's rule (5.2): a quad is split along the diagonal from
// its reflex corner (corner 0 when convex) into (r, r+1, r+2), (r, r+2, r+3),
// a larger polygon by ear clipping; each polygon's triangles are consecutive,
// in the file's face order (glsl/README.md, "Triangulation").
// JoinIdenticalVertices: only re-indexes vertices, faces keep their order
// (OBJ stores positions and normals separately; assimp first unrolls them).
// ValidateDataStructure: assimp's own checks, so that a broken file fails
// the import instead of handing us dangling indices.
constexpr unsigned kFlags = aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_ValidateDataStructure;

// What every import does with assimp's result: merge the meshes (see
// mesh_loader.h). `fail` throws the InputError naming the file and field.
template <class Fail>
shading::Mesh meshFromScene(const aiScene* scene, const Assimp::Importer& importer, Fail&& fail) {
  if (scene == nullptr) fail(std::string("cannot import: ") + importer.GetErrorString());
  if ((scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE) != 0 || scene->mRootNode == nullptr) {
    fail("the file holds no complete mesh scene");
  }

  // Depth-first walk in node order with an explicit stack (a broken file's
  // deep node chain must not overflow the call stack).
  struct Pending {
    const aiNode* node;
    glm::dmat4 rootFromNode;
  };
  std::vector<Pending> stack{{scene->mRootNode, toGlm(scene->mRootNode->mTransformation)}};
  shading::Mesh out;
  bool allHaveNormals = true;
  std::vector<glm::vec3> normals;
  constexpr std::uint64_t kMaxVertices = std::numeric_limits<std::uint32_t>::max();
  std::size_t nodesVisited = 0;
  while (!stack.empty()) {
    const Pending item = stack.back();
    stack.pop_back();
    // Guards against a cyclic node graph in a broken file.
    if (++nodesVisited > 10'000'000) fail("node hierarchy too large or cyclic");
    const glm::dmat4& rootFromNode = item.rootFromNode;
    const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(glm::dmat3(rootFromNode)));
    const bool mirrored = glm::determinant(glm::dmat3(rootFromNode)) < 0.0;
    for (unsigned k = 0; k < item.node->mNumMeshes; ++k) {
      const unsigned meshIndex = item.node->mMeshes[k];
      if (meshIndex >= scene->mNumMeshes || scene->mMeshes[meshIndex] == nullptr) {
        fail("node '" + std::string(item.node->mName.C_Str()) + "' names mesh " + std::to_string(meshIndex) +
             " of " + std::to_string(scene->mNumMeshes));
      }
      const aiMesh& mesh = *scene->mMeshes[meshIndex];
      const std::uint64_t base = out.positions.size();
      if (base + mesh.mNumVertices > kMaxVertices) fail("more than 2^32 - 1 vertices");
      if (mesh.mVertices == nullptr && mesh.mNumVertices > 0) fail("mesh " + std::to_string(meshIndex) + " has no positions");
      const bool hasNormals = mesh.mNormals != nullptr;
      allHaveNormals = allHaveNormals && hasNormals;
      for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
        const aiVector3D& p = mesh.mVertices[v];
        const glm::dvec3 pRoot = glm::dvec3(rootFromNode * glm::dvec4(p.x, p.y, p.z, 1.0));
        // Checked after the transform: float overflow there counts as well.
        if (!shading::allFinite(pRoot) || !shading::allFinite(glm::dvec3(glm::vec3(pRoot)))) {
          fail("mesh " + std::to_string(meshIndex) + " vertex " + std::to_string(v) + " has a non-finite position");
        }
        out.positions.push_back(glm::vec3(pRoot));
        if (allHaveNormals) {
          const aiVector3D& n = mesh.mNormals[v];
          const glm::dvec3 nRoot = normalMatrix * glm::dvec3(n.x, n.y, n.z);
          const double length = glm::length(nRoot);
          if (!shading::allFinite(nRoot) || !(length > 0.0)) {
            allHaveNormals = false;  // unusable: fall back to computed smooth normals
          } else {
            normals.push_back(glm::vec3(nRoot / length));
          }
        }
      }
      for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
        const aiFace& face = mesh.mFaces[f];
        if (face.mNumIndices != 3) continue;  // a point or a line after triangulation
        std::uint32_t tri[3];
        for (int c = 0; c < 3; ++c) {
          if (face.mIndices[c] >= mesh.mNumVertices) {
            fail("mesh " + std::to_string(meshIndex) + " face " + std::to_string(f) + " has index " +
                 std::to_string(face.mIndices[c]) + " out of range (" + std::to_string(mesh.mNumVertices) +
                 " vertices)");
          }
          tri[c] = std::uint32_t(base + face.mIndices[c]);
        }
        if (mirrored) std::swap(tri[1], tri[2]);
        out.indices.insert(out.indices.end(), {tri[0], tri[1], tri[2]});
      }
    }
    // Children pushed in reverse, so they pop in their listed order.
    for (unsigned c = item.node->mNumChildren; c-- > 0;) {
      const aiNode* child = item.node->mChildren[c];
      if (child != nullptr) stack.push_back({child, rootFromNode * toGlm(child->mTransformation)});
    }
  }
  if (out.indices.empty()) fail("no triangles");
  if (allHaveNormals && normals.size() == out.positions.size()) out.normals = std::move(normals);
  return out;
}


shading::Mesh importMesh(const std::filesystem::path& meshFile, const std::string& sceneFile,
                         const std::string& field, const MeshImportOptions& options) {
  const std::string where = "mesh file '" + meshFile.string() + "': ";
  auto fail = [&](const std::string& message) { throw InputError(sceneFile, field, where + message); };

  // Checked before assimp opens it: a FIFO would block its fopen, a device
  // or a huge (possibly sparse) file would be read for minutes.
  std::uintmax_t fileSize = 0;
  if (std::string problem = inputFileProblem(meshFile, kMaxMeshFileBytes, &fileSize); !problem.empty()) {
    fail(problem);
  }
  {
    std::ifstream in(meshFile, std::ios::binary);
    if (const std::string offError = checkOffHeader(in, fileSize); !offError.empty()) fail(offError);
  }
  // What assimp will allocate, from the file, before it allocates it: the
  // child's address-space cap is not applied in sanitizer builds, and with
  // it an over-large import would only end in an out-of-memory message.
  if (options.memoryBytes != 0) {
    std::ifstream in(meshFile, std::ios::binary);
    const ImportEstimate need = estimateImport(in, fileSize, meshFile.extension().string());
    if (need.bytes > options.memoryBytes) {
      fail("importing it needs about " + formatBytes(need.bytes) + " (" + need.basis +
           "), more than the memory limit of " + formatBytes(options.memoryBytes) +
           " (--max-memory); it was not imported");
    }
  }

  auto import = [&] {
    Assimp::Importer importer;
    const aiScene* scene = nullptr;
    try {
      scene = importer.ReadFile(meshFile.string(), kFlags);
    } catch (const std::exception& e) {
      // assimp reports through GetErrorString, but some importers' exceptions escape.
      fail(std::string("cannot import: ") + e.what());
    }
    return meshFromScene(scene, importer, fail);
  };
  if (!options.isolate) return import();
  ChildLimits limits;
  limits.seconds = options.seconds > 0 ? options.seconds : kImportBaseSeconds + double(fileSize) / kImportBytesPerSecond;
  limits.memoryBytes = options.memoryBytes;
  try {
    // The child's own InputErrors come back without "file: field: mesh file 'P': ".
    return importInChild(import, limits, sceneFile + ": " + field + ": " + where);
  } catch (const ChildImportError& e) {
    throw InputError(sceneFile, field, where + e.what());
  }
}

shading::Mesh importMeshFromMemory(std::span<const std::byte> data, const std::string& formatHint,
                                   const std::string& name, const std::string& sceneFile, const std::string& field) {
  const std::string where = "mesh file '" + name + "': ";
  auto fail = [&](const std::string& message) { throw InputError(sceneFile, field, where + message); };
  if (data.size() > kMaxMeshFileBytes) {
    fail("file is " + std::to_string(data.size()) + " bytes, more than the limit of " +
         std::to_string(kMaxMeshFileBytes));
  }
  {
    std::istringstream in(std::string(reinterpret_cast<const char*>(data.data()), data.size()), std::ios::binary);
    if (const std::string offError = checkOffHeader(in, data.size()); !offError.empty()) fail(offError);
  }
  Assimp::Importer importer;
  const aiScene* scene = nullptr;
  try {
    scene = importer.ReadFileFromMemory(data.data(), data.size(), kFlags, formatHint.c_str());
  } catch (const std::exception& e) {
    fail(std::string("cannot import: ") + e.what());
  }
  return meshFromScene(scene, importer, fail);
}
}  // namespace

shading::Mesh loadMesh(const std::filesystem::path& meshFile, const std::string& sceneFile,
                       const std::string& field) {
  return loadMesh(meshFile, sceneFile, field, MeshImportOptions{});
}

shading::Mesh loadMesh(const std::filesystem::path& meshFile, const std::string& sceneFile,
                       const std::string& field, const MeshImportOptions& options) {
  try {
    return importMesh(meshFile, sceneFile, field, options);
  } catch (const std::bad_alloc&) {
    throw InputError(sceneFile, field, "mesh file '" + meshFile.string() + "': out of memory while loading it");
  }
}

shading::Mesh loadMeshFromMemory(std::span<const std::byte> data, const std::string& formatHint,
                                 const std::string& name, const std::string& sceneFile, const std::string& field) {
  try {
    return importMeshFromMemory(data, formatHint, name, sceneFile, field);
  } catch (const std::bad_alloc&) {
    throw InputError(sceneFile, field, "mesh file '" + name + "': out of memory while loading it");
  }
}

}  // namespace tessera::scenes
