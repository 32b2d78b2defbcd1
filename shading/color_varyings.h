// color_varyings.h — the varyings of the paths that light per vertex (flat
// and Gouraud): an interpolated, unclamped RGBA colour, plus a back colour
// when lighting is two-sided; and their fragment stage, which outputs the
// colour (the lecture's `gl_FragColor = color;`).
// Does not: light anything (the colours arrive lit).
#pragma once

#include <type_traits>

#include "raster/lane_vec.h"
#include "raster/lanes.h"
#include "raster/shader_api.h"
#include "shading/fragment_kernels.h"

namespace tessera::shading {

// The lecture's `varying vec4 color`, interpolated unclamped.
template <class F>
struct ColorVaryings {
  raster::LaneVec4<F> color;
};

// Two-sided: OpenGL's front and back colours, both interpolated; the
// fragment stage picks one by facing (GL_LIGHT_MODEL_TWO_SIDE).
template <class F>
struct TwoSidedColorVaryings {
  raster::LaneVec4<F> front;
  raster::LaneVec4<F> back;
};

template <bool kTwoSided, class F>
using ColorVaryingsFor = std::conditional_t<kTwoSided, TwoSidedColorVaryings<F>, ColorVaryings<F>>;

template <bool kTwoSided>
struct ColorFragmentShader {
  template <class F>
  using Varyings = ColorVaryingsFor<kTwoSided, F>;

  // Compiled once per instruction set (shading/fragment_kernels.h).
  static raster::ShadeDeferredFn shadeKernel(raster::Isa isa) { return builtinShadeKernel<ColorFragmentShader>(isa); }
  // Per lane a function of its varyings and the facing only: small
  // triangles may share packets (raster/shader_api.h).
  static constexpr bool kPacketsMayMixTriangles = true;



  // Any packet width N (raster/shader_api.h: WideFragmentShader).
  template <int N>
  raster::LaneVec4<raster::BasicFloatLanes<N>> shadeFragments(const Varyings<raster::BasicFloatLanes<N>>& in,
                                                              const raster::BasicFragmentContext<N>& ctx) const {
    if constexpr (kTwoSided) {
      return ctx.frontFacing ? in.front : in.back;
    } else {
      (void)ctx;
      return in.color;
    }
  }
};

}  // namespace tessera::shading
