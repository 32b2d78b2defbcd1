// builtin_shaders.h — the list of fragment shader types that are compiled
// once per instruction set (fragment_kernels_*.cpp), and the per-target
// tables of their deferred pass-2 kernels.
#pragma once

#include <array>
#include <cstddef>
#include <type_traits>

#include "raster/tile_kernels.h"
#include "shading/color_varyings.h"
#include "shading/flat_constant_shader.h"
#include "shading/lighting.h"
#include "shading/phong_shader.h"

namespace tessera::shading {

template <class... T>
struct TypeList {};

template <bool kTwoSided, LightingFeatures... kF>
using PhongShadersFor = TypeList<PhongFragmentShader<kF, kTwoSided>...>;

template <class... A, class... B, class... C, class... D>
TypeList<A..., B..., C..., D...> concatTypeLists(TypeList<A...>, TypeList<B...>, TypeList<C...>, TypeList<D...>);

// Every LightingFeatures value dispatchLightingFeatures can produce.
#define TESSERA_ALL_LIGHTING_FEATURES                                                                        \
  LightingFeatures{false, false, false}, LightingFeatures{false, false, true},                              \
      LightingFeatures{false, true, false}, LightingFeatures{false, true, true},                            \
      LightingFeatures{true, false, false}, LightingFeatures{true, false, true},                            \
      LightingFeatures{true, true, false}, LightingFeatures{true, true, true}

using BuiltinFragmentShaders =
    decltype(concatTypeLists(PhongShadersFor<false, TESSERA_ALL_LIGHTING_FEATURES>{},
                             PhongShadersFor<true, TESSERA_ALL_LIGHTING_FEATURES>{},
                             TypeList<ColorFragmentShader<false>, ColorFragmentShader<true>>{},
                             TypeList<FlatConstantFragmentShader<false>, FlatConstantFragmentShader<true>>{}));
#undef TESSERA_ALL_LIGHTING_FEATURES

template <class... T>
constexpr std::size_t typeListSize(TypeList<T...>) {
  return sizeof...(T);
}
inline constexpr std::size_t kBuiltinFragmentShaderCount = typeListSize(BuiltinFragmentShaders{});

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

// Defines `const ShadeKernelTable& shadeKernels()` in namespace NS whose
// entries run the portable pass-2 body under the target attribute TARGET.
#define TESSERA_DEFINE_SHADE_KERNELS(NS, TARGET, WIDTH)                                                    \
  namespace tessera::shading::NS {                                                                         \
  namespace {                                                                                              \
  template <class FS>                                                                                      \
  TARGET std::uint64_t shade(const raster::TileJob& job, const raster::TileScratch& scratch, const void* fs, \
                             raster::Framebuffer& fb) {                                                    \
    constexpr int kWidth = raster::WideFragmentShader<FS> ? (WIDTH) : raster::kLanes;                      \
    return raster::shadeDeferredBody<FS, kWidth>(job, scratch, *static_cast<const FS*>(fs), fb);           \
  }                                                                                                        \
  template <class... FS>                                                                                   \
  constexpr ShadeKernelTable table(TypeList<FS...>) {                                                      \
    return {&shade<FS>...};                                                                                \
  }                                                                                                        \
  }                                                                                                        \
  const ShadeKernelTable& shadeKernels() {                                                                 \
    static constexpr ShadeKernelTable kTable = table(BuiltinFragmentShaders{});                            \
    return kTable;                                                                                         \
  }                                                                                                        \
  }

namespace scalar { const ShadeKernelTable& shadeKernels(); }
namespace sse4 { const ShadeKernelTable& shadeKernels(); }
namespace avx2 { const ShadeKernelTable& shadeKernels(); }
namespace avx512 { const ShadeKernelTable& shadeKernels(); }

}  // namespace tessera::shading
