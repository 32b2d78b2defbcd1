// tile_kernels_scalar.cpp — the scalar entry of the shader-independent
// kernels. This file is compiled with -fno-tree-vectorize
// -fno-tree-slp-vectorize (raster/CMakeLists.txt): the reference path, one
// pixel per instruction.
#include "raster/tile_kernels.h"

#include "raster/cover_pass.h"
#include "raster/kernel_targets.h"

namespace tessera::raster::scalar {

TESSERA_TARGET_SCALAR void coverDeferred(const TileJob& job, Framebuffer& fb, TileScratch& scratch, const TilePaths& paths) {
  coverDeferredBody(job, fb, scratch, paths);
}

}  // namespace tessera::raster::scalar
