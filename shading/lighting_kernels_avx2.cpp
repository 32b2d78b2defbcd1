// The lighting kernels (lighting_kernels.h) for the avx2 target.
#include <cstddef>

#include "shading/lighting_kernels.h"

namespace tessera::shading::avx2 {
namespace {
struct Avx2 {
  template <int kKey>
  TESSERA_TARGET_AVX2 static void lightPoints(const PreparedLighting& lighting, const MaterialTerms& material,
                                  bool negateNormals, const EyePoints& points, std::byte* out, std::size_t outStride) {
    lightPointsBody<lightingFeaturesOfKey(kKey), raster::kLanes>(lighting, material, negateNormals, points, out, outStride);
  }
};
}  // namespace

const LightPointsTable& lightPointsKernels() {
  static constexpr LightPointsTable kTable = lightPointsKernelTable<Avx2>();
  return kTable;
}

}  // namespace tessera::shading::avx2
