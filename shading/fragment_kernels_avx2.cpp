// The built-in fragment shaders' deferred pass 2 for the avx2 target.
#include <cstdint>

#include "raster/kernel_targets.h"
#include "shading/builtin_shaders.h"

namespace tessera::shading::avx2 {
namespace {
struct Avx2 {
  TESSERA_PASS2_PATH_ENTRIES(Avx2, TESSERA_PATH_TARGET_AVX2)
  template <class FS>
  TESSERA_TARGET_AVX2 static std::uint64_t shade(const raster::TileJob& job, const raster::TileScratch& scratch,
                                    const void* fs, raster::Framebuffer& fb) {
    return shadeBuiltin<FS, raster::kLanes, true, Avx2>(job, scratch, fs, fb);
  }
};
}  // namespace

const ShadeKernelTable& shadeKernels() {
  static constexpr ShadeKernelTable kTable = shadeKernelTable<Avx2>(BuiltinFragmentShaders{});
  return kTable;
}

}  // namespace tessera::shading::avx2
