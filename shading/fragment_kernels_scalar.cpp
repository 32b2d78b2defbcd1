// The built-in fragment shaders' deferred pass 2 for the scalar target.
// Compiled without auto-vectorization (shading/CMakeLists.txt).
#include <cstdint>

#include "raster/kernel_targets.h"
#include "shading/builtin_shaders.h"

namespace tessera::shading::scalar {
namespace {
struct Scalar {
  template <class FS>
  TESSERA_SHADE_TARGET_SCALAR static std::uint64_t shade(const raster::TileJob& job, const raster::TileScratch& scratch,
                                    const void* fs, raster::Framebuffer& fb) {
    return shadeBuiltin<FS, raster::kLanes, false>(job, scratch, fs, fb);
  }
};
}  // namespace

const ShadeKernelTable& shadeKernels() {
  static constexpr ShadeKernelTable kTable = shadeKernelTable<Scalar>(BuiltinFragmentShaders{});
  return kTable;
}

}  // namespace tessera::shading::scalar
