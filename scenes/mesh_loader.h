// mesh_loader.h — reads a triangle mesh file (OBJ, PLY, glTF 2.0 and the
// other formats assimp reads) into one shading::Mesh in the file's root frame.
// File path -> positions, optional normals, triangle indices; every problem
// is an InputError naming the scene file, the field and the mesh path.
// Does not: read materials, textures, UVs, animations or cameras of the file.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "shading/lit_draw.h"

namespace tessera::scenes {

// The largest mesh file read (1 GiB): far above any mesh the pipeline's
// 32-bit indices can draw at a useful speed, small enough that a mistaken
// path (a disk image, a sparse file) is refused at once instead of read.
inline constexpr std::uintmax_t kMaxMeshFileBytes = std::uintmax_t(1) << 30;

// All meshes of the file are merged into one, walking the node tree depth
// first from the root (a node's own meshes in their listed order, then its
// children in order), each mesh's vertices transformed by its node's
// accumulated transform (normals by the inverse transpose); a mesh under a
// mirroring transform has its triangles' winding reversed so that they stay
// counter-clockwise from outside. Faces keep the file's order within each
// mesh, so primitive IDs follow the file. Point and line primitives are
// skipped. Normals are kept when every merged mesh has them and all are
// finite and non-zero; otherwise the result has none (shading computes smooth
// normals). Errors (InputError{sceneFile, field, ...}): file missing, a
// symlink loop, not a regular file (a directory, FIFO or device), larger
// than kMaxMeshFileBytes, an import estimate over MeshImportOptions::memoryBytes,
// unreadable, not a format assimp reads, an import failure, no triangles,
// an out-of-range index, a non-finite position, more than 2^32 - 1 vertices,
// running out of memory (std::bad_alloc, rethrown with the file and field).
shading::Mesh loadMesh(const std::filesystem::path& meshFile, const std::string& sceneFile,
                       const std::string& field);

// How loadMesh runs assimp. By default in a child process (child_import.h):
// a crash, hang or runaway allocation inside assimp on a hostile file
// (fuzz/findings/) becomes an InputError naming the file and field, e.g.
// "mesh file 'P': the importer crashed on this file (signal 11, SIGSEGV)".
struct MeshImportOptions {
  bool isolate = true;  // false: assimp runs in this process (a crash in it ends the process)
  // Wall-time limit of the child; 0: kImportBaseSeconds plus one second per
  // kImportBytesPerSecond of file (assimp reads a few to tens of MB/s).
  double seconds = 0;
  // The memory limit (--max-memory); 0: none. A file whose import estimate
  // (import_estimate.h, from the file before assimp opens it) exceeds it is
  // refused, naming the limit; the child's address space is capped at it
  // too (RLIMIT_AS; not in sanitizer builds).
  std::uint64_t memoryBytes = 0;
};
inline constexpr double kImportBaseSeconds = 60;
inline constexpr double kImportBytesPerSecond = 1 << 20;  // 1 GiB: 60 + 1024 s at most

shading::Mesh loadMesh(const std::filesystem::path& meshFile, const std::string& sceneFile,
                       const std::string& field, const MeshImportOptions& options);

}  // namespace tessera::scenes

namespace tessera::scenes {

// As loadMesh, for a file's bytes already in memory (a fuzzer, a mesh that
// did not come from disk): `formatHint` is the extension assimp would have
// seen ("obj", "ply", "gltf", ...), `name` names the mesh in messages. The
// same checks and errors, less those about the path (existence, file type);
// size is checked against kMaxMeshFileBytes. External files the format
// names (an OBJ's .mtl, a glTF's .bin) are not found.
shading::Mesh loadMeshFromMemory(std::span<const std::byte> data, const std::string& formatHint,
                                 const std::string& name, const std::string& sceneFile, const std::string& field);

}  // namespace tessera::scenes
