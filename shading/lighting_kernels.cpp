// lighting_kernels.cpp — lightPointsKernel: the per-target table entry.
#include "shading/lighting_kernels.h"

namespace tessera::shading {

LightPointsFn lightPointsKernel(const LightingFeatures& features, raster::Isa isa) {
  const int key = lightingFeaturesKey(features);
  switch (isa) {
    case raster::Isa::Scalar: return scalar::lightPointsKernels()[key];
    case raster::Isa::Sse4: return sse4::lightPointsKernels()[key];
    case raster::Isa::Avx2: return avx2::lightPointsKernels()[key];
    case raster::Isa::Avx512: return avx512::lightPointsKernels()[key];
  }
  return scalar::lightPointsKernels()[key];
}

}  // namespace tessera::shading
