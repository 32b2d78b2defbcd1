// The fast-math Phong shaders' deferred pass 2 (shading/math_tier.h) for the
// avx512 target: the same entries as fragment_kernels_avx512.cpp, over
// FastFragmentShaders.
#include <cstdint>

#include "raster/kernel_targets.h"
#include "shading/builtin_shaders.h"

namespace tessera::shading::avx512 {
namespace {
struct Avx512Fast {
  TESSERA_PASS2_PATH_ENTRIES(Avx512Fast, TESSERA_PATH_TARGET_AVX512)
  template <class FS>
  TESSERA_TARGET_AVX512 static std::uint64_t shade(const raster::TileJob& job, const raster::TileScratch& scratch,
                                    const void* fs, raster::Framebuffer& fb) {
    return shadeBuiltin<FS, raster::kWideLanes, true, Avx512Fast>(job, scratch, fs, fb);
  }
};
}  // namespace

const FastShadeKernelTable& fastShadeKernels() {
  static constexpr FastShadeKernelTable kTable = shadeKernelTable<Avx512Fast>(FastFragmentShaders{});
  return kTable;
}

}  // namespace tessera::shading::avx512
