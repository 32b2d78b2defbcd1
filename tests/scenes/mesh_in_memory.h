// mesh_in_memory.h — scene texts parsed with their mesh given as OBJ text in
// memory (parseScene's MeshSource), for the tests of extreme geometry and of
// the depth conventions: a triangle that covers the view, the parse, and a
// refusal that must name the field.
#pragma once

#include <cstddef>
#include <filesystem>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "scenes/mesh_loader.h"
#include "scenes/scene.h"
#include "scenes/scene_file.h"

namespace tessera::scenes::mesh_in_memory {

// An OBJ of one counter-clockwise triangle (-s, -s), (s, -s), (0, s) in the
// plane z = zPlane: seen from the origin looking down -z it covers the view
// once s is large.
inline std::string triangleObj(double s, double zPlane) {
  std::ostringstream obj;
  obj.precision(17);
  obj << "v " << -s << ' ' << -s << ' ' << zPlane << "\nv " << s << ' ' << -s << ' ' << zPlane << "\nv 0 " << s
      << ' ' << zPlane << "\nf 1 2 3\n";
  return obj.str();
}

// The scene `text` (file name scene.json in messages), every mesh it names
// being the OBJ text `obj`.
inline Scene parseWithMesh(const std::string& text, const std::string& obj) {
  const MeshSource meshes = [&](const std::filesystem::path& file, const std::string& scene, const std::string& field) {
    return loadMeshFromMemory({reinterpret_cast<const std::byte*>(obj.data()), obj.size()}, "obj", file.string(),
                              scene, field);
  };
  return parseScene(text, "scene.json", meshes);
}

// `text` (with triangleObj(1, -5) as its mesh) is refused with an
// InputError naming `field`, whose message holds `messagePart`.
inline void expectRefused(const std::string& text, const std::string& field, const std::string& messagePart) {
  try {
    parseWithMesh(text, triangleObj(1, -5));
    ADD_FAILURE() << "accepted: " << text;
  } catch (const InputError& e) {
    EXPECT_EQ(e.field, field) << e.what();
    EXPECT_NE(std::string(e.what()).find(messagePart), std::string::npos) << e.what();
  }
}

}  // namespace tessera::scenes::mesh_in_memory
