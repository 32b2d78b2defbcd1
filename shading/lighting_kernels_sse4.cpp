// The lighting kernels (lighting_kernels.h) for the sse4 target.
#include "shading/lighting_kernels.h"

TESSERA_DEFINE_LIGHTING_KERNELS(sse4, TESSERA_TARGET_SSE4, raster::kLanes)
