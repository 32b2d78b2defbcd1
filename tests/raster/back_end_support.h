// back_end_support.h — what the tests of the back end's stages share
// (cover_pass_test.cpp, shade_pass_test.cpp, tile_fast_paths_test.cpp,
// depth_bounds_test.cpp): a fragment shader that counts the packets it
// shades, and the comparison of two framebuffers byte for byte.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>

#include <glm/vec4.hpp>
#include <gtest/gtest.h>

#include "raster/framebuffer.h"
#include "raster/lane_vec.h"
#include "raster/lanes.h"
#include "raster/shader_api.h"
#include "tests/support/test_shaders.h"

namespace tessera::testing {

// Colour from the two varyings and the facing only, so the deferred pass 2
// may shade several small triangles in one packet when kMix
// (shader_api.h kPacketsMayMixTriangles). Counts the packets it shades.
template <bool kMix>
struct AttrFacingFS {
  template <class F>
  using Varyings = AttrVaryingsOf<2>::Type<F>;
  static constexpr bool kPacketsMayMixTriangles = kMix;
  std::uint64_t* packets = nullptr;

  template <int N>
  raster::LaneVec4<raster::BasicFloatLanes<N>> shadeFragments(const Varyings<raster::BasicFloatLanes<N>>& in,
                                                              const raster::BasicFragmentContext<N>& ctx) const {
    using L = raster::BasicFloatLanes<N>;
    ++*packets;
    return {in.attr[0], in.attr[1], L(ctx.frontFacing ? 1.0f : 0.5f), in.attr[0] * in.attr[1]};
  }
};

// The colour plane (float or RGBA8), depth and primitive-ID bytes of two
// framebuffers are the same.
inline void expectSameBytes(const raster::Framebuffer& a, const raster::Framebuffer& b, const std::string& label) {
  if (a.colorPlane() == raster::ColorPlane::Float) {
    EXPECT_EQ(std::memcmp(a.colors().data(), b.colors().data(), a.colors().size() * sizeof(glm::vec4)), 0) << label;
  } else {
    EXPECT_EQ(a.rgba8Pixels(), b.rgba8Pixels()) << label;
  }
  EXPECT_EQ(std::memcmp(a.depths().data(), b.depths().data(), a.depths().size() * sizeof(float)), 0) << label;
  EXPECT_EQ(a.primitiveIds(), b.primitiveIds()) << label;
}

}  // namespace tessera::testing
