// The lighting kernels (lighting_kernels.h) for the sse4 target.
#include <cstddef>

#include "shading/lighting_kernels.h"

namespace tessera::shading::sse4 {
namespace {
struct Sse4 {
  template <int kKey>
  TESSERA_TARGET_SSE4 static void lightPoints(const PreparedLighting& lighting, const MaterialTerms& material,
                                  bool negateNormals, const EyePoints& points, std::byte* out, std::size_t outStride) {
    lightPointsBody<lightingFeaturesOfKey(kKey), raster::kLanes>(lighting, material, negateNormals, points, out, outStride);
  }
};
}  // namespace

const LightPointsTable& lightPointsKernels() {
  static constexpr LightPointsTable kTable = lightPointsKernelTable<Sse4>();
  return kTable;
}

}  // namespace tessera::shading::sse4
