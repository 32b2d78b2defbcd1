// mesh_fuzzer.cpp — libFuzzer target: scenes::loadMeshFromMemory (assimp's
// ReadFileFromMemory with a format hint, then Tessera's merge and checks).
// Input: a first line naming the format hint (the extension assimp would
// see: "obj", "ply", "stl", "gltf", ... at most 15 characters of [a-z0-9]),
// then the file's bytes. Without such a line the whole input is the file and
// assimp guesses the format from its content. Only a crash, a sanitizer
// report or an exception other than InputError is a finding.
// Built with clang (tools/fuzz.sh) and, with a replay main, by g++ as the
// ctest fuzz_replay_mesh (tests/fuzz/).
#include <cstddef>
#include <cstdint>
#include <string>

#include "scenes/mesh_loader.h"
#include "scenes/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::size_t start = 0;
  std::string hint;
  for (std::size_t i = 0; i < size && i <= 15; ++i) {
    const char c = char(data[i]);
    if (c == '\n') {
      hint.assign(reinterpret_cast<const char*>(data), i);
      start = i + 1;
      break;
    }
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9'))) break;
  }
  try {
    const auto mesh = tessera::scenes::loadMeshFromMemory(
        {reinterpret_cast<const std::byte*>(data) + start, size - start}, hint, "fuzz." + hint, "fuzz/scene.json",
        "objects[0].mesh");
    (void)mesh;
  } catch (const tessera::scenes::InputError&) {
    // A clear error: fine.
  }
  return 0;
}
