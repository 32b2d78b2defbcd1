// fragment_kernels.h — the built-in fragment shaders compiled once per
// instruction set (raster/tile_kernels.h explains the mechanism,
// shading/builtin_shaders.h builds the tables).
// A built-in shader's `shadeKernel(isa)` returns builtinShadeKernel<Self>(isa);
// the instantiations exist for exactly the shaders listed in
// shading/builtin_shaders.h (any other type fails to link).
#pragma once

#include "raster/isa.h"
#include "raster/tile_kernels.h"

namespace tessera::shading {

template <class FS>
raster::ShadeDeferredFn builtinShadeKernel(raster::Isa isa);

}  // namespace tessera::shading
