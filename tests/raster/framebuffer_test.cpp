// The framebuffer (raster/framebuffer.h): the RGBA8 colour plane holds the
// quantized float plane, the sizes it accepts, and its widest row.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "raster/draw.h"
#include "raster/isa.h"
#include "tests/raster/random_scene.h"
#include "tests/support/raster_harness.h"
#include "tests/support/reference_raster.h"
#include "tests/support/test_shaders.h"

namespace tessera::testing {
namespace {

using raster::Framebuffer;
using raster::Renderer;

// ColorPlane::Unorm8: a draw stores quantizeUnorm8 of what the float plane
// would hold, pixel for pixel, on every instruction set, with depth and IDs
// unchanged, after an eager or a deferred clear. Varyings in [-0.5, 1.5]
// (the shader's blue and alpha) exercise the clamp at both ends.
TEST(ColorPlaneUnorm8, HoldsTheQuantizedFloatPlaneOnEveryInstructionSet) {
  const int w = 203, h = 149;
  std::vector<AttrVertex<2>> vertices = randomScene(600, 17);
  for (AttrVertex<2>& v : vertices) {
    for (float& a : v.attr) a = 2.0f * a - 0.5f;
  }
  raster::RasterState state;
  state.cull = raster::CullMode::None;
  state.depth = {.test = true, .func = raster::DepthFunc::Less, .write = true};
  const glm::vec4 background(0.1f, 0.5f, 0.9f, 1.0f);
  for (raster::Isa isa : raster::kAllIsas) {
    if (!raster::cpuSupports(isa)) continue;
    for (bool deferred : {false, true}) {
      const std::string label = std::string(raster::isaName(isa)) + (deferred ? " deferred clear" : " eager clear");
      Renderer renderer({.threads = 2, .tileSize = 32, .isa = isa});
      Framebuffer floats(w, h), bytes(w, h, raster::PrimitiveIdPlane::Yes, raster::ColorPlane::Unorm8);
      ASSERT_TRUE(bytes.colors().empty());
      for (Framebuffer* fb : {&floats, &bytes}) {
        if (deferred) {
          renderer.clearAtNextDraw(*fb, background, 1.0f);
        } else {
          renderer.clear(*fb, background, 1.0f);
        }
        drawList<2>(renderer, *fb, state, vertices, IdColourFS<2>{});
      }
      int clamped = 0, cleared = 0;
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          const glm::vec4 c = floats.color(x, y);
          ASSERT_EQ(bytes.rgba8(x, y), raster::packUnorm8(c)) << label << " at " << x << "," << y;
          clamped += c.b == 0.0f || c.b == 1.0f;
          cleared += floats.primitiveId(x, y) == raster::kNoPrimitive;
        }
      }
      EXPECT_EQ(std::memcmp(floats.depths().data(), bytes.depths().data(), sizeof(float) * w * h), 0) << label;
      EXPECT_EQ(floats.primitiveIds(), bytes.primitiveIds()) << label;
      EXPECT_GT(clamped, w * h / 20) << label;
      EXPECT_GT(cleared, 0) << label;
    }
  }
  // The cleared pixels' bytes, by hand: alpha 255; blue 229 (0.9f is
  // 0.89999998, 229.49999 rounds down); green 128 (127.5, the one exact tie,
  // up); red 26 (0.1f is 0.10000000149, 25.5000004 rounds up).
  EXPECT_EQ(raster::packUnorm8(background), 0xFFE5801Au);
}

TEST(Framebuffer, RejectsSizesOutsideOneTo16384) {
  EXPECT_THROW(Framebuffer(0, 10), std::invalid_argument);
  EXPECT_THROW(Framebuffer(10, 0), std::invalid_argument);
  EXPECT_THROW(Framebuffer(-4, 10), std::invalid_argument);
  EXPECT_THROW(Framebuffer(16385, 1), std::invalid_argument);
  EXPECT_THROW(Framebuffer(1, 16385), std::invalid_argument);
  EXPECT_NO_THROW(Framebuffer(16384, 1));
  EXPECT_NO_THROW(Framebuffer(1, 16384));
}

// The largest framebuffer edge with the guard band: a triangle far outside
// still rasterizes exactly (no fixed-point overflow) along a 16384-px row.
TEST(Framebuffer, WidestRowRasterizesExactly) {
  const int w = 16384, h = 1;
  Renderer renderer({.threads = 2});
  Framebuffer fb(w, h);
  // Edge through window x = 12345.5 (a pixel centre, left edge: covered) and
  // vertices far in the guard band.
  const std::vector<AttrVertex<1>> vertices = {{clipFromWindow({12345.5, -1e4}, w, h), {0}},
                                               {clipFromWindow({3e4, 0.5}, w, h), {0}},
                                               {clipFromWindow({12345.5, 1e4}, w, h), {0}}};
  drawList<1>(renderer, fb, coverageState(), vertices, IdColourFS<1>{});
  FixedPoint p[3];
  for (int k = 0; k < 3; ++k) p[k] = fixedFromClip(vertices[k].posClip, w, h);
  EXPECT_EQ(countDifferences(maskOfAny(fb), referenceCoverage(p[0], p[1], p[2], w, h)), 0);
  EXPECT_EQ(fb.primitiveId(12344, 0), raster::kNoPrimitive);
  EXPECT_EQ(fb.primitiveId(12345, 0), 0u);
  EXPECT_EQ(fb.primitiveId(16383, 0), 0u);
}

}  // namespace
}  // namespace tessera::testing
