// The lighting kernels (lighting_kernels.h) for the avx512 target.
#include <cstddef>

#include "shading/lighting_kernels.h"

namespace tessera::shading::avx512 {
namespace {
struct Avx512 {
  template <int kKey>
  TESSERA_TARGET_AVX512 static void lightPoints(const PreparedLighting& lighting, const MaterialTerms& material,
                                  bool negateNormals, const EyePoints& points, std::byte* out, std::size_t outStride) {
    lightPointsBody<lightingFeaturesOfKey(kKey), raster::kWideLanes>(lighting, material, negateNormals, points, out, outStride);
  }
};
}  // namespace

const LightPointsTable& lightPointsKernels() {
  static constexpr LightPointsTable kTable = lightPointsKernelTable<Avx512>();
  return kTable;
}

}  // namespace tessera::shading::avx512
