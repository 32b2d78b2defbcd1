// The lighting kernels (lighting_kernels.h) for the scalar target.
// Compiled without auto-vectorization (shading/CMakeLists.txt).
#include <cstddef>

#include "shading/lighting_kernels.h"

namespace tessera::shading::scalar {
namespace {
struct Scalar {
  template <int kKey>
  TESSERA_TARGET_SCALAR static void lightPoints(const PreparedLighting& lighting, const MaterialTerms& material,
                                  bool negateNormals, const EyePoints& points, std::byte* out, std::size_t outStride) {
    lightPointsBody<lightingFeaturesOfKey(kKey), raster::kLanes>(lighting, material, negateNormals, points, out, outStride);
  }
};
}  // namespace

const LightPointsTable& lightPointsKernels() {
  static constexpr LightPointsTable kTable = lightPointsKernelTable<Scalar>();
  return kTable;
}

}  // namespace tessera::shading::scalar
