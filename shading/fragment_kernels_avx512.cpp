// The built-in fragment shaders' deferred pass 2 for the avx512 target.
#include "shading/builtin_shaders.h"

TESSERA_DEFINE_SHADE_KERNELS(avx512, TESSERA_TARGET_AVX512, raster::kWideLanes)
