// The built-in fragment shaders' deferred pass 2 for the avx2 target.
#include "shading/builtin_shaders.h"

TESSERA_DEFINE_SHADE_KERNELS(avx2, TESSERA_TARGET_AVX2, raster::kLanes)
