// The fast-math Phong shaders' deferred pass 2 (shading/math_tier.h) for the
// sse4 target: the same entries as fragment_kernels_sse4.cpp, over
// FastFragmentShaders.
#include <cstdint>

#include "raster/kernel_targets.h"
#include "shading/builtin_shaders.h"

namespace tessera::shading::sse4 {
namespace {
struct Sse4Fast {
  template <class FS>
  TESSERA_SHADE_TARGET_SSE4 static std::uint64_t shade(const raster::TileJob& job, const raster::TileScratch& scratch,
                                    const void* fs, raster::Framebuffer& fb) {
    return shadeBuiltin<FS, raster::kLanes, false>(job, scratch, fs, fb);
  }
};
}  // namespace

const FastShadeKernelTable& fastShadeKernels() {
  static constexpr FastShadeKernelTable kTable{shadeKernelTable<Sse4Fast>(FastFragmentShaders{}), Contraction::Rounded};
  return kTable;
}

}  // namespace tessera::shading::sse4
