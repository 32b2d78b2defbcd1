// The built-in fragment shaders' deferred pass 2 for the sse4 target.
#include <cstdint>

#include "raster/kernel_targets.h"
#include "shading/builtin_shaders.h"

namespace tessera::shading::sse4 {
namespace {
struct Sse4 {
  template <class FS>
  TESSERA_SHADE_TARGET_SSE4 static std::uint64_t shade(const raster::TileJob& job, const raster::TileScratch& scratch,
                                    const void* fs, raster::Framebuffer& fb) {
    return shadeBuiltin<FS, raster::kLanes, false>(job, scratch, fs, fb);
  }
};
}  // namespace

const ShadeKernelTable& shadeKernels() {
  static constexpr ShadeKernelTable kTable = shadeKernelTable<Sse4>(BuiltinFragmentShaders{});
  return kTable;
}

}  // namespace tessera::shading::sse4
