// lighting_kernels.h — the lighting equation over arrays of eye-space points,
// compiled once per instruction set: the application side of the flat paths
// (per-corner and per-face colours, flat_shader.h and flat_constant_shader.h)
// runs it in packets of the target's width instead of 8 baseline lanes or one
// point at a time.
//
// Inputs: eye-space positions and unit normals as structure-of-arrays
// (EyePoints), one material; output: one RGBA colour per point, written with
// a byte stride so the caller's vertex structs are filled in place.
// Identity: evaluateLighting is bit-identical per lane to its float
// instantiation at any width (lighting.h), so a point's colour does not depend
// on the target, the packet it lands in or its lane; the tail packet repeats
// the last point in its unused lanes, which are never stored.
// The entries are defined with raster/kernel_targets.h's target attributes in
// lighting_kernels_<target>.cpp, as the fragment kernels are.
// Does not: transform or normalize (the caller does, in scalar float, exactly
// as the per-vertex shaders do).
#pragma once

#include <array>
#include <cstddef>
#include <cstring>
#include <utility>

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "raster/isa.h"
#include "raster/lanes.h"
#include "raster/kernel_targets.h"
#include "shading/lighting.h"

namespace tessera::shading {

// count points: eye-space position (x, y, z) and unit normal (nx, ny, nz).
struct EyePoints {
  const float* x;
  const float* y;
  const float* z;
  const float* nx;
  const float* ny;
  const float* nz;
  std::size_t count;
};

// A batch of up to kCapacity points filled one at a time by the caller (the
// per-point transforms in scalar float), then lit by a kernel.
template <std::size_t kCapacity>
struct EyePointBatch {
  alignas(64) float x[kCapacity], y[kCapacity], z[kCapacity], nx[kCapacity], ny[kCapacity], nz[kCapacity];
  std::size_t count = 0;

  void add(const glm::vec3& position, const LaneVec3<float>& normal) {
    x[count] = position.x;
    y[count] = position.y;
    z[count] = position.z;
    nx[count] = normal.x;
    ny[count] = normal.y;
    nz[count] = normal.z;
    ++count;
  }
  EyePoints points() const { return {x, y, z, nx, ny, nz, count}; }
};

// Lights `points` with `material`, the normals negated when `negateNormals`
// (the back side of two-sided lighting), writing point i's colour as a
// glm::vec4 at out + i * outStride (bytes).
using LightPointsFn = void (*)(const PreparedLighting& lighting, const MaterialTerms& material, bool negateNormals,
                               const EyePoints& points, std::byte* out, std::size_t outStride);

// The entry for features kF on `isa`.
LightPointsFn lightPointsKernel(const LightingFeatures& features, raster::Isa isa);

// The portable body, N lanes per packet.
template <LightingFeatures kF, int N>
void lightPointsBody(const PreparedLighting& lighting, const MaterialTerms& material, bool negateNormals,
                     const EyePoints& points, std::byte* out, std::size_t outStride) {
  using L = raster::BasicFloatLanes<N>;
  auto load = [](const float* source, std::size_t first, std::size_t valid) {
    L lanes(0.0f);  // every lane is overwritten below; initialized for -Wmaybe-uninitialized
    if (valid == std::size_t(N)) {
      std::memcpy(&lanes.v, source + first, sizeof lanes.v);
    } else {
      for (std::size_t l = 0; l < std::size_t(N); ++l) lanes[int(l)] = source[first + (l < valid ? l : valid - 1)];
    }
    return lanes;
  };
  for (std::size_t first = 0; first < points.count; first += std::size_t(N)) {
    const std::size_t valid = points.count - first < std::size_t(N) ? points.count - first : std::size_t(N);
    const LaneVec3<L> posEye{load(points.x, first, valid), load(points.y, first, valid), load(points.z, first, valid)};
    LaneVec3<L> n{load(points.nx, first, valid), load(points.ny, first, valid), load(points.nz, first, valid)};
    if (negateNormals) n = -n;  // exact
    const LaneVec4<L> lit = evaluateLighting<kF, L>(lighting, material, posEye, n);
    for (std::size_t l = 0; l < valid; ++l) {
      const glm::vec4 colour(lit.x[int(l)], lit.y[int(l)], lit.z[int(l)], lit.w[int(l)]);
      std::memcpy(out + (first + l) * outStride, &colour, sizeof colour);
    }
  }
}

// Index of a feature set in the tables below (dispatchLightingFeatures' key).
inline constexpr int lightingFeaturesKey(const LightingFeatures& f) {
  return (f.hasSpecular ? 4 : 0) | (f.hasAttenuation ? 2 : 0) | (f.hasSpot ? 1 : 0);
}
inline constexpr LightingFeatures lightingFeaturesOfKey(int key) {
  return LightingFeatures{(key & 4) != 0, (key & 2) != 0, (key & 1) != 0};
}

using LightPointsTable = std::array<LightPointsFn, 8>;

// A target's table, entry k = lightPointsBody for lightingFeaturesOfKey(k).
// `Target` (one struct per lighting_kernels_<isa>.cpp) has a static member
// template `lightPoints<kKey>` that carries the target attribute, which
// must be written on the entry itself: the only line a target's file
// repeats (as shadeKernelTable does for pass 2, builtin_shaders.h).
template <class Target>
constexpr LightPointsTable lightPointsKernelTable() {
  return []<int... kKey>(std::integer_sequence<int, kKey...>) {
    return LightPointsTable{&Target::template lightPoints<kKey>...};
  }(std::make_integer_sequence<int, 8>{});
}

namespace scalar { const LightPointsTable& lightPointsKernels(); }
namespace sse4 { const LightPointsTable& lightPointsKernels(); }
namespace avx2 { const LightPointsTable& lightPointsKernels(); }
namespace avx512 { const LightPointsTable& lightPointsKernels(); }

}  // namespace tessera::shading
