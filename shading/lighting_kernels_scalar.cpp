// The lighting kernels (lighting_kernels.h) for the scalar target.
// Compiled without auto-vectorization (shading/CMakeLists.txt).
#include "shading/lighting_kernels.h"

TESSERA_DEFINE_LIGHTING_KERNELS(scalar, TESSERA_TARGET_SCALAR, raster::kLanes)
