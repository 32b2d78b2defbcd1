// fast_math_test.cpp — the fast math tier (shading/math_tier.h) in the
// lighting equation and the Phong path: the stiff cases of docs/numerics.md
// stay finite and keep their guards' results, random configurations stay
// within an error bound of the exact tier derived from the kernel's bound
// (only the whole-exponent pow differs: raster/lane_fast_math.h), a
// rendered image is the same bytes for every thread count, tile size and
// target, within one 8-bit level of exact and not identical to it (so the
// tier is really taken), and Fast with Double precision is refused. Both
// contractions of the fast tier (shading/math_tier.h): the Rounded one of
// the scalar and SSE4 targets and the Fused one of AVX2 and AVX-512, each
// bit-identical across its targets and different from the other.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>
#include <random>
#include <stdexcept>
#include <vector>

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include "raster/isa.h"
#include "shading/fragment_kernels.h"
#include "shading/lighting.h"
#include "tests/shading/render_fixture.h"
#include "tests/shading/stiff_scene_parts.h"

namespace tessera::shading {
namespace {

using raster::FloatLanes;
using raster::kLanes;

using testing_parts::env1;
using testing_parts::point;
using testing_parts::shiny;

// The Fused lighting of the kernels, as packets compiled for AVX2 (8
// lanes) and AVX-512 (16), the two targets whose fast kernels fuse
// (kernelFusedMulAdd expands only there): every lane of the colour into
// out[channel][lane].
template <int N>
[[gnu::always_inline]] inline void fusedLanes(const PreparedLighting& prepared, glm::vec3 p, glm::vec3 n,
                                              float (&out)[3][raster::kWideLanes]) {
  using L = raster::BasicFloatLanes<N>;
  const LaneVec4<L> c = evaluateLighting<kAllLightingFeatures, L, MathTier::Fast, Contraction::Fused>(
      prepared, prepared.front, LaneVec3<L>{L(p.x), L(p.y), L(p.z)},
      safeNormalize<Contraction::Fused>(LaneVec3<L>{L(n.x), L(n.y), L(n.z)}));
  std::memcpy(out[0], &c.x.v, sizeof c.x.v);
  std::memcpy(out[1], &c.y.v, sizeof c.y.v);
  std::memcpy(out[2], &c.z.v, sizeof c.z.v);
}
[[gnu::target("avx2,fma"), gnu::flatten]] void fusedLanesAvx2(const PreparedLighting& prepared, glm::vec3 p,
                                                               glm::vec3 n, float (&out)[3][raster::kWideLanes]) {
  fusedLanes<raster::kLanes>(prepared, p, n, out);
}
[[gnu::target("avx512f,avx512vl,avx512dq,avx512bw"), gnu::flatten]] void fusedLanesAvx512(
    const PreparedLighting& prepared, glm::vec3 p, glm::vec3 n, float (&out)[3][raster::kWideLanes]) {
  fusedLanes<raster::kWideLanes>(prepared, p, n, out);
}

// The equation as the Phong fragment shader runs it in tier kMath and
// contraction kC, after safeNormalize of the interpolated normal, in scalar
// float; and every lane of a packet, asserted identical to it: a
// FloatLanes packet for Rounded, the kernels' Fused packets (fusedLanes*)
// on the targets this CPU has for Fused (the scalar Fused form is a libm
// fma, correctly rounded like vfmadd).
template <MathTier kMath, Contraction kC = Contraction::Rounded>
LaneVec4<float> eval(const LightingEnvironment& env, const Material& m, glm::vec3 p, glm::vec3 n) {
  const PreparedLighting prepared = prepareLighting<float>(env, glm::mat4(1.0f), m, std::nullopt);
  const LaneVec4<float> scalar = evaluateLighting<kAllLightingFeatures, float, kMath, kC>(
      prepared, prepared.front, LaneVec3<float>{p.x, p.y, p.z}, safeNormalize<kC>(LaneVec3<float>{n.x, n.y, n.z}));
  auto expectLanes = [&](const float (&lanes)[3][raster::kWideLanes], int width, const char* what) {
    for (int i = 0; i < width; ++i) {
      EXPECT_EQ(std::memcmp(&scalar.x, &lanes[0][i], sizeof(float)), 0) << what << ", lane " << i;
      EXPECT_EQ(std::memcmp(&scalar.y, &lanes[1][i], sizeof(float)), 0) << what << ", lane " << i;
      EXPECT_EQ(std::memcmp(&scalar.z, &lanes[2][i], sizeof(float)), 0) << what << ", lane " << i;
    }
  };
  float lanes[3][raster::kWideLanes];
  if constexpr (kC == Contraction::Rounded) {
    const LaneVec4<FloatLanes> c = evaluateLighting<kAllLightingFeatures, FloatLanes, kMath>(
        prepared, prepared.front, LaneVec3<FloatLanes>{FloatLanes(p.x), FloatLanes(p.y), FloatLanes(p.z)},
        safeNormalize(LaneVec3<FloatLanes>{FloatLanes(n.x), FloatLanes(n.y), FloatLanes(n.z)}));
    std::memcpy(lanes[0], &c.x.v, sizeof c.x.v);
    std::memcpy(lanes[1], &c.y.v, sizeof c.y.v);
    std::memcpy(lanes[2], &c.z.v, sizeof c.z.v);
    expectLanes(lanes, kLanes, "FloatLanes");
  } else {
    static_assert(kMath == MathTier::Fast);
    if (raster::cpuSupports(raster::Isa::Avx2)) {
      fusedLanesAvx2(prepared, p, n, lanes);
      expectLanes(lanes, raster::kLanes, "avx2");
    }
    if (raster::cpuSupports(raster::Isa::Avx512)) {
      fusedLanesAvx512(prepared, p, n, lanes);
      expectLanes(lanes, raster::kWideLanes, "avx512");
    }
  }
  return scalar;
}

bool finite3(const LaneVec4<float>& c) { return std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z); }

// How far the fast tier may be from exact, per channel: only the pow
// differs, by gamma_{e-1} <= e 2^-24 relative (raster/lane_fast_math.h) for
// whole e <= 1024 (the exact kernel's own 0.5 ULP on top), and the rest of
// the equation is the same code, which passes the difference on scaled by
// factors of at most a few units of colour here, plus a few roundings of the
// sums. The Fused contraction also moves each cosine by a few 2^-24 (its
// dot products and normalizations round fewer times: gamma_2 against
// gamma_3 per dot of unit vectors), which the pow scales by at most e
// (d(x^e)/dx <= e on [0, 1]). 8 2^-24 (1 + e) per unit of colour allows
// both; a pow off by 1e-4
// relative (the mutation issue 25 names) exceeds it at e = 64 wherever the
// highlight is above 0.3.
float fastTolerance(float exponent, float exact) {
  return 8.0f * 0x1p-24f * (1.0f + exponent) * std::max(1.0f, std::fabs(exact));
}

void expectNearExact(const LaneVec4<float>& fast, const LaneVec4<float>& exact, float exponent, const char* what) {
  ASSERT_TRUE(finite3(fast)) << what;
  EXPECT_NEAR(fast.x, exact.x, fastTolerance(exponent, exact.x)) << what;
  EXPECT_NEAR(fast.y, exact.y, fastTolerance(exponent, exact.y)) << what;
  EXPECT_NEAR(fast.z, exact.z, fastTolerance(exponent, exact.z)) << what;
}

// The stiff cases of docs/numerics.md (tests/shading/stiff_cases_test.cpp
// pins their exact values) in the fast tier: finite, and the guards' results.
template <Contraction kC>
void expectGuardsKeepTheirResults() {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (SpecularModel model : {SpecularModel::Phong, SpecularModel::Blinn}) {
    // G1: a point 1.7e-30 from the eye has no view direction (its square underflows).
    {
      Light l = point(glm::vec3(0.57735027f) * 4.0f);
      l.ambient = glm::vec4(0.25f, 0.25f, 0.25f, 1.0f);
      Material m = shiny(10.0f);
      m.ambient = glm::vec4(1.0f);
      const glm::vec3 p(-1e-30f), n(1.0f);
      const LaneVec4<float> fast = eval<MathTier::Fast, kC>(env1(l, model), m, p, n);
      expectNearExact(fast, eval<MathTier::Exact>(env1(l, model), m, p, n), 10.0f, "G1");
      EXPECT_NEAR(fast.x, model == SpecularModel::Phong ? 0.75f : 1.75f, 2e-4f);
    }
    // G3: a light closer than sqrt(FLT_MIN) to the point is on the surface:
    // the ambient constant exactly.
    {
      const glm::vec3 p(0.0f, 0.0f, -3.0f);
      Light l = point(p + glm::vec3(1e-30f));
      l.ambient = glm::vec4(0.25f, 0.25f, 0.25f, 1.0f);
      Material m = shiny(20.0f);
      m.ambient = glm::vec4(1.0f);
      EXPECT_EQ((eval<MathTier::Fast, kC>(env1(l, model), m, p, glm::vec3(1.0f)).x), 0.25f) << "G3";
      EXPECT_EQ((eval<MathTier::Fast, kC>(env1(l, model), m, p, glm::vec3(0.0f, 0.0f, 1.0f)).x), 0.25f) << "G3, d = 0";
    }
    // G4: a = 1e-40 (1/a = inf in float) with the light behind the face.
    {
      const glm::vec3 p(0.0f, 0.0f, -3.0f);
      const Light l = point(p + glm::vec3(0.0f, 0.0f, -1.0f), {1e-40f, 0.0f, 0.0f});
      const LaneVec4<float> fast = eval<MathTier::Fast, kC>(env1(l, model), shiny(10.0f), p, {0.0f, 0.0f, 1.0f});
      ASSERT_TRUE(finite3(fast)) << "G4";
      EXPECT_EQ(fast.x, 0.0f) << "G4";
    }
    // G5 / shininess 0: the highlight is 1 where lit and 0 behind the face.
    {
      const glm::vec3 p(0.0f, 0.0f, -3.0f);
      const LaneVec4<float> lit = eval<MathTier::Fast, kC>(env1(point({0.0f, 5.0f, 0.0f}), model), shiny(0.0f), p, {0, 0, 1});
      const LaneVec4<float> behind =
          eval<MathTier::Fast, kC>(env1(point({0.0f, 0.0f, -10.0f}), model), shiny(0.0f), p, {0, 0, 1});
      EXPECT_GT(lit.x, 1.0f) << "G5";
      EXPECT_EQ(behind.x, 0.0f) << "G5";
    }
    // G1 and G7: zero, denormal and NaN normals give the ambient constant.
    for (glm::vec3 n : {glm::vec3(0.0f), glm::vec3(1e-40f, 0.0f, 0.0f), glm::vec3(nan, 0.0f, 1.0f)}) {
      Light l = point({1.0f, 1.0f, 0.0f});
      l.ambient = glm::vec4(0.125f, 0.125f, 0.125f, 1.0f);
      Material m = shiny(20.0f);
      m.ambient = glm::vec4(1.0f);
      EXPECT_EQ((eval<MathTier::Fast, kC>(env1(l, model), m, {0.0f, 0.0f, -3.0f}, n).x), 0.125f) << "normal " << n.x;
    }
    // l + v = 0 (Blinn's h is the zero vector): finite, as exact.
    {
      const glm::vec3 p(0.0f, 0.0f, -3.0f);
      const Light l = point({0.0f, 0.0f, -6.0f});
      const LaneVec4<float> fast = eval<MathTier::Fast, kC>(env1(l, model), shiny(10.0f), p, {0.0f, 0.0f, 1.0f});
      expectNearExact(fast, eval<MathTier::Exact>(env1(l, model), shiny(10.0f), p, {0.0f, 0.0f, 1.0f}), 10.0f,
                      "l + v = 0");
    }
    // A light 1e20 away: d^2 = +inf in float; f(d) = 0 as in exact.
    {
      const glm::vec3 p(0.0f, 0.0f, -3.0f);
      const Light l = point({0.0f, 1e20f, 1e20f}, {1.0f, 1.0f, 1.0f});
      const LaneVec4<float> fast = eval<MathTier::Fast, kC>(env1(l, model), shiny(64.0f), p, {0.0f, 0.0f, 1.0f});
      expectNearExact(fast, eval<MathTier::Exact>(env1(l, model), shiny(64.0f), p, {0.0f, 0.0f, 1.0f}), 64.0f,
                      "d^2 = inf");
    }
    // Shininess 1e5 (beyond the squaring range: the exact pow) and 1024 (its end).
    for (float e : {1e5f, 1024.0f, 1000.5f}) {
      const glm::vec3 p(0.01f, 0.0f, -3.0f);
      const Light l = point({0.0f, 0.0f, 0.0f});
      const LaneVec4<float> fast = eval<MathTier::Fast, kC>(env1(l, model), shiny(e), p, {0.0f, 0.0f, 1.0f});
      expectNearExact(fast, eval<MathTier::Exact>(env1(l, model), shiny(e), p, {0.0f, 0.0f, 1.0f}), e, "shininess");
    }
  }
}

TEST(FastMathStiff, GuardsKeepTheirResults) {
  expectGuardsKeepTheirResults<Contraction::Rounded>();
  expectGuardsKeepTheirResults<Contraction::Fused>();
}

// Random lights and materials, whole exponents (1..128 and the usual 32,
// 64, 128) and fractional ones, points and normals: fast, in both
// contractions, within fastTolerance of exact.
TEST(FastMathLighting, RandomConfigurationsWithinBoundOfExact) {
  std::mt19937 rng(53);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  auto colour = [&] { return glm::vec4(unit(rng), unit(rng), unit(rng), 1.0f); };
  const float common[] = {32.0f, 64.0f, 128.0f};
  for (int config = 0; config < 400; ++config) {
    LightingEnvironment env;
    env.globalAmbient = colour() * 0.2f;
    env.specularModel = config % 2 ? SpecularModel::Phong : SpecularModel::Blinn;
    float largestExponent = 0.0f;
    const int lights = 1 + config % 3;
    for (int i = 0; i < lights; ++i) {
      Light l;
      const bool positional = (config + i) % 4 != 0;
      l.position = glm::vec4(4.0f * unit(rng) - 2.0f, 4.0f * unit(rng) - 2.0f, 4.0f * unit(rng) - 1.0f,
                             positional ? 1.0f : 0.0f);
      l.ambient = colour() * 0.1f;
      l.diffuse = colour();
      l.specular = colour();
      if (positional && unit(rng) < 0.5f) l.attenuation = {1.0f, unit(rng), unit(rng) * unit(rng)};
      if (positional && unit(rng) < 0.4f) {
        Spot spot;
        spot.direction = glm::vec3(0.0f, 0.0f, -3.0f) - glm::vec3(l.position);
        spot.cutoffDegrees = 20.0f + 70.0f * unit(rng);
        spot.exponent = unit(rng) < 0.5f ? float(int(64 * unit(rng))) : 64.0f * unit(rng);
        largestExponent = std::max(largestExponent, spot.exponent);
        if (glm::dot(spot.direction, spot.direction) > 0.0f) l.spot = spot;
      }
      env.lights.push_back(l);
    }
    Material m = shiny(config % 3 == 0 ? common[config % 9 / 3] : config % 3 == 1 ? float(1 + int(127 * unit(rng)))
                                                                                  : 128.0f * unit(rng));
    m.ambient = colour();
    m.diffuse = colour();
    m.specular = colour();
    largestExponent = std::max(largestExponent, m.shininess);
    for (int point = 0; point < 25; ++point) {
      const glm::vec3 p(2.0f * unit(rng) - 1.0f, 2.0f * unit(rng) - 1.0f, -3.0f + unit(rng));
      // An interpolated normal: not unit length.
      const glm::vec3 n = glm::vec3(unit(rng) - 0.5f, unit(rng) - 0.5f, 1.0f) * (0.7f + 0.3f * unit(rng));
      const LaneVec4<float> exact = eval<MathTier::Exact>(env, m, p, n);
      expectNearExact(eval<MathTier::Fast>(env, m, p, n), exact, largestExponent, "random configuration");
      expectNearExact(eval<MathTier::Fast, Contraction::Fused>(env, m, p, n), exact, largestExponent,
                      "random configuration, fused");
    }
  }
}

// A perspective view of a bumpy grid (normals tilted per vertex) under a
// spot light with attenuation, in the Phong path.
struct TestScene {
  Mesh mesh = testing::gridMesh(24);
  LightingEnvironment env;
  Surface surface;
  Camera camera = testing::perspectiveCamera({0.3f, 0.4f, 2.2f}, {0.0f, 0.0f, 0.0f});
  TestScene(float shininess, SpecularModel model) {
    for (const glm::vec3& p : mesh.positions) {
      mesh.normals.push_back(glm::normalize(glm::vec3(0.4f * std::sin(5.0f * p.x), 0.4f * std::cos(4.0f * p.y), 1.0f)));
    }
    Light l = point({0.4f, 0.6f, 1.0f}, {1.0f, 0.1f, 0.05f});
    l.spot = Spot{glm::vec3(-0.4f, -0.6f, -1.0f), 50.0f, 4.0f};
    l.ambient = glm::vec4(0.1f, 0.1f, 0.1f, 1.0f);
    env = env1(l, model);
    surface.front = shiny(shininess);
    surface.front.diffuse = glm::vec4(0.8f, 0.6f, 0.2f, 1.0f);
    surface.path = ShadingPath::Phong;
  }
};

raster::Framebuffer render(const TestScene& scene, MathTier math, int threads, int tileSize, raster::Isa isa) {
  raster::RenderOptions options{threads, tileSize};
  options.isa = isa;
  raster::Renderer renderer(options);
  raster::Framebuffer fb(testing::kWidth, testing::kHeight);
  fb.clear(glm::vec4(0.0f));
  Surface surface = scene.surface;
  surface.math = math;
  drawLitMesh(renderer, fb, raster::RasterState{}, scene.mesh, glm::mat4(1.0f), scene.camera, scene.env, surface, 0);
  return fb;
}

bool sameBytes(const raster::Framebuffer& a, const raster::Framebuffer& b) {
  return a.colors().size() == b.colors().size() &&
         std::memcmp(a.colors().data(), b.colors().data(), a.colors().size() * sizeof(glm::vec4)) == 0;
}

int level(float c) { return int(std::floor(255.0f * c + 0.5f)); }  // the PNG writer's quantization of [0, 1]

// Per contraction (fastTierContraction: Rounded on scalar and SSE4, Fused
// on AVX2 and AVX-512, Rounded on AVX2 too in the sanitizer builds), the
// same bytes on each of its targets for every thread count and tile size;
// each within one 8-bit level of exact everywhere and not the exact image
// (so the tier is taken); and the two contractions' images differ (so the
// Fused kernels are taken where the CPU has them).
TEST(FastMathRender, SameBytesForEveryThreadCountTileSizeAndTarget) {
  for (const TestScene& scene : {TestScene(64.0f, SpecularModel::Blinn), TestScene(51.2f, SpecularModel::Phong)}) {
    const raster::Framebuffer exact = render(scene, MathTier::Exact, 1, 8, raster::Isa::Scalar);
    std::optional<raster::Framebuffer> references[2];  // by Contraction
    for (raster::Isa isa : raster::kAllIsas) {
      if (!raster::cpuSupports(isa)) continue;
      std::optional<raster::Framebuffer>& reference = references[int(fastTierContraction(isa))];
      if (!reference) reference = render(scene, MathTier::Fast, 1, 8, isa);
      for (auto [threads, tile] : {std::pair{1, 8}, std::pair{2, 16}, std::pair{3, 64}, std::pair{4, 40}}) {
        EXPECT_TRUE(sameBytes(render(scene, MathTier::Fast, threads, tile, isa), *reference))
            << raster::isaName(isa) << ", " << threads << " threads, tile " << tile;
      }
    }
    ASSERT_TRUE(references[int(Contraction::Rounded)]) << "the scalar target runs everywhere";
    for (const std::optional<raster::Framebuffer>& reference : references) {
      if (!reference) continue;
      // Within one 8-bit level of exact everywhere, and not the exact image.
      int differing = 0, covered = 0;
      for (int y = 0; y < testing::kHeight; ++y) {
        for (int x = 0; x < testing::kWidth; ++x) {
          const glm::vec4 f = reference->color(x, y), e = exact.color(x, y);
          for (int c = 0; c < 3; ++c) ASSERT_LE(std::abs(level(f[c]) - level(e[c])), 1) << x << "," << y;
          if (f != e) ++differing;
          if (testing::covered(*reference, x, y)) ++covered;
        }
      }
      EXPECT_GT(covered, testing::kWidth * testing::kHeight / 2);
      EXPECT_GT(differing, 0) << "the fast tier gave the exact image: is it taken?";
    }
    if (references[int(Contraction::Fused)]) {
      EXPECT_FALSE(sameBytes(*references[int(Contraction::Fused)], *references[int(Contraction::Rounded)]))
          << "the Fused targets gave the Rounded image: are their fused kernels taken?";
    } else {
      std::printf("  no target with the Fused contraction runs here: its image is not checked\n");
    }
  }
}

// NaN and zero normals on the fast Phong path: the ambient constant there.
TEST(FastMathRender, NaNAndZeroNormalsRenderTheAmbientConstant) {
  Mesh mesh = testing::quadMesh(-3.0f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  mesh.normals = {glm::vec3(nan), glm::vec3(0.0f), glm::vec3(nan), glm::vec3(0.0f)};
  Light l = point({0.0f, 0.0f, 0.0f});
  l.ambient = glm::vec4(0.25f, 0.25f, 0.25f, 1.0f);
  Surface surface;
  surface.front = shiny(10.0f);
  surface.front.ambient = glm::vec4(1.0f);
  surface.math = MathTier::Fast;
  const raster::Framebuffer fb = testing::renderLit(mesh, env1(l), surface, testing::orthoCamera());
  int checked = 0;
  for (int y = 0; y < testing::kHeight; ++y) {
    for (int x = 0; x < testing::kWidth; ++x) {
      if (!testing::covered(fb, x, y)) continue;
      EXPECT_EQ(fb.color(x, y).r, 0.25f);
      ++checked;
    }
  }
  EXPECT_GT(checked, 0);
}

TEST(FastMathRender, FastWithDoublePrecisionIsRefused) {
  Surface surface;
  surface.front = shiny(10.0f);
  surface.precision = Precision::Double;
  surface.math = MathTier::Fast;
  EXPECT_THROW(testing::renderLit(testing::quadMesh(-3.0f), env1(point({0, 0, 0})), surface, testing::orthoCamera()),
               std::invalid_argument);
}

}  // namespace
}  // namespace tessera::shading
