// The built-in fragment shaders' deferred pass 2 for the avx512 target.
#include <cstdint>

#include "raster/kernel_targets.h"
#include "shading/builtin_shaders.h"

namespace tessera::shading::avx512 {
namespace {
struct Avx512 {
  TESSERA_PASS2_PATH_ENTRIES(Avx512, TESSERA_PATH_TARGET_AVX512)
  template <class FS>
  TESSERA_TARGET_AVX512 static std::uint64_t shade(const raster::TileJob& job, const raster::TileScratch& scratch,
                                    const void* fs, raster::Framebuffer& fb) {
    return shadeBuiltin<FS, raster::kWideLanes, true, Avx512>(job, scratch, fs, fb);
  }
};
}  // namespace

const ShadeKernelTable& shadeKernels() {
  static constexpr ShadeKernelTable kTable = shadeKernelTable<Avx512>(BuiltinFragmentShaders{});
  return kTable;
}

}  // namespace tessera::shading::avx512
