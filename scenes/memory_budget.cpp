// memory_budget.cpp — the memory estimate and its limit; see memory_budget.h.
// The per-element sizes follow the arrays the pipeline holds
// (docs/memory.md; the table of what is counted: docs/robustness.md,
// "Memory limit"); where a size is a type's, sizeof is used so that the
// estimate follows the type.
#include "scenes/memory_budget.h"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "raster/bin.h"
#include "raster/renderer.h"
#include "raster/setup.h"
#include "scenes/scene.h"
#include "shading/draw_transforms.h"
#include "shading/flat_shader.h"

namespace tessera::scenes {
namespace {

constexpr std::uint64_t kIndexBytes = sizeof(std::uint32_t);
// The most varying floats any built-in shader interpolates: two-sided colour
// (front and back RGBA) is 8, Phong's eye position and normal 6, one-sided
// colour 4. The estimate takes the largest for every path.
constexpr std::uint64_t kMaxVaryingFloats = 8;
// raster::Renderer's vertex outputs: clip position (4 floats) plus the
// varyings, the snapped vertex and the guard-band flag. A draw holds those of
// one chunk's vertex range per worker, or of every vertex when the ranges
// overlap too much (raster/front_end.h): the estimate takes every vertex.
constexpr std::uint64_t kVertexOutputBytes = sizeof(float) * (4 + kMaxVaryingFloats) + sizeof(raster::SnappedVertex) + 1;
// A bin entry (a uint32 triangle index) per tile a triangle touches. Most
// triangles of a dense mesh touch one tile; 2 per triangle on average leaves
// room for those that straddle tile edges.
constexpr std::uint64_t kBinEntriesPerTriangle = 2;
// The pipeline's fixed chunk size: each chunk holds a binStart and a
// binCursor array of (tiles + 1) size_t; a draw holds one batch of chunks
// (tessera render uses the default batch).
constexpr std::uint64_t kTrianglesPerChunk = raster::kTrianglesPerChunk;
constexpr std::uint64_t kTrianglesPerBatch = std::uint64_t(raster::kDefaultChunksPerBatch) * kTrianglesPerChunk;
// TileScratch per worker: the owner plane (uint32 per tile pixel, rows
// rounded up to a power of two) plus the deferred pass's per-pixel state;
// about 20 B per tile pixel in all (docs/memory.md).
constexpr std::uint64_t kTileScratchBytesPerPixel = 20;

bool isFlat(shading::ShadingPath path) {
  return path == shading::ShadingPath::Flat || path == shading::ShadingPath::FlatConstant;
}

std::uint64_t roundUpToPowerOfTwo(std::uint64_t v) {
  std::uint64_t p = 1;
  while (p < v) p <<= 1;
  return p;
}

}  // namespace

std::uint64_t meshBytes(const MeshCounts& mesh) {
  return mesh.vertices * 2 * sizeof(glm::vec3) + mesh.triangles * 3 * kIndexBytes;
}

std::uint64_t preparedBytes(const MeshCounts& mesh) {
  // The interleaved vertices and the validated indices' range per chunk.
  std::uint64_t bytes = mesh.vertices * sizeof(shading::LitVertex) +
                        (mesh.triangles + kTrianglesPerChunk - 1) / kTrianglesPerChunk * sizeof(raster::IndexRange);
  if (isFlat(mesh.path)) {
    // Per triangle: its face normal, three lit corners' colours (flat;
    // two-sided, the larger), a front and a back colour (flat_constant).
    bytes += mesh.triangles * (sizeof(glm::vec3) + 3 * sizeof(shading::TwoSidedColorVaryings<float>) +
                               2 * sizeof(glm::vec4));
  }
  return bytes;
}

std::uint64_t drawBytes(const MeshCounts& mesh, const FrameCounts& frame) {
  const std::uint64_t drawnVertices = mesh.vertices;  // every path draws the shared vertices
  const std::uint64_t tileSize = std::uint64_t(std::max(frame.tileSize, 1));
  const std::uint64_t tiles = ((std::uint64_t(frame.width) + tileSize - 1) / tileSize) *
                              ((std::uint64_t(frame.height) + tileSize - 1) / tileSize);
  // One batch's triangles, every one counted as rasterized: culling is not
  // known before the draw, and a clipped triangle may become several.
  const std::uint64_t batchTriangles = std::min(mesh.triangles, kTrianglesPerBatch);
  const std::uint64_t chunks = (batchTriangles + kTrianglesPerChunk - 1) / kTrianglesPerChunk;
  const std::uint64_t perTriangle =
      sizeof(raster::SetupTriangle) + 3 * kMaxVaryingFloats * sizeof(float) + kBinEntriesPerTriangle * kIndexBytes;
  return drawnVertices * kVertexOutputBytes + batchTriangles * perTriangle + chunks * 2 * (tiles + 1) * sizeof(std::size_t);
}

MemoryEstimate estimateMemory(std::span<const MeshCounts> meshes, const FrameCounts& frame) {
  MemoryEstimate e;
  for (const MeshCounts& m : meshes) {
    e.meshes += meshBytes(m);
    e.prepared += preparedBytes(m);
    e.frontEnd = std::max(e.frontEnd, drawBytes(m, frame));
  }
  const std::uint64_t pixels = std::uint64_t(frame.width) * std::uint64_t(frame.height);
  // raster::Framebuffer: RGBA float colour and float depth; uint32 IDs on request.
  e.framebuffer = pixels * (sizeof(glm::vec4) + sizeof(float) + (frame.primitiveIds ? kIndexBytes : 0));
  const std::uint64_t tileSize = std::uint64_t(std::max(frame.tileSize, 1));
  e.scratch = std::uint64_t(std::max(frame.threads, 1)) * roundUpToPowerOfTwo(tileSize) * tileSize *
              kTileScratchBytesPerPixel;
  // PNG: the 8-bit RGBA bytes and the encoded file in memory (at most about
  // the raw size: zlib's stored blocks add 5 bytes per 64 KiB). EXR/TIFF: a
  // float RGBA copy OpenImageIO may convert into. IDs: a uint32 copy.
  e.output = pixels * (frame.floatImage ? sizeof(glm::vec4) : 2 * 4) + (frame.primitiveIds ? pixels * kIndexBytes : 0);
  e.process = kProcessBaseBytes;
  return e;
}

std::vector<MeshCounts> meshCounts(const Scene& scene) {
  std::vector<MeshCounts> counts;
  counts.reserve(scene.objects.size());
  for (const SceneObject& object : scene.objects) {
    counts.push_back({object.mesh.positions.size(), object.mesh.indices.size() / 3, object.surface.path});
  }
  return counts;
}

std::uint64_t physicalMemoryBytes() {
  std::uint64_t bytes = 0;
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long pageSize = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && pageSize > 0) bytes = std::uint64_t(pages) * std::uint64_t(pageSize);
  // cgroup v2: "max" or a byte count; a container's limit below the machine's.
  std::ifstream cgroup("/sys/fs/cgroup/memory.max");
  std::uint64_t limit = 0;
  if (cgroup >> limit && limit > 0) bytes = bytes == 0 ? limit : std::min(bytes, limit);
  return bytes;
}

std::uint64_t defaultMaxMemory() {
  const std::uint64_t physical = physicalMemoryBytes();
  return physical == 0 ? std::uint64_t(4) << 30 : physical / 4 * 3;
}

std::uint64_t parseMemorySize(std::string_view text) {
  const auto bad = [&](const std::string& why) {
    return std::invalid_argument("'" + std::string(text) + "' is not a memory size (" + why +
                                 "; e.g. 512M, 2G, 1.5G or a byte count)");
  };
  double number = 0;
  const char* const end = text.data() + text.size();
  const auto [rest, ec] = std::from_chars(text.data(), end, number, std::chars_format::fixed);
  if (ec != std::errc() || text.empty() || text.front() == '-' || text.front() == '+') throw bad("no number");
  std::string unit(rest, end);
  if (unit.size() > 1 && unit.back() == 'B') unit.pop_back();  // "MB", "MiB", "B"
  if (unit.size() == 2 && unit.back() == 'i') unit.pop_back();  // "Mi"
  int shift = 0;
  if (unit.empty() || unit == "B") {
    shift = 0;
  } else if (unit.size() == 1 && std::string_view("KkMGT").find(unit[0]) != std::string_view::npos) {
    shift = unit[0] == 'K' || unit[0] == 'k' ? 10 : unit[0] == 'M' ? 20 : unit[0] == 'G' ? 30 : 40;
  } else {
    throw bad("unknown unit '" + std::string(rest, end) + "'");
  }
  const double bytes = std::ldexp(number, shift);
  // 2^62: far above any machine, and the sum of estimates stays inside uint64.
  if (!(bytes >= 1.0) || bytes > std::ldexp(1.0, 62)) throw bad("must be at least 1 byte and at most 2^62");
  return std::uint64_t(bytes);
}

std::string formatBytes(std::uint64_t bytes) {
  static constexpr const char* kUnits[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  double value = double(bytes);
  int unit = 0;
  while (value >= 1024.0 && unit < 6) {
    value /= 1024.0;
    ++unit;
  }
  char buffer[32];
  if (unit == 0) {
    std::snprintf(buffer, sizeof buffer, "%llu B", static_cast<unsigned long long>(bytes));
  } else {
    std::snprintf(buffer, sizeof buffer, "%.3g %s", value, kUnits[unit]);
  }
  return buffer;
}

void checkRenderMemory(const Scene& scene, const FrameCounts& frame, std::uint64_t limitBytes) {
  const std::vector<MeshCounts> counts = meshCounts(scene);
  const MemoryEstimate e = estimateMemory(counts, frame);
  if (e.total() <= limitBytes) return;
  std::string field = "image";
  std::string what = std::to_string(frame.width) + "x" + std::to_string(frame.height) + " pixels";
  const std::uint64_t image = e.framebuffer + e.scratch + e.output;
  if (image < e.frontEnd || image < e.objects()) {
    // The objects weigh more: name the largest draw.
    std::size_t largest = 0;
    for (std::size_t i = 1; i < counts.size(); ++i) {
      if (meshBytes(counts[i]) + preparedBytes(counts[i]) + drawBytes(counts[i], frame) >
          meshBytes(counts[largest]) + preparedBytes(counts[largest]) + drawBytes(counts[largest], frame)) {
        largest = i;
      }
    }
    field = "objects[" + std::to_string(largest) + "]";
    what = std::to_string(counts.size()) + " object(s), the largest with " +
           std::to_string(counts[largest].vertices) + " vertices and " + std::to_string(counts[largest].triangles) +
           " triangles, at " + what;
  }
  throw InputError(scene.file.empty() ? "(built-in scene)" : scene.file.string(), field,
                   "rendering " + what + " needs about " + formatBytes(e.total()) + " (meshes " +
                       formatBytes(e.objects()) + ", largest draw " + formatBytes(e.frontEnd) + ", framebuffer " +
                       formatBytes(e.framebuffer) + ", tile scratch " + formatBytes(e.scratch) + ", output " +
                       formatBytes(e.output) + ", process " + formatBytes(e.process) +
                       "), more than the memory limit of " + formatBytes(limitBytes) + " (--max-memory)");
}

}  // namespace tessera::scenes
