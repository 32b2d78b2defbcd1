// scene_file.h — reads a JSON scene file (format: scenes/FORMAT.md) into a
// validated Scene, loading its meshes and building its procedural shapes.
// Scene file path -> Scene, or an InputError naming the file and the field
// as a JSON path ("objects[1].transform.rotate.axis").
// Does not: render, or write anything.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

#include "scenes/memory_budget.h"
#include "scenes/scene.h"
#include "shading/lit_draw.h"

namespace tessera::scenes {

// OpenGL's GL_MAX_LIGHTS minimum, and the "at least 8 per scene".
inline constexpr int kMaxLights = 8;
inline constexpr int kMaxImageSize = 16384;  // pixels per side

// Bounds on what a scene file may make the parser hold (scenes/FORMAT.md,
// "Limits"): its size, the members of any one array or object (so at most
// this many objects or materials), all JSON values together, and nesting.
// A legitimate scene is far inside each (1e6 objects with a transform each
// are about 90 MB and 9e6 values); each refusal names the file, the field
// and the limit.
inline constexpr std::size_t kMaxSceneFileBytes = std::size_t(256) << 20;  // 256 MiB
inline constexpr std::size_t kMaxJsonMembers = 1'000'000;
inline constexpr std::size_t kMaxJsonValues = std::size_t(1) << 25;  // 33,554,432
inline constexpr std::size_t kMaxJsonDepth = 64;

// Parses, validates and loads everything the file names. Mesh paths are
// relative to the scene file's folder (absolute paths allowed). Throws
// InputError{file.string(), field, message} for every problem, including
// JSON syntax errors (field empty, message with line and column).
// `maxMemoryBytes` bounds what the objects may hold (memory_budget.h): each
// procedural shape is checked before it is built and each mesh file once it
// is loaded, against what the objects before it hold plus
// kProcessBaseBytes; a refusal names the object's mesh field and the limit.
Scene loadSceneFile(const std::filesystem::path& file, std::uint64_t maxMemoryBytes = defaultMaxMemory());

// Where the mesh files a scene names come from: (resolved mesh path, scene
// file name, field) -> the mesh, or an InputError naming both. loadMesh
// (mesh_loader.h) reads the file system; a fuzzer or a test can serve meshes
// from memory instead.
using MeshSource =
    std::function<shading::Mesh(const std::filesystem::path& meshFile, const std::string& sceneFile,
                                const std::string& field)>;

// As loadSceneFile, for scene text already in memory: `file` names it in
// messages, and mesh paths are relative to its folder. `meshes` loads them
// (default: loadMesh, from the file system).
Scene parseScene(std::string_view text, const std::filesystem::path& file,
                 std::uint64_t maxMemoryBytes = defaultMaxMemory());
Scene parseScene(std::string_view text, const std::filesystem::path& file, const MeshSource& meshes,
                 std::uint64_t maxMemoryBytes = defaultMaxMemory());

// View and projection from the camera settings (OpenGL conventions through
// GLM: glm::lookAt, glm::perspective with aspect width / height, glm::ortho).
// Expects settings that passed the loader's checks and width, height >= 1.
shading::Camera cameraMatrices(const CameraSettings& settings, int width, int height);

}  // namespace tessera::scenes
