// tile_kernels.cpp — the SIMD entries of the shader-independent kernels and
// the table the pipeline picks from. The scalar entry is in
// tile_kernels_scalar.cpp (compiled without auto-vectorization).
#include "raster/tile_kernels.h"

#include "raster/cover_pass.h"
#include "raster/kernel_targets.h"

namespace tessera::raster {

namespace scalar {
void coverDeferred(const TileJob& job, Framebuffer& fb, TileScratch& scratch, const TilePaths& paths);
}

namespace {

TESSERA_TARGET_SSE4 void coverDeferredSse4(const TileJob& job, Framebuffer& fb, TileScratch& scratch, const TilePaths& paths) {
  coverDeferredBody(job, fb, scratch, paths);
}
TESSERA_TARGET_AVX2 void coverDeferredAvx2(const TileJob& job, Framebuffer& fb, TileScratch& scratch, const TilePaths& paths) {
  coverDeferredBody(job, fb, scratch, paths);
}
TESSERA_TARGET_AVX512 void coverDeferredAvx512(const TileJob& job, Framebuffer& fb, TileScratch& scratch, const TilePaths& paths) {
  coverDeferredBody(job, fb, scratch, paths);
}

}  // namespace

CoverDeferredFn coverDeferredKernel(Isa isa) {
  switch (isa) {
    case Isa::Scalar: return &scalar::coverDeferred;
    case Isa::Sse4: return &coverDeferredSse4;
    case Isa::Avx2: return &coverDeferredAvx2;
    case Isa::Avx512: return &coverDeferredAvx512;
  }
  return &scalar::coverDeferred;
}

}  // namespace tessera::raster
