// The fast-math Phong shaders' deferred pass 2 (shading/math_tier.h) for the
// scalar target: the same entries as fragment_kernels_scalar.cpp, over
// FastFragmentShaders.
// Compiled without auto-vectorization (shading/CMakeLists.txt).
#include <cstdint>

#include "raster/kernel_targets.h"
#include "shading/builtin_shaders.h"

namespace tessera::shading::scalar {
namespace {
struct ScalarFast {
  template <class FS>
  TESSERA_SHADE_TARGET_SCALAR static std::uint64_t shade(const raster::TileJob& job, const raster::TileScratch& scratch,
                                    const void* fs, raster::Framebuffer& fb) {
    return shadeBuiltin<FS, raster::kLanes, false>(job, scratch, fs, fb);
  }
};
}  // namespace

const FastShadeKernelTable& fastShadeKernels() {
  static constexpr FastShadeKernelTable kTable{shadeKernelTable<ScalarFast>(FastFragmentShaders{}), Contraction::Rounded};
  return kTable;
}

}  // namespace tessera::shading::scalar
