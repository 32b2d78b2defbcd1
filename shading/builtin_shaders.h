// builtin_shaders.h — the lists of fragment shader types that are compiled
// once per instruction set (fragment_kernels_*.cpp: the exact tier and the
// other built-ins; fragment_kernels_fast_*.cpp: the fast-math Phong
// shaders, in files of their own so each compiles in parallel with, and no
// slower than, the exact ones), and how a target's table of their deferred
// pass-2 kernels is built.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "raster/framebuffer.h"
#include "raster/shade_pass.h"
#include "raster/shader_api.h"
#include "raster/tile_job.h"
#include "raster/tile_kernels.h"
#include "shading/color_varyings.h"
#include "shading/flat_constant_shader.h"
#include "shading/lighting.h"
#include "shading/phong_shader.h"

namespace tessera::shading {

template <class... T>
struct TypeList {};

template <MathTier kMath, bool kTwoSided, LightingFeatures... kF>
using PhongShadersFor = TypeList<PhongFragmentShader<kF, kTwoSided, kMath>...>;

template <class... A, class... B, class... C, class... D>
TypeList<A..., B..., C..., D...> concatTypeLists(TypeList<A...>, TypeList<B...>, TypeList<C...>, TypeList<D...>);
template <class... A, class... B>
TypeList<A..., B...> concatTypeLists(TypeList<A...>, TypeList<B...>);

// Every LightingFeatures value dispatchLightingFeatures can produce.
#define TESSERA_ALL_LIGHTING_FEATURES                                                                        \
  LightingFeatures{false, false, false}, LightingFeatures{false, false, true},                              \
      LightingFeatures{false, true, false}, LightingFeatures{false, true, true},                            \
      LightingFeatures{true, false, false}, LightingFeatures{true, false, true},                            \
      LightingFeatures{true, true, false}, LightingFeatures{true, true, true}

using BuiltinFragmentShaders =
    decltype(concatTypeLists(PhongShadersFor<MathTier::Exact, false, TESSERA_ALL_LIGHTING_FEATURES>{},
                             PhongShadersFor<MathTier::Exact, true, TESSERA_ALL_LIGHTING_FEATURES>{},
                             TypeList<ColorFragmentShader<false>, ColorFragmentShader<true>>{},
                             TypeList<FlatConstantFragmentShader<false>, FlatConstantFragmentShader<true>>{}));
// The lighting features with a pow (lightingHasPow): the only ones whose
// arithmetic depends on the math tier. A set missing here that
// lightingHasPow accepts fails to compile (builtinShadeKernel's
// static_assert).
#define TESSERA_POW_LIGHTING_FEATURES                                                                        \
  LightingFeatures{false, false, true}, LightingFeatures{false, true, true},                                \
      LightingFeatures{true, false, false}, LightingFeatures{true, false, true},                            \
      LightingFeatures{true, true, false}, LightingFeatures{true, true, true}

// The fast tier's Phong shaders that differ from the exact ones: those with
// a pow (PhongFragmentShader::shadeKernel takes the exact kernel for the
// others, the same code).
using FastFragmentShaders =
    decltype(concatTypeLists(PhongShadersFor<MathTier::Fast, false, TESSERA_POW_LIGHTING_FEATURES>{},
                             PhongShadersFor<MathTier::Fast, true, TESSERA_POW_LIGHTING_FEATURES>{}));
#undef TESSERA_ALL_LIGHTING_FEATURES
#undef TESSERA_POW_LIGHTING_FEATURES

template <class... T>
constexpr std::size_t typeListSize(TypeList<T...>) {
  return sizeof...(T);
}
inline constexpr std::size_t kBuiltinFragmentShaderCount = typeListSize(BuiltinFragmentShaders{});
inline constexpr std::size_t kFastFragmentShaderCount = typeListSize(FastFragmentShaders{});

// Position of FS in the list.
template <class FS, class... T>
constexpr std::size_t typeListIndex(TypeList<T...>) {
  constexpr bool matches[] = {std::is_same_v<FS, T>...};
  for (std::size_t i = 0; i < sizeof...(T); ++i) {
    if (matches[i]) return i;
  }
  return sizeof...(T);
}

using ShadeKernelTable = std::array<raster::ShadeDeferredFn, kBuiltinFragmentShaderCount>;
// A target's fast-tier entries, and the contraction they were compiled with
// (shading/math_tier.h): Fused on AVX2 and AVX-512, Rounded elsewhere, and
// where a sanitizer build shares the scalar table
// (fragment_kernels_sanitizer_aliases.cpp).
struct FastShadeKernelTable {
  std::array<raster::ShadeDeferredFn, kFastFragmentShaderCount> entries;
  Contraction contraction;
};

// The Fused twin of a fast Phong shader (the same lighting pointer): what
// the AVX2 and AVX-512 fast entries run in place of the FastFragmentShaders
// type their table lists.
template <LightingFeatures kF, bool kTwoSided>
PhongFragmentShader<kF, kTwoSided, MathTier::Fast, Contraction::Fused> fusedTwin(
    const PhongFragmentShader<kF, kTwoSided, MathTier::Fast>& fs) {
  return {fs.lighting};
}

// Pass 2 of the built-in shader FS for one target: shadeDeferredBody at
// the target's packet width (kWideWidth for shaders that take 16 lanes,
// WideFragmentShader; 8 otherwise). Called from a per-target entry
// (fragment_kernels_<target>.cpp), which carries the target attribute and
// `flatten`, so this body and everything it calls is compiled for it.
// kFma: the target has the FMA, for the RGBA8 pack (raster/lanes.h).
// Paths: how pass 2 calls its paths (raster/shade_pass.h, Pass2Paths); the
// AVX2 and AVX-512 targets pass their own, with an entry per path.
template <class FS, int kWideWidth, bool kFma, class Paths = raster::Pass2Paths>
std::uint64_t shadeBuiltin(const raster::TileJob& job, const raster::TileScratch& scratch, const void* fs,
                           raster::Framebuffer& fb) {
  constexpr int kWidth = raster::WideFragmentShader<FS> ? kWideWidth : raster::kLanes;
  return raster::shadeDeferredBody<FS, kWidth, kFma, Paths>(job, scratch, *static_cast<const FS*>(fs), fb);
}

// The table of one target's entries, in BuiltinFragmentShaders' order:
// Target (one per fragment_kernels_<target>.cpp) has a static member
// template `shade<FS>` declared with the target's attribute. A template
// rather than a macro: the attribute must be written on the entry itself,
// which is the only line a target's file repeats.
template <class Target, class... FS>
constexpr std::array<raster::ShadeDeferredFn, sizeof...(FS)> shadeKernelTable(TypeList<FS...>) {
  return {&Target::template shade<FS>...};
}

namespace scalar { const ShadeKernelTable& shadeKernels(); }
namespace sse4 { const ShadeKernelTable& shadeKernels(); }
namespace avx2 { const ShadeKernelTable& shadeKernels(); }
namespace avx512 { const ShadeKernelTable& shadeKernels(); }
namespace scalar { const FastShadeKernelTable& fastShadeKernels(); }
namespace sse4 { const FastShadeKernelTable& fastShadeKernels(); }
namespace avx2 { const FastShadeKernelTable& fastShadeKernels(); }
namespace avx512 { const FastShadeKernelTable& fastShadeKernels(); }

}  // namespace tessera::shading
