// mesh_loader_test.cpp — loadMesh: small files written here with known
// contents (face order, node transforms, mirroring, bad indices, non-finite
// positions), the glmark2 bunny's triangle count, and assimp's own broken
// test models: each either loads into a valid mesh or throws InputError.
#include "scenes/mesh_loader.h"

#include <sys/stat.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <glm/geometric.hpp>

#include "scenes/scene.h"

#include "tests/support/temp_dir.h"

namespace tessera::scenes {
namespace {

namespace fs = std::filesystem;

// One directory per test process: ctest -j runs tests of this binary in
// parallel processes, which must not overwrite each other's files.
fs::path writeFile(const std::string& name, const std::string& text) {
  static const tessera::testing::TempDir dir("mesh_loader_test");
  const fs::path file = dir / name;
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

void expectInputError(const fs::path& file, const std::string& messagePart) {
  try {
    loadMesh(file, "scene.json", "objects[3].mesh");
    ADD_FAILURE() << "no error for " << file;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file, "scene.json");
    EXPECT_EQ(e.field, "objects[3].mesh");
    const std::string what = e.what();
    EXPECT_NE(what.find(file.string()), std::string::npos) << what;  // the mesh path is in the message
    EXPECT_NE(what.find(messagePart), std::string::npos) << what;
  }
}

void expectValidMesh(const shading::Mesh& m) {
  ASSERT_FALSE(m.indices.empty());
  ASSERT_EQ(m.indices.size() % 3, 0u);
  for (auto i : m.indices) ASSERT_LT(i, m.positions.size());
  for (const auto& p : m.positions) ASSERT_TRUE(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z));
  if (!m.normals.empty()) {
    ASSERT_EQ(m.normals.size(), m.positions.size());
    for (const auto& n : m.normals) ASSERT_NEAR(glm::length(n), 1.0f, 1e-5f);  // normalized in float
  }
}

std::string base64(const std::vector<unsigned char>& bytes) {
  static const char* kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    const unsigned b0 = bytes[i], b1 = i + 1 < bytes.size() ? bytes[i + 1] : 0, b2 = i + 2 < bytes.size() ? bytes[i + 2] : 0;
    const unsigned triple = (b0 << 16) | (b1 << 8) | b2;
    out += kAlphabet[(triple >> 18) & 63];
    out += kAlphabet[(triple >> 12) & 63];
    out += i + 1 < bytes.size() ? kAlphabet[(triple >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? kAlphabet[triple & 63] : '=';
  }
  return out;
}

TEST(MeshLoader, ObjFacesKeepTheirOrderAndPolygonsAreTriangulated) {
  // Two faces: a triangle high in z, then a quad at z = 0 (two triangles).
  const fs::path file = writeFile("order.obj",
                                  "v 0 0 5\nv 1 0 5\nv 0 1 5\n"
                                  "v 0 0 0\nv 2 0 0\nv 2 2 0\nv 0 2 0\n"
                                  "f 1 2 3\nf 4 5 6 7\n");
  const shading::Mesh m = loadMesh(file, "scene.json", "objects[0].mesh");
  expectValidMesh(m);
  ASSERT_EQ(m.indices.size(), 9u);
  EXPECT_TRUE(m.normals.empty());  // the file has none; shading computes smooth normals
  const glm::vec3 first[3] = {{0, 0, 5}, {1, 0, 5}, {0, 1, 5}};
  for (int k = 0; k < 3; ++k) EXPECT_EQ(m.positions[m.indices[k]], first[k]);
  double quadArea = 0;
  for (int t = 1; t < 3; ++t) {
    const glm::vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
                    c = m.positions[m.indices[3 * t + 2]];
    EXPECT_EQ(a.z, 0.0f);
    const glm::vec3 n = glm::cross(b - a, c - a);
    EXPECT_GT(n.z, 0.0f);  // the quad's counter-clockwise order survives triangulation
    quadArea += n.z / 2;
  }
  EXPECT_DOUBLE_EQ(quadArea, 4.0);
}

TEST(MeshLoader, NormalsAreKeptWhenPresent) {
  const fs::path file = writeFile("normals.obj",
                                  "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 2\n"
                                  "f 1//1 2//1 3//1\n");
  const shading::Mesh m = loadMesh(file, "scene.json", "objects[0].mesh");
  expectValidMesh(m);
  ASSERT_EQ(m.normals.size(), m.positions.size());
  for (const auto& n : m.normals) EXPECT_EQ(n, glm::vec3(0, 0, 1));  // unit length after loading
}

TEST(MeshLoader, GltfNodesMergeInOrderWithTransformsAndMirroringKeepsWinding) {
  // One triangle (0,0,0) (1,0,0) (0,1,0), counter-clockwise seen from +z,
  // used by two nodes: translated by (10, 0, 0), then mirrored in x.
  std::vector<unsigned char> bytes(44, 0);
  const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  const std::uint16_t indices[3] = {0, 1, 2};
  std::memcpy(bytes.data(), positions, sizeof positions);
  std::memcpy(bytes.data() + 36, indices, sizeof indices);
  const std::string gltf = R"({
    "asset": {"version": "2.0"},
    "scene": 0,
    "scenes": [{"nodes": [0, 1]}],
    "nodes": [{"mesh": 0, "translation": [10, 0, 0]}, {"mesh": 0, "scale": [-1, 1, 1]}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
    "buffers": [{"byteLength": 44, "uri": "data:application/octet-stream;base64,)" +
                           base64(bytes) + R"("}],
    "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36},
                    {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
    "accessors": [
      {"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
      {"bufferView": 1, "componentType": 5123, "count": 3, "type": "SCALAR"}]
  })";
  const shading::Mesh m = loadMesh(writeFile("two_nodes.gltf", gltf), "scene.json", "objects[0].mesh");
  expectValidMesh(m);
  ASSERT_EQ(m.indices.size(), 6u);
  // Node 0 first: every vertex of triangle 0 translated.
  const glm::vec3 t0[3] = {m.positions[m.indices[0]], m.positions[m.indices[1]], m.positions[m.indices[2]]};
  const glm::vec3 t1[3] = {m.positions[m.indices[3]], m.positions[m.indices[4]], m.positions[m.indices[5]]};
  for (const auto& p : t0) EXPECT_GE(p.x, 10.0f);
  for (const auto& p : t1) EXPECT_LE(p.x, 0.0f);
  EXPECT_GT(glm::cross(t0[1] - t0[0], t0[2] - t0[0]).z, 0.0f);
  // Mirrored: the loader reverses the winding so the face still points +z.
  EXPECT_GT(glm::cross(t1[1] - t1[0], t1[2] - t1[0]).z, 0.0f);
}

TEST(MeshLoader, OutOfRangeIndexIsAnInputError) {
  expectInputError(writeFile("bad_index.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n"), "index");
  expectInputError(writeFile("bad_index.ply",
                             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                             "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"),
                   "");
}

TEST(MeshLoader, NonFinitePositionIsAnInputError) {
  // 1e999 overflows to infinity in the reader.
  expectInputError(writeFile("inf.obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n"), "non-finite");
  expectInputError(writeFile("inf.ply",
                             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                             "0 0 0\n1 1e60 0\n0 1 0\n3 0 1 2\n"),
                   "non-finite");
}

TEST(MeshLoader, NoTrianglesMissingAndUnreadableFiles) {
  expectInputError(writeFile("points.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\np 1 2 3\n"), "");
  expectInputError(writeFile("lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2 3\n"), "");
  expectInputError(writeFile("garbage.xyz", "not a mesh"), "cannot import");
  expectInputError(writeFile("empty.obj", ""), "cannot import");
  expectInputError(fs::path(::testing::TempDir()) / "tessera_no_such_mesh.obj", "not found");  // never created
  expectInputError(fs::path(::testing::TempDir()), "is a directory");
  // An OFF header claiming billions of vertices (assimp would reserve them all).
  expectInputError(writeFile("huge.off", "OFF\n3000000000 1 0\n0 0 0\n"), "OFF header");
}

// Refused from a stat, before anything opens them: a FIFO (whose open would
// wait for a writer: the test would hang, not fail, if it were opened), a
// device, a file over the size limit (sparse: no disk used), a symlink loop.
TEST(MeshLoader, NonRegularHugeAndLoopingPathsAreRefusedBeforeOpening) {
  const fs::path dir = writeFile("placeholder.obj", "").parent_path();
  const fs::path fifo = dir / "fifo.obj";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  expectInputError(fifo, "not a regular file (a FIFO)");
  expectInputError("/dev/zero", "not a regular file (a character device)");
  const fs::path huge = writeFile("huge.obj", "");
  fs::resize_file(huge, kMaxMeshFileBytes + 1);
  expectInputError(huge, "more than the limit of " + std::to_string(kMaxMeshFileBytes));
  fs::create_symlink("loop-b.obj", dir / "loop-a.obj");
  fs::create_symlink("loop-a.obj", dir / "loop-b.obj");
  expectInputError(dir / "loop-a.obj", "symlink loop");
  fs::create_symlink("absent-target.obj", dir / "dangling.obj");
  expectInputError(dir / "dangling.obj", "not found");
}

TEST(MeshLoader, GlmarkBunnyHas69666Triangles) {
  const fs::path bunny = "/usr/share/glmark2/models/bunny.obj";
  if (!fs::exists(bunny)) GTEST_SKIP() << bunny << " absent (package glmark2-data)";
  const shading::Mesh m = loadMesh(bunny, "bunny.json", "objects[0].mesh");
  expectValidMesh(m);
  EXPECT_EQ(m.indices.size() / 3, 69666u);
}

TEST(MeshLoader, AssimpBrokenModelsLoadOrThrowInputError) {
  const fs::path dir = "/usr/share/assimp/models";
  if (!fs::exists(dir)) GTEST_SKIP() << dir << " absent (package assimp-testmodels)";
  // Small files, many deliberately broken (invalid/readme.txt): each must
  // either give a valid mesh or an InputError, never crash, hang or throw anything else.
  const char* kFiles[] = {
      "OBJ/box.obj", "OBJ/box_UTF16BE.obj", "OBJ/box_longline.obj", "OBJ/box_without_lineending.obj",
      "OBJ/concave_polygon.obj", "OBJ/cube_with_vertexcolors.obj", "OBJ/number_formats.obj", "OBJ/point_cloud.obj",
      "OBJ/regr_3429812.obj", "OBJ/testline.obj", "OBJ/testmixed.obj", "OBJ/testpoints.obj", "OFF/Cube.off",
      "OFF/invalid.off", "PLY/cube.ply", "PLY/cube_binary.ply", "PLY/float-color.ply", "PLY/issue623.ply",
      "PLY/points.ply", "STL/triangle.stl", "STL/triangle_with_empty_solid.stl",
      "glTF2/BoxBadNormals-glTF-Binary/BoxBadNormals.glb", "glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb",
      "glTF2/IncorrectVertexArrays/Cube.gltf", "glTF2/IndexOutOfRange/AllIndicesOutOfRange.gltf",
      "glTF2/IndexOutOfRange/IndexOutOfRange.gltf", "glTF2/RecursiveNodes/RecursiveNodes.gltf",
      "glTF2/SchemaFailures/sceneWrongType.gltf", "glTF2/TestNoRootNode/NoScene.gltf",
      "glTF2/TestNoRootNode/SceneWithoutNodes.gltf",
      "glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_00.gltf",
      "glTF2/glTF-Asset-Generator/Mesh_PrimitiveMode/Mesh_PrimitiveMode_13.gltf", "glTF2/issue_3269/texcoord_crash.gltf",
      "glTF2/wrongTypes/badArray.gltf", "glTF2/wrongTypes/badNumber.gltf", "glTF2/wrongTypes/badUint.gltf",
      "glTF/TwoBoxes/TwoBoxes.gltf", "invalid/OutOfMemory.off", "invalid/empty.3ds", "invalid/empty.obj",
      "invalid/empty.off", "invalid/empty.ply", "invalid/empty.x", "invalid/empty.smd", "invalid/empty.ase",
      "invalid/malformed.obj", "invalid/malformed2.obj"};
  int loaded = 0, rejected = 0;
  for (const char* name : kFiles) {
    const fs::path file = dir / name;
    if (!fs::exists(file)) continue;
    try {
      const shading::Mesh m = loadMesh(file, "s.json", "objects[0].mesh");
      expectValidMesh(m);
      ++loaded;
    } catch (const InputError& e) {
      EXPECT_EQ(e.field, "objects[0].mesh");
      ++rejected;
    }
  }
  // Both outcomes occur in this list (box.obj loads; the empty files cannot).
  EXPECT_GT(loaded, 0);
  EXPECT_GT(rejected, 0);
}

}  // namespace
}  // namespace tessera::scenes
