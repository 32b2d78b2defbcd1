// The fast-math Phong shaders' deferred pass 2 (shading/math_tier.h) for the
// avx2 target: the same entries as fragment_kernels_avx2.cpp, over
// FastFragmentShaders, each run as its Fused twin (fusedTwin: this target
// has the FMA, shading/math_tier.h).
#include <cstdint>

#include "raster/kernel_targets.h"
#include "shading/builtin_shaders.h"

namespace tessera::shading::avx2 {
namespace {
struct Avx2Fast {
  TESSERA_PASS2_PATH_ENTRIES(Avx2Fast, TESSERA_PATH_TARGET_AVX2)
  template <class FS>
  TESSERA_TARGET_AVX2 static std::uint64_t shade(const raster::TileJob& job, const raster::TileScratch& scratch,
                                    const void* fs, raster::Framebuffer& fb) {
    using Fused = decltype(fusedTwin(*static_cast<const FS*>(fs)));
    const Fused fused = fusedTwin(*static_cast<const FS*>(fs));
    return shadeBuiltin<Fused, raster::kLanes, true, Avx2Fast>(job, scratch, &fused, fb);
  }
};
}  // namespace

const FastShadeKernelTable& fastShadeKernels() {
  static constexpr FastShadeKernelTable kTable{shadeKernelTable<Avx2Fast>(FastFragmentShaders{}), Contraction::Fused};
  return kTable;
}

}  // namespace tessera::shading::avx2
