// tile_kernels.h — the per-instruction-set entries of the back end and how
// the pipeline picks them (isa.h says why one body serves every target;
// kernel_targets.h how an entry is compiled for its target).
//
// Shader-independent work (deferred pass 1, cover_pass.h: coverage, depth,
// the owner of every pixel) has one entry per target here. Shader-dependent
// work (pass 2, shade_pass.h: interpolation, the fragment shader, the write)
// is compiled per shader: a fragment shader that is compiled per target (the
// built-in ones, see shading/fragment_kernels.h) provides
//   static raster::ShadeDeferredFn shadeKernel(raster::Isa isa);
// any other shader runs the portable instantiation of pass 2 compiled where
// Renderer::draw is instantiated (shade_pass.h shadeDeferredKernel), with
// the coverage still per target.
#pragma once

#include <concepts>
#include <cstdint>

#include "raster/framebuffer.h"
#include "raster/isa.h"
#include "raster/tile_job.h"

namespace tessera::raster {

// Deferred pass 1 (cover_pass.h coverDeferredBody); the pipeline passes
// kEveryTilePath.
using CoverDeferredFn = void (*)(const TileJob& job, Framebuffer& fb, TileScratch& scratch, const TilePaths& paths);
CoverDeferredFn coverDeferredKernel(Isa isa);

// Deferred pass 2 for one fragment shader type; `fs` points to that shader.
using ShadeDeferredFn = std::uint64_t (*)(const TileJob& job, const TileScratch& scratch, const void* fs,
                                          Framebuffer& fb);

template <class FS>
concept CompiledPerIsa = requires(Isa isa) {
  { FS::shadeKernel(isa) } -> std::same_as<ShadeDeferredFn>;
};

}  // namespace tessera::raster
