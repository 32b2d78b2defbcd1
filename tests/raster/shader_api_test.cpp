// The shader API (raster/shader_api.h): a shader pair declared with
// raster::NoVaryings satisfies the concepts and draws like any other.
#include <cstdint>
#include <span>
#include <vector>

#include <gtest/gtest.h>

#include "raster/draw.h"
#include "tests/support/raster_harness.h"
#include "tests/support/reference_raster.h"
#include "tests/support/test_shaders.h"

namespace tessera::testing {
namespace {

using raster::Framebuffer;
using raster::Renderer;

// NoVaryings is the API's declared way to have no varyings; a shader pair
// using it must satisfy the concepts and draw like any other.
struct NoVaryingsFS {
  template <class F>
  using Varyings = raster::NoVaryings<F>;
  raster::LaneVec4<raster::FloatLanes> shadeFragments(const Varyings<raster::FloatLanes>&,
                                                      const raster::FragmentContext& ctx) const {
    return {raster::FloatLanes(float(ctx.primitiveId)), raster::FloatLanes(0), raster::FloatLanes(0),
            raster::FloatLanes(1)};
  }
};

// A template, so that the draw is discarded (not compiled) while the pair is
// rejected, and the test reports the defect instead of breaking the build.
template <class VS, class FS>
void expectDrawsWithoutVaryings() {
  constexpr bool pairOk = raster::ShaderPair<VS, FS>;
  EXPECT_TRUE(pairOk) << "raster::NoVaryings is rejected by VaryingsFamily (alignof an empty struct is 1, not "
                         "alignof(float))";
  if constexpr (pairOk) {
    const std::vector<typename VS::Vertex> vertices = {{{-1, -1, 0, 1}, {}}, {{1, -1, 0, 1}, {}}, {{0, 1, 0, 1}, {}}};
    const std::vector<std::uint32_t> indices = {0, 1, 2};
    Renderer renderer({.threads = 1});
    Framebuffer fb(16, 16);
    renderer.draw(fb, coverageState(), std::span<const typename VS::Vertex>(vertices),
                  std::span<const std::uint32_t>(indices), VS{}, FS{});
    FixedPoint p[3];
    for (int k = 0; k < 3; ++k) p[k] = fixedFromClip(vertices[k].posClip, 16, 16);
    EXPECT_EQ(countDifferences(maskOfAny(fb), referenceCoverage(p[0], p[1], p[2], 16, 16)), 0);
  }
}

TEST(ShaderApi, NoVaryingsSatisfiesTheConcepts) { expectDrawsWithoutVaryings<PassThroughVS<0>, NoVaryingsFS>(); }

}  // namespace
}  // namespace tessera::testing
