// import_estimate_test.cpp — the memory estimate of a mesh import from the
// file (estimateImport) against sums written by hand from the constants, and
// loadMesh's refusal before assimp runs, on both sides of the limit: a PLY
// header claiming 4e9 vertices is refused in this process (isolate = false,
// so no child and no address-space cap is involved), a bunny-sized OBJ
// passes at exactly its estimate and is refused one byte below it.
#include "scenes/import_estimate.h"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "scenes/memory_budget.h"
#include "scenes/mesh_loader.h"
#include "scenes/scene.h"
#include "scenes/scene_file.h"
#include "tests/support/contains.h"
#include "tests/support/temp_dir.h"

namespace tessera::scenes {
namespace {

namespace fs = std::filesystem;

ImportEstimate estimateText(const std::string& text, const std::string& extension) {
  std::istringstream in(text, std::ios::binary);
  return estimateImport(in, text.size(), extension);
}

using tessera::testing::contains;

TEST(ImportEstimate, PlyHeaderCountsTimesThePerElementCosts) {
  const std::string ply =
      "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nelement vertex 8\r\nproperty float x\r\n"
      "property float y\r\nproperty float z\r\nelement face 6\r\nproperty list uchar int vertex_indices\r\n"
      "end_header\r\n0 0 0\r\n";
  const ImportEstimate e = estimateText(ply, ".ply");
  // 32 MiB + 8 vertices x (40 + 3 x 24) + 6 faces x 512.
  EXPECT_EQ(e.bytes, 33554432u + 8u * 112u + 6u * 512u);
  EXPECT_TRUE(contains(e.basis, "8 vertex (3 properties) and 6 face")) << e.basis;
  // Recognised by its first line, not by the extension (as assimp does).
  EXPECT_EQ(estimateText(ply, ".dat").bytes, e.bytes);
}

TEST(ImportEstimate, HugeOrIncompletePlyHeaders) {
  // 1e30 vertices: saturates instead of wrapping.
  const ImportEstimate huge = estimateText("ply\nformat ascii 1.0\nelement vertex 1e30\nproperty float x\nend_header\n", ".ply");
  EXPECT_EQ(huge.bytes, std::uint64_t(1) << 63);
  // No end_header: the file-size factor, 32 MiB + 64 B per byte.
  const std::string cut = "ply\nformat ascii 1.0\nelement vertex 4000000000\n";
  const ImportEstimate partial = estimateText(cut, ".ply");
  EXPECT_EQ(partial.bytes, 33554432u + 64u * cut.size());
  EXPECT_TRUE(contains(partial.basis, "unreadable PLY header")) << partial.basis;
}

TEST(ImportEstimate, ObjCountsVertexLinesAndFaceCorners) {
  const std::string obj =
      "# a comment line: v 1 2 3\n"
      "mtllib none.mtl\n"
      "v 0 0 0\n"
      "  v 1 0 0\r\n"             // leading blanks, CRLF
      "v\t0 1 0\n"                // a tab after the keyword
      "vn 0 0 1\nvt 0 0\nvp 0.5\n"
      "vertex 1 2 3\n"            // not a keyword: not counted
      "g group\nusemtl m\ns 1\n"
      "f 1 2 3\n"                 // 3 corners
      "f 1/1/1 2/2/1 3/3/1 4/1/1 # quad, 4 corners; the comment's words are not\n"
      "l 1 2\n"                   // 2
      "p 3\n"                     // 1
      "f";                        // a keyword with no corners, no final newline
  const ImportEstimate e = estimateText(obj, ".OBJ");
  // 6 vertex lines x 128 + 10 corners x 256 + 32 MiB.
  EXPECT_EQ(e.bytes, 33554432u + 6u * 128u + 10u * 256u);
  EXPECT_TRUE(contains(e.basis, "6 vertex lines and 10 face corners")) << e.basis;
}

TEST(ImportEstimate, ObjLinesAcrossTheReadBuffer) {
  // 300,000 vertex lines of 8 bytes (2.4 MB, three 1 MiB reads, lines cut
  // at both boundaries) and 1000 triangles.
  std::string obj;
  for (int i = 0; i < 300000; ++i) obj += "v 0 0 0\n";
  for (int i = 0; i < 1000; ++i) obj += "f 1 2 3\n";
  EXPECT_EQ(estimateText(obj, ".obj").bytes, 33554432u + 300000u * 128u + 3000u * 256u);
}

TEST(ImportEstimate, OtherFormatsByFileSize) {
  const std::string stl(1000, ' ');
  EXPECT_EQ(estimateText(stl, ".stl").bytes, 33554432u + 64000u);
  EXPECT_EQ(estimateText(stl, ".glb").bytes, 33554432u + 64000u);
}

// A PLY whose header claims 4e9 vertices: assimp would reserve tens of GB
// for it. Refused before the import, in this process.
TEST(ImportEstimate, FourBillionVertexPlyIsRefusedBeforeImport) {
  tessera::testing::TempDir dir("import_estimate_ply");
  const fs::path file = dir / "huge.ply";
  std::ofstream(file, std::ios::binary)
      << "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float y\n"
         "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      << std::string(64, '\0');
  MeshImportOptions options;
  options.isolate = false;  // assimp would run here: only the check before it can stop the file
  options.memoryBytes = std::uint64_t(4) << 30;
  try {
    loadMesh(file, "scene.json", "objects[2].mesh", options);
    ADD_FAILURE() << "a 4e9-vertex PLY header was imported";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.field, "objects[2].mesh");
    EXPECT_TRUE(contains(what, "mesh file '" + file.string() + "': importing it needs about ")) << what;
    // 4e9 x 112 B + 512 B + 32 MiB = 448.03e9 B = 417 GiB.
    EXPECT_TRUE(contains(what, "417 GiB")) << what;
    EXPECT_TRUE(contains(what, "4000000000 vertex (3 properties) and 1 face")) << what;
    EXPECT_TRUE(contains(what, "more than the memory limit of 4 GiB (--max-memory)")) << what;
  }

  // Through the scene file (the import then runs in a child, but the check
  // is made before the fork): SCENE: objects[i].mesh: ...
  const fs::path scene = dir / "scene.json";
  std::ofstream(scene) << R"({"camera": {"type": "orthographic"}, "objects": [{"mesh": {"cube": {}}}, {"mesh": "huge.ply"}]})";
  try {
    loadSceneFile(scene, std::uint64_t(1) << 30);
    ADD_FAILURE() << "a 4e9-vertex PLY header was imported";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind(scene.string() + ": objects[1].mesh: mesh file '", 0), 0u) << what;
    EXPECT_TRUE(contains(what, "more than the memory limit of 1 GiB (--max-memory)")) << what;
  }
}

// The bunny (34,835 vertices, 69,666 triangles): the estimate is the hand
// sum of its lines, counted here independently; it loads with the limit at
// exactly that estimate and is refused one byte below.
TEST(ImportEstimate, BunnyPassesAtItsEstimateAndIsRefusedOneByteBelow) {
  const fs::path bunny = "/usr/share/glmark2/models/bunny.obj";
  if (!fs::exists(bunny)) GTEST_SKIP() << bunny << " absent (package glmark2-data)";
  std::ifstream lines(bunny);
  std::uint64_t vertexLines = 0, corners = 0;
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    std::string keyword, word;
    words >> keyword;
    if (keyword == "v" || keyword == "vn" || keyword == "vt") ++vertexLines;
    if (keyword == "f") {
      while (words >> word) ++corners;
    }
  }
  EXPECT_EQ(vertexLines, 34835u);
  EXPECT_EQ(corners, 3u * 69666u);
  const std::uint64_t expected = 33554432u + vertexLines * 128u + corners * 256u;  // about 87 MiB
  std::ifstream in(bunny, std::ios::binary);
  EXPECT_EQ(estimateImport(in, fs::file_size(bunny), ".obj").bytes, expected);

  MeshImportOptions options;
  options.isolate = false;
  options.memoryBytes = expected;
  EXPECT_EQ(loadMesh(bunny, "bunny.json", "objects[0].mesh", options).indices.size(), 3u * 69666u);
  options.memoryBytes = expected - 1;
  try {
    loadMesh(bunny, "bunny.json", "objects[0].mesh", options);
    ADD_FAILURE() << "imported one byte over the limit";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_TRUE(contains(what, "an OBJ of 34835 vertex lines and 208998 face corners")) << what;
    EXPECT_TRUE(contains(what, "more than the memory limit of " + formatBytes(expected - 1))) << what;
  }
}

}  // namespace
}  // namespace tessera::scenes
