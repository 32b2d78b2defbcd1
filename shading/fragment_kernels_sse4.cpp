// The built-in fragment shaders' deferred pass 2 for the sse4 target.
#include "shading/builtin_shaders.h"

TESSERA_DEFINE_SHADE_KERNELS(sse4, TESSERA_TARGET_SSE4, raster::kLanes)
