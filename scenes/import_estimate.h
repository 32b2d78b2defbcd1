// import_estimate.h — how much memory assimp will need to import a mesh file,
// estimated from the file before assimp opens it, so that a file over
// --max-memory is refused before the importer allocates anything
// (docs/robustness.md, "Memory limit").
// File bytes (a stream), size, extension -> bytes and what they were
// estimated from: a PLY header's element counts, an OBJ's counted 'v' and
// 'f' lines, else the file size times a per-byte factor.
// Does not: call assimp, or know scene files (the caller names the field).
#pragma once

#include <cstdint>
#include <istream>
#include <string>
#include <string_view>

namespace tessera::scenes {

// The per-element costs, each a measured peak RSS of assimp 5.2.5's
// Importer::ReadFile (Triangulate | JoinIdenticalVertices |
// ValidateDataStructure; getrusage before and after, 2026-12-14) divided by
// the element count and rounded up with room to spare. Grids of 360,000
// vertices and 717,602 triangles (docs/robustness.md has the table):
// - what any import takes before the data: small files of every format in
//   assimp-testmodels peaked 4-20 MiB above the empty process;
inline constexpr std::uint64_t kImportBaseBytes = std::uint64_t(32) << 20;
// - OBJ: 92 B per 'v' line (a file of vertices only); per face corner 184 B
//   (triangles), 231 B (quads), 173 B (triangles with vt and vn);
inline constexpr std::uint64_t kObjBytesPerVertexLine = 128;  // 'v', 'vn', 'vt', 'vp'
inline constexpr std::uint64_t kObjBytesPerCorner = 256;      // an index group of 'f', 'l', 'p'
// - PLY: 65 B per vertex of 3 float properties, 351 B per triangle face,
//   ASCII and binary alike (assimp's PLY DOM holds every value);
inline constexpr std::uint64_t kPlyBytesPerElement = 40;
inline constexpr std::uint64_t kPlyBytesPerProperty = 24;
inline constexpr std::uint64_t kPlyBytesPerFace = 512;  // a triangle or quad list, triangulated
// - every other format: at most 43 B per file byte above the base (a
//   Blender file; 20 for binary PLY, 21 for OBJ, under 10 for the rest of
//   assimp-testmodels' files over 400 KB). Compressed formats (.zae, .zgl,
//   compressed .blend, Draco glTF) can exceed any factor: for them only the
//   child's address-space cap holds (not in sanitizer builds).
inline constexpr std::uint64_t kImportBytesPerFileByte = 64;

struct ImportEstimate {
  std::uint64_t bytes = 0;  // kImportBaseBytes included; saturates at 2^63
  std::string basis;        // what it was computed from, for the message
};

// Reads `file` from its current position: a PLY's header only; an OBJ
// (`extension` ".obj", any case) whole, counting lines in one pass; nothing
// for other formats. A PLY is recognised by its first line "ply", not by the
// extension, as assimp does. A header that is not a PLY header assimp would
// accept falls back to the file-size factor (assimp then refuses the file).
ImportEstimate estimateImport(std::istream& file, std::uint64_t fileSize, std::string_view extension);

}  // namespace tessera::scenes
