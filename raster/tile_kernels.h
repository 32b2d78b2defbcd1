// tile_kernels.h — the per-instruction-set entry points of the back end and
// how the pipeline picks them (isa.h says why one body serves every target).
//
// A kernel entry is a function whose body is one of rasterize.h's portable
// bodies, declared with a GCC `target` attribute and `flatten`: everything it
// calls is inlined into it and compiled for that target, while the out-of-line
// copies of the same inline functions stay baseline code (so the linker can
// never hand an AVX-512 copy to the baseline path). The scalar entries live
// in a translation unit compiled without auto-vectorization.
//
// Shader-independent work (deferred pass 1: coverage, depth, the visible-pixel
// lists) has one entry per target here. Shader-dependent work (pass 2:
// interpolation, the fragment shader, the write) is compiled per shader: a
// fragment shader that is compiled per target (the built-in ones, see
// shading/fragment_kernels.h) provides
//   static raster::ShadeDeferredFn shadeKernel(raster::Isa isa);
// any other shader runs the portable instantiation of pass 2 compiled where
// Renderer::draw is instantiated, with the coverage still per target.
#pragma once

#include <concepts>
#include <cstdint>

#include "raster/isa.h"
#include "raster/rasterize.h"

// Target attributes of the kernel entries. No "fma": SSE4 has none, so FMA
// on wider targets alone would break bit identity (and -ffp-contract=off
// keeps the compiler from forming it where AVX-512F makes it available).
// Sanitizer builds leave out `flatten`: inlining every shader into each
// entry under ASan takes GCC more than ten minutes per file, and without it
// the entries call the same (baseline-compiled) code, so results are the same.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TESSERA_KERNEL_FLATTEN
#else
#define TESSERA_KERNEL_FLATTEN flatten
#endif
#define TESSERA_TARGET_SSE4 __attribute__((target("sse4.2,popcnt"), TESSERA_KERNEL_FLATTEN))
#define TESSERA_TARGET_AVX2 __attribute__((target("avx2,bmi,bmi2,lzcnt,popcnt,f16c"), TESSERA_KERNEL_FLATTEN))
#define TESSERA_TARGET_AVX512                                                                         \
  __attribute__((target("avx512f,avx512bw,avx512dq,avx512vl,avx2,bmi,bmi2,lzcnt,popcnt,f16c,"         \
                        "prefer-vector-width=512"),                                                   \
                 TESSERA_KERNEL_FLATTEN))
#define TESSERA_TARGET_SCALAR __attribute__((TESSERA_KERNEL_FLATTEN))

namespace tessera::raster {

// Deferred pass 1 (rasterize.h coverDeferredBody).
using CoverDeferredFn = void (*)(const TileJob& job, Framebuffer& fb, TileScratch& scratch);
CoverDeferredFn coverDeferredKernel(Isa isa);

// Deferred pass 2 for one fragment shader type; `fs` points to that shader.
using ShadeDeferredFn = std::uint64_t (*)(const TileJob& job, const TileScratch& scratch, const void* fs,
                                          Framebuffer& fb);

template <class FS>
concept CompiledPerIsa = requires(Isa isa) {
  { FS::shadeKernel(isa) } -> std::same_as<ShadeDeferredFn>;
};

// Pass 2 of FS compiled with the including translation unit's flags.
template <class FS>
std::uint64_t shadeDeferredPortable(const TileJob& job, const TileScratch& scratch, const void* fs, Framebuffer& fb) {
  return shadeDeferredBody<FS>(job, scratch, *static_cast<const FS*>(fs), fb);
}

template <class FS>
ShadeDeferredFn shadeDeferredKernel(Isa isa) {
  if constexpr (CompiledPerIsa<FS>) {
    return FS::shadeKernel(isa);
  } else {
    (void)isa;
    return &shadeDeferredPortable<FS>;
  }
}

}  // namespace tessera::raster
