// memory_budget.h — how much memory a scene will need, estimated from counts
// before the big arrays are allocated, and the limit it is held to
// (`tessera render --max-memory SIZE`; docs/robustness.md, "Memory limit").
// Counts (vertices, triangles, pixels, threads, tile size) -> bytes per part
// (meshes, prepared arrays, front end, framebuffer, tile scratch, output).
// Does not: allocate, measure the process, or know the scene file's format.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "shading/light.h"

namespace tessera::scenes {

struct Scene;

// What one object holds for drawing.
struct MeshCounts {
  std::uint64_t vertices = 0;
  std::uint64_t triangles = 0;
  shading::ShadingPath path = shading::ShadingPath::Phong;  // the flat paths hold per-corner arrays
};

// What a frame is drawn into and written as.
struct FrameCounts {
  int width = 0, height = 0;
  int threads = 1;     // worker threads (each has its own tile scratch)
  int tileSize = 64;
  bool primitiveIds = false;  // the ID plane is allocated and written
  bool floatImage = false;    // EXR/TIFF output (else PNG)
};

// Bytes per part, each a sum of element counts times their sizes (the
// per-element costs are in memory_budget.cpp, with where each comes from).
// Vector sizes, not capacities: a std::vector grown by push_back may hold up
// to twice its size for a while, which the process baseline and the share of
// physical memory left free (defaultMaxMemory) absorb.
struct MemoryEstimate {
  std::uint64_t meshes = 0;       // positions, normals, indices of every object (held for the whole run)
  std::uint64_t prepared = 0;     // interleaved vertex arrays, flat-path face and corner arrays (whole run)
  std::uint64_t frontEnd = 0;     // vertex outputs + setup triangles + bins of the largest draw
                                  // (the renderer reuses them from draw to draw)
  std::uint64_t framebuffer = 0;  // colour, depth and primitive IDs
  std::uint64_t scratch = 0;      // per-thread tile scratch
  std::uint64_t output = 0;       // the encoded image (and IDs) before they are written
  std::uint64_t process = 0;      // the libraries and runtime of the process itself (a constant)
  std::uint64_t total() const { return meshes + prepared + frontEnd + framebuffer + scratch + output + process; }
  std::uint64_t objects() const { return meshes + prepared; }
  std::uint64_t frame() const { return frontEnd + framebuffer + scratch + output; }
};

// What the libraries, stacks and runtime take before any scene data: the
// peak RSS of `tessera render` drawing one cube into a 1x1 PNG or EXR
// (Release, 2 threads, 2026-12-14, /usr/bin/time -f %M: 135-138 MB, most of
// it OpenImageIO's ~260 shared libraries), rounded up.
inline constexpr std::uint64_t kProcessBaseBytes = std::uint64_t(160) << 20;

// The mesh itself: 12 B position + 12 B normal per vertex (every loaded mesh
// has normals: smooth ones are computed at load), 12 B of indices per triangle.
std::uint64_t meshBytes(const MeshCounts& mesh);
// PreparedMesh: 24 B per vertex (LitVertex), and for the flat paths the
// per-triangle face normal, lit corners, sequential indices and colours.
std::uint64_t preparedBytes(const MeshCounts& mesh);
// One draw's vertex outputs, setup triangles and bins (raster::Renderer).
std::uint64_t drawBytes(const MeshCounts& mesh, const FrameCounts& frame);

MemoryEstimate estimateMemory(std::span<const MeshCounts> meshes, const FrameCounts& frame);

// The counts of every object of `scene`, in order.
std::vector<MeshCounts> meshCounts(const Scene& scene);

// Physical memory, or the cgroup's memory.max when that is lower (a
// container's limit): bytes; 0 when neither can be read.
std::uint64_t physicalMemoryBytes();
// The default limit: three quarters of physicalMemoryBytes() (the rest is
// left to the OS, the page cache and the other processes of a CI machine),
// or 4 GiB when that cannot be read.
std::uint64_t defaultMaxMemory();

// A size as the command line gives it: a number, optionally with a decimal
// fraction, then an optional unit K, M, G or T (powers of 1024; "KiB",
// "MiB", ... and a trailing "B" are accepted too; no unit means bytes).
// Throws std::invalid_argument (the message quotes the text) on anything
// else, zero, or more than 2^62 bytes.
std::uint64_t parseMemorySize(std::string_view text);

// "1.5 GiB", "300 MiB", "12 KiB", "100 B": three significant digits.
std::string formatBytes(std::uint64_t bytes);

// Throws InputError when the estimate for drawing `scene` into `frame`
// exceeds `limitBytes`. The field is the scene's biggest part: "image" when
// the framebuffer, scratch and output outweigh the largest draw, else
// "objects[i]" of the largest draw. The message gives the estimate, its
// parts, and the limit (naming --max-memory).
void checkRenderMemory(const Scene& scene, const FrameCounts& frame, std::uint64_t limitBytes);

}  // namespace tessera::scenes
