// The lighting kernels (lighting_kernels.h) for the avx2 target.
#include "shading/lighting_kernels.h"

TESSERA_DEFINE_LIGHTING_KERNELS(avx2, TESSERA_TARGET_AVX2, raster::kLanes)
