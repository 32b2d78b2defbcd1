// fragment_kernels.cpp — builtinShadeKernel: the per-target table entry of
// a built-in fragment shader, instantiated for every shader in the two
// lists (BuiltinFragmentShaders, FastFragmentShaders).
#include "shading/fragment_kernels.h"

#include "shading/builtin_shaders.h"

namespace tessera::shading {

namespace {

// The target's fast table (fragment_kernels_fast_<target>.cpp).
const FastShadeKernelTable& fastShadeKernelTable(raster::Isa isa) {
  switch (isa) {
    case raster::Isa::Scalar: return scalar::fastShadeKernels();
    case raster::Isa::Sse4: return sse4::fastShadeKernels();
    case raster::Isa::Avx2: return avx2::fastShadeKernels();
    case raster::Isa::Avx512: return avx512::fastShadeKernels();
  }
  return scalar::fastShadeKernels();
}

// A fast-math shader's entry: its index in FastFragmentShaders, in the
// target's fast table.
template <std::size_t kIndex>
raster::ShadeDeferredFn fastShadeKernel(raster::Isa isa) {
  return fastShadeKernelTable(isa).entries[kIndex];
}

}  // namespace

Contraction fastTierContraction(raster::Isa isa) { return fastShadeKernelTable(isa).contraction; }

template <class FS>
raster::ShadeDeferredFn builtinShadeKernel(raster::Isa isa) {
  constexpr std::size_t fastIndex = typeListIndex<FS>(FastFragmentShaders{});
  if constexpr (fastIndex < kFastFragmentShaderCount) {
    return fastShadeKernel<fastIndex>(isa);
  } else {
    constexpr std::size_t index = typeListIndex<FS>(BuiltinFragmentShaders{});
    static_assert(index < kBuiltinFragmentShaderCount, "not a built-in fragment shader");
    switch (isa) {
      case raster::Isa::Scalar: return scalar::shadeKernels()[index];
      case raster::Isa::Sse4: return sse4::shadeKernels()[index];
      case raster::Isa::Avx2: return avx2::shadeKernels()[index];
      case raster::Isa::Avx512: return avx512::shadeKernels()[index];
    }
    return scalar::shadeKernels()[index];
  }
}

namespace {
template <class... FS>
constexpr std::array<raster::ShadeDeferredFn (*)(raster::Isa), sizeof...(FS)> instantiate(TypeList<FS...>) {
  return {&builtinShadeKernel<FS>...};
}
}  // namespace

// Odr-uses builtinShadeKernel<FS> for every built-in shader, so each is
// emitted here for the shader headers' declarations to link against.
[[maybe_unused]] extern const auto kBuiltinShadeKernelInstances = instantiate(BuiltinFragmentShaders{});
[[maybe_unused]] extern const auto kFastShadeKernelInstances = instantiate(FastFragmentShaders{});

}  // namespace tessera::shading
