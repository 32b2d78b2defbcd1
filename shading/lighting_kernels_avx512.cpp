// The lighting kernels (lighting_kernels.h) for the avx512 target.
#include "shading/lighting_kernels.h"

TESSERA_DEFINE_LIGHTING_KERNELS(avx512, TESSERA_TARGET_AVX512, raster::kWideLanes)
