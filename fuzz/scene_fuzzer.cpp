// scene_fuzzer.cpp — libFuzzer target: scenes::parseScene over arbitrary
// bytes, with the mesh files a scene names served from memory (MeshSource),
// so a run never touches the file system. Every outcome but a crash, a
// sanitizer report or an exception other than InputError is fine.
// Built with clang (tools/fuzz.sh) and, with a replay main, by g++ as the
// ctest fuzz_replay_scene (tests/fuzz/).
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "scenes/mesh_loader.h"
#include "scenes/scene.h"
#include "scenes/scene_file.h"

namespace {

// One small mesh per extension, so that mesh objects build (and their
// transforms and materials get parsed) without a file; any other path is
// "not found" as on disk.
constexpr std::string_view kObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n";
constexpr std::string_view kOff = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
constexpr std::string_view kPly =
    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";

tessera::shading::Mesh meshFromMemory(const std::filesystem::path& meshFile, const std::string& sceneFile,
                                      const std::string& field) {
  const std::string ext = meshFile.extension().string();
  std::string_view text;
  if (ext == ".obj") text = kObj;
  if (ext == ".off") text = kOff;
  if (ext == ".ply") text = kPly;
  if (text.empty()) throw tessera::scenes::InputError(sceneFile, field, "mesh file '" + meshFile.string() + "': not found");
  return tessera::scenes::loadMeshFromMemory({reinterpret_cast<const std::byte*>(text.data()), text.size()},
                                             ext.substr(1), meshFile.string(), sceneFile, field);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const tessera::scenes::Scene scene = tessera::scenes::parseScene(text, "fuzz/scene.json", meshFromMemory);
    (void)scene;
  } catch (const tessera::scenes::InputError&) {
    // The expected outcome for almost every input: a clear error.
  }
  return 0;
}
