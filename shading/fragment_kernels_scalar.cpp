// The built-in fragment shaders' deferred pass 2 for the scalar target.
// Compiled without auto-vectorization (shading/CMakeLists.txt).
#include "shading/builtin_shaders.h"

TESSERA_DEFINE_SHADE_KERNELS(scalar, TESSERA_TARGET_SCALAR, raster::kLanes)
