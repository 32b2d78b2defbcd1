// The fast-math Phong shaders' deferred pass 2 (shading/math_tier.h) for the
// avx512 target: the same entries as fragment_kernels_avx512.cpp, over
// FastFragmentShaders, each run as its Fused twin (fusedTwin: this target
// has the FMA, shading/math_tier.h).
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
    using Fused = decltype(fusedTwin(*static_cast<const FS*>(fs)));
    const Fused fused = fusedTwin(*static_cast<const FS*>(fs));
    return shadeBuiltin<Fused, raster::kWideLanes, true, Avx512Fast>(job, scratch, &fused, fb);
  }
};
}  // namespace

const FastShadeKernelTable& fastShadeKernels() {
  static constexpr FastShadeKernelTable kTable{shadeKernelTable<Avx512Fast>(FastFragmentShaders{}), Contraction::Fused};
  return kTable;
}

}  // namespace tessera::shading::avx512
