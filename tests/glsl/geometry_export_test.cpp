// The geometry `tessera glsl` exports (object<i>.bin, uniforms.json's
// "geometry"): decoded from the file's little-endian bytes by the JSON's
// offsets alone and checked against the scene's mesh, the triangle order
// and the geometry of face normals and centroids (not against the exporter's
// own functions); the file names and sizes; that the output's bytes do not
// depend on how the scene's path was spelled.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "glsl/glsl_command.h"
#include "scenes/scene_file.h"
#include "tests/support/in_process.h"
#include "tests/support/temp_dir.h"

namespace {

namespace fs = std::filesystem;
using tessera::testing::TempDir;
using tessera::testing::readWholeFile;

const std::string kScene = std::string(TESSERA_SOURCE_DIR) + "/scenes/multi-object.json";

int runGlsl(const std::vector<std::string>& args) {
  return tessera::testing::runInProcess(tessera::glsl::runGlslCommand, args).status;
}

// Little-endian by the byte, whatever the host.
std::uint32_t wordAt(const std::string& bytes, std::size_t offset) {
  const auto b = [&](std::size_t i) { return std::uint32_t(std::uint8_t(bytes.at(offset + i))); };
  return b(0) | b(1) << 8 | b(2) << 16 | b(3) << 24;
}
float floatAt(const std::string& bytes, std::size_t offset) {
  const std::uint32_t w = wordAt(bytes, offset);
  float f;
  std::memcpy(&f, &w, 4);
  return f;
}

// Attribute `name` of vertex `v`, read through the JSON's view and accessor.
glm::vec3 attribute(const nlohmann::json& g, const std::string& bytes, const std::string& name, std::size_t v) {
  const std::size_t base = g["vertex_buffer_view"]["byte_offset"].get<std::size_t>() +
                           v * g["vertex_buffer_view"]["byte_stride"].get<std::size_t>() +
                           g["attributes"][name]["byte_offset"].get<std::size_t>();
  return {floatAt(bytes, base), floatAt(bytes, base + 4), floatAt(bytes, base + 8)};
}

TEST(GeometryExport, BytesAreTheMeshTesseraDraws) {
  TempDir dir("geometry_export");
  ASSERT_EQ(runGlsl({kScene, "-o", dir.path().string()}), 0);
  const nlohmann::json j = nlohmann::json::parse(readWholeFile(dir / "uniforms.json"));
  const tessera::scenes::Scene scene = tessera::scenes::loadSceneFile(kScene);
  ASSERT_EQ(j["programs"].size(), scene.objects.size());
  int indexedSeen = 0, flatSeen = 0;
  for (const nlohmann::json& p : j["programs"]) {
    const nlohmann::json& g = p["geometry"];
    const tessera::shading::Mesh& mesh = scene.objects.at(p["object"].get<std::size_t>()).mesh;
    const std::string uri = g["uri"];
    EXPECT_EQ(uri, "object" + std::to_string(p["object"].get<int>()) + ".bin");
    const std::string bytes = readWholeFile(dir / uri);
    ASSERT_EQ(bytes.size(), g["byte_length"].get<std::size_t>()) << uri;
    EXPECT_EQ(g["byte_order"], "little_endian");
    EXPECT_EQ(g["mode"], "triangles");
    const std::size_t triangles = mesh.indices.size() / 3;
    if (p["vertex_layout"]["indexed"].get<bool>()) {
      ++indexedSeen;
      // One vertex per mesh position, the mesh's indices after them.
      ASSERT_EQ(g["attributes"]["position"]["count"].get<std::size_t>(), mesh.positions.size());
      ASSERT_EQ(g["indices"]["count"].get<std::size_t>(), mesh.indices.size());
      EXPECT_EQ(g["draw"]["call"], "elements");
      for (std::size_t v = 0; v < mesh.positions.size(); ++v) {
        ASSERT_EQ(attribute(g, bytes, "position", v), mesh.positions[v]) << uri << " vertex " << v;
        // Procedural shapes carry analytic unit normals: exported as they are.
        ASSERT_EQ(attribute(g, bytes, "normal", v), mesh.normals.at(v)) << uri << " vertex " << v;
      }
      const std::size_t indexBase = g["index_buffer_view"]["byte_offset"];
      EXPECT_EQ(indexBase + 4 * mesh.indices.size(), bytes.size());
      for (std::size_t i = 0; i < mesh.indices.size(); ++i) {
        ASSERT_EQ(wordAt(bytes, indexBase + 4 * i), mesh.indices[i]) << uri << " index " << i;
      }
    } else {
      ++flatSeen;
      // Vertex 3t + k is corner k of triangle t: drawn as arrays, so that
      // gl_PrimitiveID is t, Tessera's primitive numbering.
      EXPECT_TRUE(g["indices"].is_null());
      EXPECT_TRUE(g["index_buffer_view"].is_null());
      EXPECT_EQ(g["draw"]["call"], "arrays");
      ASSERT_EQ(g["draw"]["count"].get<std::size_t>(), 3 * triangles);
      const bool centroid = p["shading"] == "flat_constant";
      for (std::size_t t = 0; t < triangles; ++t) {
        const glm::vec3 c[3] = {mesh.positions[mesh.indices[3 * t]], mesh.positions[mesh.indices[3 * t + 1]],
                                mesh.positions[mesh.indices[3 * t + 2]]};
        const glm::vec3 cross = glm::cross(c[1] - c[0], c[2] - c[0]);
        for (int k = 0; k < 3; ++k) {
          ASSERT_EQ(attribute(g, bytes, "position", 3 * t + k), c[k]) << uri << " triangle " << t;
          const glm::vec3 n = attribute(g, bytes, "faceNormal", 3 * t + k);
          if (glm::length(cross) == 0.0f) {
            EXPECT_EQ(n, glm::vec3(0.0f));
            continue;
          }
          // Unit, perpendicular to both edges, on the counter-clockwise side.
          EXPECT_NEAR(glm::length(n), 1.0f, 1e-6f);
          EXPECT_NEAR(glm::dot(n, glm::normalize(c[1] - c[0])), 0.0f, 1e-5f);
          EXPECT_NEAR(glm::dot(n, glm::normalize(c[2] - c[0])), 0.0f, 1e-5f);
          EXPECT_GT(glm::dot(n, cross), 0.0f);
          if (centroid) {
            const glm::vec3 m = attribute(g, bytes, "faceCentroid", 3 * t + k);
            EXPECT_NEAR(glm::length(m - (c[0] + c[1] + c[2]) / 3.0f), 0.0f, 1e-6f);
          }
        }
      }
    }
  }
  EXPECT_GT(indexedSeen, 0);
  EXPECT_GT(flatSeen, 0);
  // The clear values a host starts from.
  EXPECT_EQ(j["clear"]["primitive_id"].get<std::uint64_t>(), 4294967295u);
  EXPECT_EQ(j["clear"]["depth"].get<double>(), 1.0);
  EXPECT_EQ(j["clear"]["color"].size(), 4u);
}

TEST(GeometryExport, OutputDoesNotDependOnHowThePathIsSpelled) {
  TempDir dir("geometry_export_paths");
  const std::string spelledOtherwise = std::string(TESSERA_SOURCE_DIR) + "/scenes/../scenes/./multi-object.json";
  ASSERT_EQ(runGlsl({kScene, "-o", (dir / "a").string()}), 0);
  ASSERT_EQ(runGlsl({spelledOtherwise, "-o", (dir / "b").string()}), 0);
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir / "a")) {
    EXPECT_EQ(readWholeFile(entry.path()), readWholeFile(dir / "b" / entry.path().filename())) << entry.path();
    ++files;
  }
  EXPECT_EQ(files, 26);
  // "scene" is relative to the output folder and names the scene file.
  const nlohmann::json j = nlohmann::json::parse(readWholeFile(dir / "a" / "uniforms.json"));
  const fs::path scene = dir / "a" / j["scene"].get<std::string>();
  EXPECT_TRUE(fs::path(j["scene"].get<std::string>()).is_relative());
  EXPECT_TRUE(fs::equivalent(scene, kScene));
}

}  // namespace
