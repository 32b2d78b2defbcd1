// back_end_support.h — what the tests of the back end's stages share
// (cover_pass_test.cpp, shade_pass_test.cpp, tile_fast_paths_test.cpp,
// depth_bounds_test.cpp): a fragment shader that counts the packets it
// shades, and the comparison of two framebuffers byte for byte.
#pragma once

#include <cstdint>
#include <cstring>
#include <random>
#include <string>

#include <glm/vec4.hpp>
#include <gtest/gtest.h>

#include "raster/framebuffer.h"
#include "raster/lane_vec.h"
#include "raster/lanes.h"
#include "raster/setup.h"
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

// Sets up (into `chunk`, two varyings, no culling) a triangle whose corners
// lie within s of (cx, cy) in NDC, each with its own w in [0.5, 2] (a
// perspective triangle), depth and varyings in [0, 1], drawn from rng in a
// fixed order.
inline void addScatteredTriangle(std::mt19937& rng, float cx, float cy, float s, const raster::Viewport& viewport,
                                 std::uint32_t id, raster::SetupChunk& chunk) {
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f), depth01(0.0f, 1.0f), w(0.5f, 2.0f);
  float v[3][6];
  for (int k = 0; k < 3; ++k) {
    const float wk = w(rng), x = cx + s * unit(rng), y = cy + s * unit(rng);
    const float values[6] = {x * wk, y * wk, depth01(rng) * wk, wk, depth01(rng), depth01(rng)};
    std::memcpy(v[k], values, sizeof values);
  }
  raster::setupTriangle(v[0], v[1], v[2], 2, viewport, raster::CullMode::None, id, chunk);
}

// How many of the chunk's triangles face front and back.
struct FacingCounts {
  int front = 0, back = 0;
};
inline FacingCounts countFacings(const raster::SetupChunk& chunk) {
  FacingCounts c;
  for (const raster::SetupTriangle& t : chunk.triangles) (t.frontFacing ? c.front : c.back) += 1;
  return c;
}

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
