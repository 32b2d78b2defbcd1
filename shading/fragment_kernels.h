// fragment_kernels.h — the built-in fragment shaders compiled once per
// instruction set (raster/tile_kernels.h explains the mechanism,
// shading/builtin_shaders.h builds the tables).
// A built-in shader's `shadeKernel(isa)` returns builtinShadeKernel<Self>(isa);
// the instantiations exist for exactly the shaders listed in
// shading/builtin_shaders.h (any other type fails to link).
#pragma once

#include "raster/isa.h"
#include "raster/tile_kernels.h"
#include "shading/math_tier.h"

namespace tessera::shading {

template <class FS>
raster::ShadeDeferredFn builtinShadeKernel(raster::Isa isa);

// How the fast tier's per-fragment lighting rounds on target isa in this
// build (shading/math_tier.h): Fused on AVX2 and AVX-512, Rounded on scalar
// and SSE4, and on AVX2 too in the sanitizer builds, which run the scalar
// table there. Fast-tier images are bit-identical across the targets of one
// contraction.
Contraction fastTierContraction(raster::Isa isa);

}  // namespace tessera::shading
