// Depth conventions (raster/depth_convention.h, ClipDepthRange): the window
// depth the framebuffer holds for each clip-space depth range, standard and
// reversed, against the hand-derived formulas
//   standard  z_window = f (d - n) / ((f - n) d),   reversed  z_window = n (f - d) / ((f - n) d)
// (d the eye distance; the same formula for both ranges), the near plane of
// each range, and reversed-Z's purpose: at near/far 1e-4/1e6 two surfaces
// 1 % apart at distance ~100 resolve with reversed depth in the [0, w] range
// and z-fight in every other convention. The expected winner is geometric:
// the nearer surface is nearer on every ray.
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/ext/matrix_clip_space.hpp>
#include <glm/trigonometric.hpp>
#include <gtest/gtest.h>

#include "raster/depth_convention.h"
#include "raster/renderer.h"
#include "tests/support/raster_harness.h"
#include "tests/support/test_shaders.h"

namespace tessera::testing {
namespace {

using raster::ClipDepthRange;
using raster::DepthConvention;
using raster::Framebuffer;
using raster::Renderer;

const DepthConvention kAllConventions[] = {{ClipDepthRange::NegativeOneToOne, false},
                                           {ClipDepthRange::ZeroToOne, false},
                                           {ClipDepthRange::NegativeOneToOne, true},
                                           {ClipDepthRange::ZeroToOne, true}};

std::string nameOf(const DepthConvention& c) {
  return std::string(c.range == ClipDepthRange::ZeroToOne ? "zero_to_one" : "negative_one_to_one") +
         (c.reversed ? " reversed" : " standard");
}

constexpr int kW = 64, kH = 64;

// Eye-space quad corners -> two clip-space triangles through `projection`.
void appendEyeQuad(const glm::mat4& projection, const glm::vec3 (&corners)[4], std::vector<AttrVertex<1>>& out) {
  glm::vec4 clip[4];
  for (int i = 0; i < 4; ++i) clip[i] = projection * glm::vec4(corners[i], 1.0f);
  for (int i : {0, 1, 2, 0, 2, 3}) out.push_back({clip[i], {0.5f}});
}

raster::RasterState stateFor(const DepthConvention& c) {
  raster::RasterState state;
  state.cull = raster::CullMode::None;
  state.clipDepth = c.range;
  state.depth.func = raster::nearerPasses(c);
  return state;
}

TEST(DepthConvention, DefaultProjectionsAreGlmsBitForBit) {
  const DepthConvention standard;
  EXPECT_EQ(raster::perspectiveProjection(0.8f, 1.5f, 0.1f, 100.0f, standard), glm::perspective(0.8f, 1.5f, 0.1f, 100.0f));
  EXPECT_EQ(raster::orthographicProjection(-2.0f, 3.0f, -1.0f, 4.0f, -1.0f, 7.0f, standard),
            glm::ortho(-2.0f, 3.0f, -1.0f, 4.0f, -1.0f, 7.0f));
}

TEST(DepthConvention, ClearValuesAndFuncs) {
  EXPECT_EQ(raster::clearDepth({ClipDepthRange::ZeroToOne, false}), 1.0f);
  EXPECT_EQ(raster::clearDepth({ClipDepthRange::ZeroToOne, true}), 0.0f);
  EXPECT_EQ(raster::nearerPasses({ClipDepthRange::NegativeOneToOne, false}), raster::DepthFunc::Less);
  EXPECT_EQ(raster::nearerPasses({ClipDepthRange::NegativeOneToOne, true}), raster::DepthFunc::Greater);
}

// A screen-parallel quad at eye distance d, drawn through each convention's
// projection: the stored depth at every pixel against the formula.
TEST(DepthConvention, WindowDepthMatchesTheFormulaInEveryConvention) {
  const double n = 0.1, f = 100.0;
  for (const DepthConvention& c : kAllConventions) {
    const glm::mat4 projection = raster::perspectiveProjection(glm::radians(60.0f), 1.0f, float(n), float(f), c);
    for (double d : {0.2, 0.5, 1.0, 3.0, 10.0, 50.0, 90.0}) {
      const float half = float(d);  // > d tan(30 deg): the quad covers the view
      const float z = -float(d);
      std::vector<AttrVertex<1>> quad;
      appendEyeQuad(projection, {{-half, -half, z}, {half, -half, z}, {half, half, z}, {-half, half, z}}, quad);
      Renderer renderer({.threads = 1, .tileSize = 16});
      Framebuffer fb(kW, kH);
      fb.clear(glm::vec4(0.0f), raster::clearDepth(c));
      drawList<1>(renderer, fb, stateFor(c), quad, IdColourFS<1>{});
      const double df = double(float(d));  // the distance as the float vertex holds it
      const double expected = c.reversed ? n * (f - df) / ((f - n) * df) : f * (df - n) / ((f - n) * df);
      // Error budget: the depth row's two float entries (1 ulp each),
      // z_clip = a z_eye + b in float (roundings of terms |a z_eye| and |b|),
      // the store of z_window and the interpolation of three equal depths
      // with float weights (a few ulps); 2^-21 = 8 ulps of each scale.
      // Standard, and reversed in the OpenGL range: |a z_eye| ~ d and
      // |b| ~ 2n against z_clip ~ +-d, so the error is absolute, ~ulp(1)
      // (1 + 2n / d), however small the reversed value is. Reversed in
      // [0, w]: z_clip = n (f - d) / (f - n) is the difference of terms
      // n d / (f - n) and n f / (f - n), so the error is relative to the
      // value, amplified by (f + d) / (f - d).
      const bool relative = c.reversed && c.range == ClipDepthRange::ZeroToOne;
      const double tolerance = relative ? std::ldexp(1.0, -21) * (1.0 + (f + df) / (f - df)) * expected
                                        : std::ldexp(1.0, -21) * (1.0 + 2.0 * n / df);
      int bad = 0;
      for (int y = 0; y < kH; ++y) {
        for (int x = 0; x < kW; ++x) {
          const double got = fb.depth(x, y);
          if (!(std::abs(got - expected) <= tolerance) && bad++ < 2) {
            ADD_FAILURE() << nameOf(c) << " d " << d << " pixel " << x << "," << y << ": depth " << got
                          << ", formula " << expected << " (tolerance " << tolerance << ")";
          }
        }
      }
      EXPECT_EQ(bad, 0) << nameOf(c) << " d " << d;
    }
  }
}

// Clip z = -w / 2 is inside OpenGL's clip volume (window depth 1/4) and in
// front of the near plane z = 0 of the ZeroToOne range (clipped: nothing
// drawn); clip z = +w / 2 is inside both (window depth 3/4 and 1/2).
TEST(DepthConvention, NearPlaneAndWindowMappingOfEachRange) {
  struct Case {
    ClipDepthRange range;
    float zNdc;
    bool drawn;
    float zWindow;
  };
  const Case cases[] = {{ClipDepthRange::NegativeOneToOne, -0.5f, true, 0.25f},
                        {ClipDepthRange::ZeroToOne, -0.5f, false, 0.0f},
                        {ClipDepthRange::NegativeOneToOne, 0.5f, true, 0.75f},
                        {ClipDepthRange::ZeroToOne, 0.5f, true, 0.5f}};
  for (const Case& k : cases) {
    for (float w : {1.0f, 4.0f}) {  // w = 4: the same NDC at a scaled clip position
      std::vector<AttrVertex<1>> quad;
      const glm::vec4 c00 = clipFromWindow({0.0, 0.0}, kW, kH, k.zNdc) * w;
      const glm::vec4 c10 = clipFromWindow({double(kW), 0.0}, kW, kH, k.zNdc) * w;
      const glm::vec4 c11 = clipFromWindow({double(kW), double(kH)}, kW, kH, k.zNdc) * w;
      const glm::vec4 c01 = clipFromWindow({0.0, double(kH)}, kW, kH, k.zNdc) * w;
      for (const glm::vec4& p : {c00, c10, c11, c00, c11, c01}) quad.push_back({p, {0.5f}});
      Renderer renderer({.threads = 2, .tileSize = 16});
      Framebuffer fb(kW, kH);
      fb.clear(glm::vec4(0.0f), 1.0f);
      raster::RasterState state;
      state.cull = raster::CullMode::None;
      state.clipDepth = k.range;
      drawList<1>(renderer, fb, state, quad, IdColourFS<1>{});
      int drawn = 0, depthOff = 0;
      for (int y = 0; y < kH; ++y) {
        for (int x = 0; x < kW; ++x) {
          if (fb.primitiveId(x, y) == raster::kNoPrimitive) continue;
          ++drawn;
          // 0.25, 0.5, 0.75 are exact; interpolating three equal values with
          // float weights may round by an ulp or two.
          if (!(std::abs(fb.depth(x, y) - k.zWindow) <= 4e-7f)) ++depthOff;
        }
      }
      EXPECT_EQ(drawn, k.drawn ? kW * kH : 0) << "z_ndc " << k.zNdc << " w " << w;
      EXPECT_EQ(depthOff, 0) << "z_ndc " << k.zNdc << " w " << w;
    }
  }
}

// Two tilted surfaces covering the view, B `separation` behind A along
// z_eye, at eye distances dCentre +- 15 % across the view, near 1e-4, far
// 1e6. B is drawn first, then A, with the convention's nearer-passes test:
// where depths tie or round the wrong way B stays (or, at standard window
// depth 1, neither is drawn). The right answer is A on every pixel, since A
// is nearer on every ray.
struct FightCounts {
  int nearer = 0, farther = 0, none = 0;
};

constexpr double kNear = 1e-4, kFar = 1e6;

FightCounts drawTwoSurfaces(const DepthConvention& c, double dCentre, double separation, double zNear = kNear,
                            double zFar = kFar) {
  const glm::mat4 projection = raster::perspectiveProjection(glm::radians(60.0f), 1.0f, float(zNear), float(zFar), c);
  const double h = 0.8 * dCentre;  // > 1.15 dCentre tan(30 deg) = 0.66 dCentre: both quads cover the view
  auto depthAt = [&](double x, double y, double shift) {  // z_eye, d in dCentre * [0.85, 1.15]
    return float(-(dCentre + 0.125 * x - 0.0625 * y + shift));
  };
  std::vector<AttrVertex<1>> vertices;
  for (double shift : {separation, 0.0}) {  // B first, then A
    const glm::vec3 corners[4] = {{float(-h), float(-h), depthAt(-h, -h, shift)},
                                  {float(h), float(-h), depthAt(h, -h, shift)},
                                  {float(h), float(h), depthAt(h, h, shift)},
                                  {float(-h), float(h), depthAt(-h, h, shift)}};
    appendEyeQuad(projection, corners, vertices);
  }
  Renderer renderer({.threads = 2, .tileSize = 16});
  Framebuffer fb(kW, kH);
  fb.clear(glm::vec4(0.0f), raster::clearDepth(c));
  drawList<1>(renderer, fb, stateFor(c), vertices, IdColourFS<1>{});
  FightCounts counts;
  for (std::uint32_t id : fb.primitiveIds()) {
    if (id == raster::kNoPrimitive) {
      ++counts.none;
    } else if (id >= 2) {  // A's triangles are 2 and 3
      ++counts.nearer;
    } else {
      ++counts.farther;
    }
  }
  return counts;
}

std::string describe(const FightCounts& k) {
  return "nearer " + std::to_string(k.nearer) + ", farther " + std::to_string(k.farther) + ", neither " +
         std::to_string(k.none) + " of " + std::to_string(kW * kH) + " pixels";
}

// The depth quantum of docs/numerics.md, "Depth precision", as an eye
// distance: the separation one float ulp of window depth spans at distance d.
//   standard (either range): dz/dd = f n / ((f - n) d^2), ulp(z) = 2^-24 just below 1
//   reversed [0, w]:         z ~ n / d, ulp(z) <= 2^-23 z, so 2^-23 d
double standardQuantum(double d) { return std::ldexp(1.0, -24) * d * d * (kFar - kNear) / (kFar * kNear); }
double reversedQuantum(double d) { return std::ldexp(1.0, -23) * d; }

// 0.1 % apart at distance 100: 1/60 of standard depth's quantum there (6
// units), 8000 times reversed [0, w] depth's. Reversed depth in the OpenGL
// range resolves them too, here: setup divides and maps to the window in
// double, so only clip z = a z_eye + b (a ~ 1, b ~ 2n) is rounded to float,
// and two nearby points round alike (a GPU, whose z_ndc ~ -1 is a float,
// keeps only 2^-24 absolute there and gains nothing; docs/numerics.md).
TEST(DepthConvention, ReversedResolvesSurfacesAPermilleApartAtDistance100WhereStandardZFights) {
  for (const DepthConvention& c : kAllConventions) {
    const FightCounts counts = drawTwoSurfaces(c, 100.0, 0.1);
    std::printf("%s, d 85..115, separation 0.1: %s\n", nameOf(c).c_str(), describe(counts).c_str());
    if (c.reversed) {
      EXPECT_EQ(counts.nearer, kW * kH) << nameOf(c) << ": " << describe(counts);
    } else {  // measured: 1383 of 4096 in both ranges
      EXPECT_LT(counts.nearer, kW * kH * 3 / 4) << nameOf(c) << ": " << describe(counts);
      EXPECT_GT(counts.farther, kW * kH / 4) << nameOf(c) << ": " << describe(counts);
    }
  }
}

// At distance 1e4, beyond n 2^24 = 1678: clip z = +-(d - 2n) rounds to
// about +-d (2n = 2e-4 is below half an ulp of 1e4, 4.9e-4, but for the odd
// vertex), so standard depth is mostly 1 (the far plane, failing "less"
// against the clear value; measured: 3121 pixels empty, 721 of the 975
// drawn show the farther surface) and reversed OpenGL-range depth mostly
// 0 (measured: the farther surface on every pixel). Reversed [0, w] still
// resolves 0.1 % (10 units).
TEST(DepthConvention, OnlyReversedZeroToOneDrawsAtDistance1e4) {
  for (const DepthConvention& c : kAllConventions) {
    const FightCounts counts = drawTwoSurfaces(c, 1e4, 10.0);
    if (c.reversed && c.range == ClipDepthRange::ZeroToOne) {
      EXPECT_EQ(counts.nearer, kW * kH) << nameOf(c) << ": " << describe(counts);
    } else {
      EXPECT_LT(counts.nearer, kW * kH / 4) << nameOf(c) << ": " << describe(counts);
    }
  }
}

// The quanta are the resolution: 16 quanta (at the far end of the range,
// d = 1.15 dCentre) resolve on every pixel at every distance, 1/4 quantum
// does not (surfaces closer than the rounding of their depths).
TEST(DepthConvention, ResolutionIsTheAnalyticQuantum) {
  const DepthConvention reversed{ClipDepthRange::ZeroToOne, true};
  for (double d : {1e-2, 1.0, 100.0, 1e4, 1e5}) {
    const double q = reversedQuantum(1.15 * d);
    const FightCounts resolved = drawTwoSurfaces(reversed, d, 16 * q);
    EXPECT_EQ(resolved.nearer, kW * kH) << "reversed d " << d << ": " << describe(resolved);
    const FightCounts fight = drawTwoSurfaces(reversed, d, 0.25 * q);
    EXPECT_LT(fight.nearer, kW * kH) << "reversed d " << d << ": " << describe(fight);
  }
  for (const DepthConvention& standard :
       {DepthConvention{ClipDepthRange::NegativeOneToOne, false}, DepthConvention{ClipDepthRange::ZeroToOne, false}}) {
    for (double d : {1e-2, 0.1, 1.0}) {  // beyond, 16 quanta exceed d itself
      const double q = standardQuantum(1.15 * d);
      const FightCounts resolved = drawTwoSurfaces(standard, d, 16 * q);
      EXPECT_EQ(resolved.nearer, kW * kH) << nameOf(standard) << " d " << d << ": " << describe(resolved);
      const FightCounts fight = drawTwoSurfaces(standard, d, 0.25 * q);
      EXPECT_LT(fight.nearer, kW * kH) << nameOf(standard) << " d " << d << ": " << describe(fight);
    }
  }
}

}  // namespace
}  // namespace tessera::testing
