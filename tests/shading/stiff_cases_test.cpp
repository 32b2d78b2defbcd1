// stiff_cases_test.cpp — the lighting equation and the shading paths at the
// edges of their input range (issue 8, docs/numerics.md): shininess 0 .. 1e5
// and the Phong <-> Blinn conversion there; lights on, near and inside the
// surface; extreme attenuations; l + v = 0; zero, denormal and NaN normals;
// spot cutoffs 0 and 90 and exponent 1e4; eight bright lights; and the
// `Precision::Double` shaders (shading/double_shaders.h). Each guard of
// docs/numerics.md has a test here that fails when the guard is removed.
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include "shading/double_shaders.h"
#include "shading/lighting.h"
#include "tests/shading/lighting_reference.h"
#include "tests/shading/render_fixture.h"
#include "tests/shading/stiff_scene_parts.h"

namespace tessera::shading {
namespace {

using raster::FloatLanes;
using raster::kLanes;

template <class F>
bool finite4(const LaneVec4<F>& c) {
  return std::isfinite(c.x) && std::isfinite(c.y) && std::isfinite(c.z) && std::isfinite(c.w);
}

using testing_parts::env1;
using testing_parts::point;
using testing_parts::shiny;

LaneVec4<float> evalFloat(const LightingEnvironment& env, const Material& m, glm::vec3 p, glm::vec3 n) {
  const PreparedLighting prepared = prepareLighting<float>(env, glm::mat4(1.0f), m, std::nullopt);
  return evaluateLighting<kAllLightingFeatures, float>(prepared, prepared.front, LaneVec3<float>{p.x, p.y, p.z},
                                                       safeNormalize(LaneVec3<float>{n.x, n.y, n.z}));
}

LaneVec4<double> evalDouble(const LightingEnvironment& env, const Material& m, glm::dvec3 p, glm::dvec3 n) {
  const PreparedLightingDouble prepared = prepareLighting<double>(env, glm::dmat4(1.0), m, std::nullopt);
  return evaluateLighting<kAllLightingFeatures, double>(prepared, prepared.front, LaneVec3<double>{p.x, p.y, p.z},
                                                        safeNormalize(LaneVec3<double>{n.x, n.y, n.z}));
}

// --- shininess ----------------------------------------------------------------

// Shininess 0: the specular term is k_s L_s wherever the light reaches the
// face (pow(x, 0) = 1 for every x >= 0, pow(0, 0) included, as std::pow
// defines it), and 0 where it does not: the `l.n > 0` select
// (docs/numerics.md G5). Without that select a light behind the face would
// add k_s L_s = 1 here.
TEST(StiffShininess, ZeroIsOneWhereLitAndZeroBehindTheFace) {
  for (SpecularModel model : {SpecularModel::Phong, SpecularModel::Blinn}) {
    // Light grazing the face from the side, the viewer straight above: r.v ~ 0 (Phong).
    const LaneVec4<float> lit = evalFloat(env1(point({100.0f, 0.0f, -2.9f}), model), shiny(0.0f),
                                          {0.0f, 0.0f, -3.0f}, {0.0f, 0.0f, 1.0f});
    EXPECT_NEAR(lit.x, 1.0f, 2e-3f);  // specular 1 + diffuse 0.5 * l.n (l.n ~ 1e-3)
    const LaneVec4<float> behind = evalFloat(env1(point({0.0f, 0.0f, -5.0f}), model), shiny(0.0f),
                                             {0.0f, 0.0f, -3.0f}, {0.0f, 0.0f, 1.0f});
    EXPECT_EQ(behind.x, 0.0f);
    EXPECT_EQ(behind.y, 0.0f);
  }
}

// Shininess 1, 1e3, 1e5 on both models: finite, and float against double.
// pow scales the base's relative error by the exponent, so float's error at
// the highlight's flank grows like shininess * 6e-8: measured worst relative
// error over the flank below is ~1e-6 at 1, ~5e-5 at 1e3, ~5e-3 at 1e5
// (docs/numerics.md, "worst errors").
TEST(StiffShininess, HighExponentsStayFiniteWithErrorProportionalToTheExponent) {
  for (SpecularModel model : {SpecularModel::Phong, SpecularModel::Blinn}) {
    for (float shininess : {1.0f, 1e3f, 1e5f}) {
      double worst = 0;
      for (int i = 0; i <= 200; ++i) {
        // Points along x on the plane z = -3 around the mirror point of a light at (0, 0, 0.5) seen from the origin.
        const float x = float(i - 100) * (shininess > 1e4f ? 2e-6f : 2e-4f);
        const glm::vec3 p(x, 0.0f, -3.0f);
        const LaneVec4<float> f = evalFloat(env1(point({0.0f, 0.0f, 0.5f}), model), shiny(shininess), p, {0, 0, 1});
        const LaneVec4<double> d =
            evalDouble(env1(point({0.0f, 0.0f, 0.5f}), model), shiny(shininess), glm::dvec3(p), {0, 0, 1});
        ASSERT_TRUE(finite4(f) && finite4(d)) << "shininess " << shininess << " x " << x;
        if (d.x > 1e-3) worst = std::max(worst, std::abs(double(f.x) - d.x) / d.x);
      }
      EXPECT_LT(worst, 2e-7 * double(shininess) + 2e-6) << "shininess " << shininess;
    }
  }
}

// The Phong <-> Blinn conversion (x4 / /4) at the extremes: exact in float
// (a power-of-two factor), and near the highlight (r.v)^a ~ (n.h)^(4a) still
// holds at 1e5; a converted value that overflows float is refused by
// prepareLighting (docs/numerics.md G9).
TEST(StiffShininess, PhongBlinnConversionAtTheExtremes) {
  for (float s : {0.0f, 1.0f, 1e3f, 1e5f}) {
    EXPECT_EQ(convertShininess(s, SpecularModel::Phong, SpecularModel::Blinn), 4.0f * s);
    EXPECT_EQ(convertShininess(s, SpecularModel::Blinn, SpecularModel::Phong), s / 4.0f);
    EXPECT_EQ(convertShininess(convertShininess(s, SpecularModel::Phong, SpecularModel::Blinn), SpecularModel::Blinn,
                               SpecularModel::Phong),
              s);
  }
  // psi = the half-angle between n and h; phi = 2 psi between r and v.
  for (double a : {1.0, 1e3, 1e5}) {
    const double psi = 0.3 / std::sqrt(a);  // where the highlight is at exp(-0.18)
    const double phong = std::pow(std::cos(2.0 * psi), a);
    const double blinn = std::pow(std::cos(psi), 4.0 * a);
    EXPECT_NEAR(phong, blinn, 0.02 * blinn) << a;
  }
  const float huge = convertShininess(std::numeric_limits<float>::max(), SpecularModel::Phong, SpecularModel::Blinn);
  EXPECT_TRUE(std::isinf(huge));
  EXPECT_THROW(prepareLighting<float>(env1(point({0, 0, 0})), glm::mat4(1.0f), shiny(huge), std::nullopt),
               std::invalid_argument);
}

// A negative cosine with a non-integer shininess: pow(-0.45, 10.5) is NaN, so
// the `max(cosine, 0)` before pow (G6) is what makes the Phong highlight 0
// where r points away from the viewer but the light still reaches the face.
TEST(StiffShininess, NegativeCosineWithFractionalShininessGivesNoHighlight) {
  // Face turned towards +x, viewer at the origin, light in front of the face and nearer the viewer.
  const LaneVec4<float> c = evalFloat(env1(point({1.0f, 0.0f, -2.5f}), SpecularModel::Phong), shiny(10.5f),
                                      {0.0f, 0.0f, -3.0f}, {1.0f, 0.0f, 0.0f});
  ASSERT_TRUE(finite4(c));
  EXPECT_NEAR(c.x, 0.5f * 0.894427f, 1e-5f);  // diffuse only
  const LaneVec4<double> d = evalDouble(env1(point({1.0f, 0.0f, -2.5f}), SpecularModel::Phong), shiny(10.5f),
                                        {0.0, 0.0, -3.0}, {1.0, 0.0, 0.0});
  EXPECT_NEAR(d.x, 0.5 * 2.0 / std::sqrt(5.0), 1e-12);
}

// --- light position and attenuation -----------------------------------------------

// d = 0 with attenuation (0, 0, c): the denominator c d^2 is 0; the
// kMinAttenuationDenominator clamp keeps f(d) finite and l = 0 (the `d > 0`
// select, G3) makes diffuse and specular 0, so the colour is the ambient
// constant, not 0 * inf = NaN. (0, 0, 1e6) is the same at d = 0 and
// 1/(1e6 d^2) elsewhere.
TEST(StiffLight, OnTheSurfaceGivesTheAmbientConstant) {
  for (glm::vec3 att : {glm::vec3(0, 0, 1), glm::vec3(0, 0, 1e6f)}) {
    Light l = point({0.0f, 0.0f, -3.0f}, att);
    l.ambient = glm::vec4(0.25f, 0.25f, 0.25f, 1.0f);
    Material m = shiny(10.0f);
    m.ambient = glm::vec4(1.0f);
    const LaneVec4<float> c = evalFloat(env1(l), m, {0.0f, 0.0f, -3.0f}, {0.0f, 0.0f, 1.0f});
    EXPECT_EQ(c.x, 0.25f);
    const LaneVec4<double> d = evalDouble(env1(l), m, {0.0, 0.0, -3.0}, {0.0, 0.0, 1.0});
    EXPECT_EQ(d.x, 0.25);
  }
}

// 1e-3 above the surface: float forms toLight = light - p from two floats
// near 3 (ulp 2.4e-7), so d has a relative error up to ~2.4e-4 and f(d) =
// 1/d^2 twice that: the float result is within 1e-3 relative of double.
TEST(StiffLight, AMillimetreAboveTheSurfaceIsBoundedByTheSubtraction) {
  double worst = 0;
  for (int i = 0; i <= 40; ++i) {
    const glm::vec3 p(float(i - 20) * 1e-4f, 0.0f, -3.0f);
    const Light l = point({0.0f, 0.0f, -3.0f + 1e-3f}, {0.0f, 0.0f, 1.0f});
    const LaneVec4<float> f = evalFloat(env1(l), shiny(50.0f), p, {0, 0, 1});
    const LaneVec4<double> d = evalDouble(env1(l), shiny(50.0f), glm::dvec3(p), {0, 0, 1});
    ASSERT_TRUE(finite4(f));
    worst = std::max(worst, std::abs(double(f.x) - d.x) / d.x);
  }
  EXPECT_LT(worst, 1e-3);
  EXPECT_GT(worst, 1e-6);  // it is an error of float, not of the equation
}

// Attenuation (0, 0, 0) is refused with a message naming it; (1e-30, 0, 0)
// gives f = 1e30 (finite); a denormal a = 1e-40 would give 1/1e-40 = inf
// and, where the light is behind the face, inf * 0 = NaN: the
// kMinAttenuationDenominator clamp (1e-30, G4) caps f at 1e30 (the
// framebuffer clamps the result to 1 anyway).
TEST(StiffLight, ExtremeAttenuations) {
  try {
    prepareLighting<float>(env1(point({0, 0, 0}, {0, 0, 0})), glm::mat4(1.0f), shiny(1.0f), std::nullopt);
    ADD_FAILURE() << "attenuation (0, 0, 0) accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("attenuation"), std::string::npos) << e.what();
  }
  const LaneVec4<float> big = evalFloat(env1(point({0, 0, 0}, {1e-30f, 0, 0})), shiny(1.0f), {0, 0, -3}, {0, 0, 1});
  EXPECT_TRUE(finite4(big));
  EXPECT_GT(big.x, 1e29f);
  for (glm::vec3 n : {glm::vec3(0, 0, 1), glm::vec3(0, 0, -1)}) {  // lit, and the light behind the face
    const LaneVec4<float> tiny = evalFloat(env1(point({0, 0, 0}, {1e-40f, 0, 0})), shiny(1.0f), {0, 0, -3}, n);
    EXPECT_TRUE(finite4(tiny)) << n.z;
    const LaneVec4<double> tinyD =
        evalDouble(env1(point({0, 0, 0}, {1e-40f, 0, 0})), shiny(1.0f), {0, 0, -3}, glm::dvec3(n));
    EXPECT_TRUE(finite4(tinyD)) << n.z;
  }
}

// l + v = 0 (Blinn's half vector undefined): the light straight behind the
// point as the viewer sees it, on a face turned away from the viewer (one-
// sided lighting, so l.n > 0 still). safeNormalize gives h = 0 (G1), so
// n.h = 0 and the highlight is 0 instead of NaN.
TEST(StiffLight, HalfVectorOfOppositeLightAndViewIsZero) {
  const LaneVec4<float> c = evalFloat(env1(point({0.0f, 0.0f, -6.0f})), shiny(10.0f), {0, 0, -3}, {0, 0, -1});
  ASSERT_TRUE(finite4(c));
  EXPECT_EQ(c.x, 0.5f);  // diffuse 0.5 * l.n = 1, no specular
}

// A light closer to the point than sqrt(FLT_MIN) ~ 1.1e-19 in float: the
// square of toLight = (1e-30, 1e-30, 1e-30) underflows to 0, so d = 0
// although toLight is not zero. The `d > 0` select (G3) gives l = 0: no
// diffuse, no specular, the colour is the ambient constant. Without it,
// l = toLight / 0 = (inf, inf, inf) and l.n = +inf for a normal with three
// positive components, which no max or select absorbs: the colour is inf.
// (At d = 0 exactly l would be 0 * inf = NaN, which G7 and G5 do absorb:
// that case does not single G3 out.) In double the square, 3e-60, is a
// normal number: there the light is a real direction along the normal.
TEST(StiffLight, CloserThanSqrtFltMinIsOnTheSurfaceInFloat) {
  Light l = point({1e-30f, 1e-30f, 1e-30f});
  l.ambient = glm::vec4(0.25f, 0.25f, 0.25f, 1.0f);
  Material m = shiny(10.0f);
  m.ambient = glm::vec4(1.0f);
  const glm::vec3 n(1.0f, 1.0f, 1.0f);  // normalized by evalFloat
  const LaneVec4<float> c = evalFloat(env1(l), m, {0.0f, 0.0f, 0.0f}, n);
  EXPECT_EQ(c.x, 0.25f);
  EXPECT_EQ(c.y, 0.25f);
  EXPECT_EQ(c.z, 0.25f);
  const PreparedLighting prepared = prepareLighting<float>(env1(l), glm::mat4(1.0f), m, std::nullopt);
  const LaneVec4<FloatLanes> lanes = evaluateLighting<kAllLightingFeatures, FloatLanes>(
      prepared, prepared.front, LaneVec3<FloatLanes>{FloatLanes(0.0f), FloatLanes(0.0f), FloatLanes(0.0f)},
      safeNormalize(LaneVec3<FloatLanes>{FloatLanes(n.x), FloatLanes(n.y), FloatLanes(n.z)}));
  for (int i = 0; i < kLanes; ++i) EXPECT_EQ(lanes.x[i], 0.25f);
  // Double: l = n exactly (up to rounding), diffuse 0.5 * 1; the viewer at
  // the point gives v = 0, so Blinn's h = l and n.h = 1: specular 1.
  const LaneVec4<double> d = evalDouble(env1(l), m, {0.0, 0.0, 0.0}, glm::dvec3(n));
  EXPECT_NEAR(d.x, 0.25 + 0.5 + 1.0, 1e-12);
}

// A point closer to the eye than sqrt(FLT_MIN): -posEye = (1e-30, 1e-30,
// 1e-30) squares to 0 in float, and safeNormalize's `dot(a, a) > 0`
// select (G1) gives v = 0 (no view direction) instead of (inf, inf, inf).
// With the light along the normal n = (1, 1, 1)/sqrt(3): Phong's r = n, and
// r.v = 0 gives no highlight (with G1) or +inf (without: pow(inf, 10) =
// inf, which no max or select absorbs); Blinn's h = normalize(l + 0) = l
// gives n.h = 1, the full highlight (without G1: h = NaN, highlight 0).
// Hand values: constant 0.25, diffuse 0.5 * l.n = 0.5, specular 1 * 1.
TEST(StiffLight, PointCloserToTheEyeThanSqrtFltMinHasNoViewDirection) {
  const glm::vec3 p(-1e-30f, -1e-30f, -1e-30f);
  const glm::vec3 n(1.0f, 1.0f, 1.0f);
  Light l = point(glm::vec3(0.57735027f) * 4.0f);  // 4 units along n from the eye (p is 1.7e-30 from it)
  l.ambient = glm::vec4(0.25f, 0.25f, 0.25f, 1.0f);
  Material m = shiny(10.0f);
  m.ambient = glm::vec4(1.0f);
  // l.n = 1 within float rounding of the light's position and the normal: 1e-6.
  const LaneVec4<float> phong = evalFloat(env1(l, SpecularModel::Phong), m, p, n);
  EXPECT_NEAR(phong.x, 0.25f + 0.5f, 1e-6f);
  const LaneVec4<float> blinn = evalFloat(env1(l, SpecularModel::Blinn), m, p, n);
  EXPECT_NEAR(blinn.x, 0.25f + 0.5f + 1.0f, 1e-5f);  // pow(1 - 1e-7, 10): 10 times the cosine's error
}

// --- normals --------------------------------------------------------------------

// Zero, denormal and NaN normals give the ambient constant. A zero or
// denormal normal (whose square underflows to 0 in float) becomes the zero
// vector in safeNormalize (G1); a NaN normal stays NaN through it (NaN * 0),
// and it is lanesMax's `a > b ? a : b`, which returns 0 for max(NaN, 0)
// (G7), together with the `l.n > 0` select (G5, false for NaN), that keeps
// the result finite. Checked by removing them: without G7 the NaN case gives
// NaN; without G1 and G7 the zero and denormal cases do too (G1 alone is
// redundant with G7 in this equation; docs/numerics.md).
TEST(StiffNormals, ZeroDenormalAndNaNNormalsGiveTheAmbientConstant) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  Light l = point({1.0f, 1.0f, 0.0f});
  l.ambient = glm::vec4(0.125f, 0.125f, 0.125f, 1.0f);
  Material m = shiny(20.0f);
  m.ambient = glm::vec4(1.0f);
  for (glm::vec3 n : {glm::vec3(0.0f), glm::vec3(1e-40f, 0.0f, 0.0f), glm::vec3(nan, 0.0f, 1.0f)}) {
    const LaneVec4<float> c = evalFloat(env1(l), m, {0, 0, -3}, n);
    EXPECT_EQ(c.x, 0.125f) << n.x;
    // The packet form, lane by lane.
    const PreparedLighting prepared = prepareLighting<float>(env1(l), glm::mat4(1.0f), m, std::nullopt);
    const LaneVec4<FloatLanes> lanes = evaluateLighting<kAllLightingFeatures, FloatLanes>(
        prepared, prepared.front, LaneVec3<FloatLanes>{FloatLanes(0.0f), FloatLanes(0.0f), FloatLanes(-3.0f)},
        safeNormalize(LaneVec3<FloatLanes>{FloatLanes(n.x), FloatLanes(n.y), FloatLanes(n.z)}));
    for (int i = 0; i < kLanes; ++i) EXPECT_EQ(lanes.x[i], 0.125f) << n.x;
  }
  // The float denormal 1e-40 is a real direction in double (its square 1e-80 is a normal double).
  const LaneVec4<double> d = evalDouble(env1(l), m, {0, 0, -3}, {0, 0, 1e-40});
  EXPECT_GT(d.x, 0.125);
}

// safeNormalize itself (G1): zero and float-denormal vectors give exactly
// the zero vector (without the `dot(a, a) > 0` select: 0 * inf = NaN); a
// unit vector is unchanged; a NaN vector stays NaN (G7 handles it later).
TEST(StiffNormals, SafeNormalizeGivesZeroForZeroAndDenormalVectors) {
  for (LaneVec3<float> a : {LaneVec3<float>{0.0f, 0.0f, 0.0f}, LaneVec3<float>{1e-40f, 0.0f, -1e-41f}}) {
    const LaneVec3<float> n = safeNormalize(a);
    EXPECT_EQ(n.x, 0.0f);
    EXPECT_EQ(n.y, 0.0f);
    EXPECT_EQ(n.z, 0.0f);
  }
  const LaneVec3<float> unit = safeNormalize(LaneVec3<float>{0.0f, 0.0f, 1.0f});
  EXPECT_EQ(unit.z, 1.0f);
  EXPECT_TRUE(std::isnan(safeNormalize(LaneVec3<float>{std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f}).x));
}

// A mesh with NaN and zero normals renders without NaN on the Phong and
// Gouraud paths in both precisions (the per-vertex safeNormalize, G1; the
// framebuffer clamp would turn NaN into 0, so the vertex outputs are checked
// through the double shader too).
TEST(StiffNormals, MeshWithNaNAndZeroNormalsRendersAmbientWhereTheyAre) {
  Mesh mesh = testing::quadMesh(-3.0f);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  mesh.normals = {glm::vec3(nan), glm::vec3(0.0f), glm::vec3(nan), glm::vec3(0.0f)};
  Light l = point({0.0f, 0.0f, 0.0f});
  l.ambient = glm::vec4(0.25f, 0.25f, 0.25f, 1.0f);
  Surface surface;
  surface.front = shiny(10.0f);
  surface.front.ambient = glm::vec4(1.0f);
  for (ShadingPath path : {ShadingPath::Phong, ShadingPath::Gouraud}) {
    for (Precision precision : {Precision::Float, Precision::Double}) {
      surface.path = path;
      surface.precision = precision;
      const raster::Framebuffer fb = testing::renderLit(mesh, env1(l), surface, testing::orthoCamera());
      int checked = 0;
      for (int y = 0; y < testing::kHeight; ++y) {
        for (int x = 0; x < testing::kWidth; ++x) {
          if (!testing::covered(fb, x, y)) continue;
          // Gouraud interpolates 0.25 with barycentrics that sum to 1 within float rounding.
          EXPECT_NEAR(fb.color(x, y).r, 0.25f, 1e-6f);
          ++checked;
        }
      }
      EXPECT_GT(checked, 0);
    }
  }
  // The Gouraud double vertex stage itself, before the clamp.
  DrawTransforms t;
  DoubleDrawTransforms dt;
  const PreparedLightingDouble prepared = prepareLighting<double>(env1(l), glm::dmat4(1.0), surface.front, std::nullopt);
  const GouraudVertexShaderDouble<kAllLightingFeatures, false> vs{&t, &dt, &prepared};
  const auto out = vs.shadeVertex(LitVertex{{0.0f, 0.0f, -3.0f}, glm::vec3(nan)});
  EXPECT_TRUE(finite4(out.varyings.color));
}

// --- spotlights -------------------------------------------------------------------

// Cutoff 0: only the axis itself is inside (cos(theta) >= cos 0 = 1); a point
// 1e-3 rad off is exactly 0. Cutoff 90: the whole half-space in front of
// the light; a point just behind the light's plane is 0. Exponent 1e4 at 1
// degree: cos^1e4 = 0.218, float within 1e4 * 1.2e-7 relative of double.
TEST(StiffSpot, CutoffZeroNinetyAndExponent1e4) {
  auto spotLight = [](float cutoff, float exponent) {
    Light l = point({0.0f, 0.0f, 0.0f});
    l.spot = Spot{{0.0f, 0.0f, -1.0f}, cutoff, exponent};
    return l;
  };
  const Material m = shiny(1.0f);
  // Cutoff 0.
  const LaneVec4<float> onAxis = evalFloat(env1(spotLight(0.0f, 0.0f)), m, {0, 0, -3}, {0, 0, 1});
  EXPECT_GT(onAxis.x, 0.4f);
  const LaneVec4<float> off = evalFloat(env1(spotLight(0.0f, 0.0f)), m, {3e-3f, 0, -3}, {0, 0, 1});
  EXPECT_EQ(off.x, 0.0f);
  // Cutoff 90.
  const LaneVec4<float> wide = evalFloat(env1(spotLight(90.0f, 0.0f)), m, {3.0f, 0, -0.01f}, {-1, 0, 0});
  EXPECT_GT(wide.x, 0.4f);
  const LaneVec4<float> behind = evalFloat(env1(spotLight(90.0f, 0.0f)), m, {3.0f, 0, 0.01f}, {-1, 0, 0});
  EXPECT_EQ(behind.x, 0.0f);
  // Exponent 1e4 at 1 degree off the axis (diffuse only: the normal faces the light).
  Material matte = m;
  matte.specular = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  const double a = 1.0 * M_PI / 180.0;
  const glm::dvec3 p(3.0 * std::sin(a), 0.0, -3.0 * std::cos(a));
  const glm::dvec3 n = -glm::normalize(p);
  const LaneVec4<float> f = evalFloat(env1(spotLight(45.0f, 1e4f)), matte, glm::vec3(p), glm::vec3(n));
  const LaneVec4<double> d = evalDouble(env1(spotLight(45.0f, 1e4f)), matte, glm::dvec3(glm::vec3(p)), glm::dvec3(glm::vec3(n)));
  ASSERT_TRUE(finite4(f));
  EXPECT_NEAR(d.x / 0.5, std::pow(std::cos(a), 1e4), 1e-4);  // f(d) = 1, l.n = 1
  EXPECT_NEAR(double(f.x), d.x, 1e4 * 1.2e-7 * d.x + 1e-9);
}

// --- many lights ------------------------------------------------------------------

// Eight lights of diffuse 10 on one point: the sum (~40) is far above 1 and
// finite; the framebuffer write clamps it to exactly 1 (raster clampUnit).
TEST(StiffLights, EightBrightLightsSumFarAboveOneAndClampToOne) {
  LightingEnvironment env;
  env.globalAmbient = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  for (int i = 0; i < 8; ++i) {
    Light l = point({float(i % 4) - 1.5f, float(i / 4) - 0.5f, 0.0f});
    l.diffuse = glm::vec4(10.0f);
    l.specular = glm::vec4(10.0f);
    env.lights.push_back(l);
  }
  const LaneVec4<float> c = evalFloat(env, shiny(30.0f), {0, 0, -3}, {0, 0, 1});
  ASSERT_TRUE(finite4(c));
  EXPECT_GT(c.x, 30.0f);
  Surface surface;
  surface.front = shiny(30.0f);
  for (Precision precision : {Precision::Float, Precision::Double}) {
    surface.precision = precision;
    const raster::Framebuffer fb = testing::renderLit(testing::quadMesh(-3.0f), env, surface, testing::orthoCamera());
    EXPECT_EQ(fb.color(testing::kWidth / 2, testing::kHeight / 2).r, 1.0f);
    for (const glm::vec4& p : fb.colors()) ASSERT_TRUE(std::isfinite(p.r) && p.r >= 0.0f && p.r <= 1.0f);
    for (float z : fb.depths()) ASSERT_TRUE(std::isfinite(z));
  }
}

// --- Precision::Double ----------------------------------------------------------------

// The double shaders evaluate the equation in double and round once: the
// Gouraud vertex colour and a flat_constant face colour equal the double
// reference (lighting_reference.h, written independently) rounded to float
// within 2 float ULPs, at shininess 1e4 where float arithmetic is ~1e-3
// off — so the test fails if they were evaluated in float.
TEST(DoublePrecision, ShadersAreTheDoubleEquationRoundedOnce) {
  const LightingEnvironment env = env1(point({0.3f, 0.2f, 0.5f}, {1.0f, 0.2f, 0.1f}));
  const Material m = shiny(1e4f);
  const PreparedLightingDouble prepared = prepareLighting<double>(env, glm::dmat4(1.0), m, std::nullopt);
  DrawTransforms t;
  DoubleDrawTransforms dt;
  const GouraudVertexShaderDouble<kAllLightingFeatures, false> vs{&t, &dt, &prepared};
  int compared = 0;
  double worstFloat = 0;
  for (int i = 0; i < 50; ++i) {
    const glm::vec3 p(0.1f + 1e-4f * float(i), 0.06f + 7e-5f * float(i), -3.0f);
    const glm::dvec3 n(0.0, 0.0, 1.0);
    const testing::ReferenceColor ref = testing::referenceLighting(env, glm::dmat4(1.0), m, glm::dvec3(p), n);
    const auto out = vs.shadeVertex(LitVertex{p, glm::vec3(n)});
    const float want = float(ref.color.x);
    EXPECT_NEAR(out.varyings.color.x, want, 2.0f * std::nextafter(want, 2.0f * want + 1.0f) - 2.0f * want + 1e-12f)
        << i;
    const LaneVec4<float> f = evalFloat(env, m, p, glm::vec3(n));
    worstFloat = std::max(worstFloat, std::abs(double(f.x) - ref.color.x));
    ++compared;
  }
  EXPECT_GT(worstFloat, 1e-5);  // float is measurably off here; double is not
  // A flat_constant face colour at the centroid.
  const std::vector<glm::vec3> positions = {{0.1f, 0.05f, -3.0f}, {0.13f, 0.05f, -3.0f}, {0.1f, 0.09f, -3.0f}};
  const std::vector<std::uint32_t> indices = {0, 1, 2};
  const std::vector<glm::vec4> faces =
      buildFaceColorsDouble<kAllLightingFeatures>(positions, indices, dt, prepared, prepared.front, false);
  const glm::dvec3 centroid = (glm::dvec3(positions[0]) + glm::dvec3(positions[1]) + glm::dvec3(positions[2])) / 3.0;
  const testing::ReferenceColor ref = testing::referenceLighting(env, glm::dmat4(1.0), m, centroid, {0, 0, 1});
  EXPECT_NEAR(faces[0].r, float(ref.color.x), 3e-7f * float(ref.color.x) + 1e-12f);
  EXPECT_EQ(compared, 50);
}

// Same coverage: every path in double covers exactly the pixels the float
// path covers, with the same triangle, and the colours agree within float
// arithmetic's error at shininess 100.
TEST(DoublePrecision, EveryPathHasTheFloatPathsCoverage) {
  const shading::Camera camera = testing::perspectiveCamera({0.3f, 0.4f, 3.0f}, {0.0f, 0.0f, 0.0f});
  const Mesh mesh = testing::gridMesh(5);
  Light l = point({0.5f, 0.8f, 1.0f}, {1.0f, 0.1f, 0.05f});
  l.frame = LightFrame::World;
  Surface surface;
  surface.front = shiny(100.0f);
  for (ShadingPath path : {ShadingPath::FlatConstant, ShadingPath::Flat, ShadingPath::Gouraud, ShadingPath::Phong}) {
    surface.path = path;
    surface.precision = Precision::Float;
    const raster::Framebuffer f = testing::renderLit(mesh, env1(l), surface, camera);
    surface.precision = Precision::Double;
    const raster::Framebuffer d = testing::renderLit(mesh, env1(l), surface, camera);
    EXPECT_EQ(f.primitiveIds(), d.primitiveIds()) << int(path);
    EXPECT_EQ(f.depths(), d.depths()) << int(path);
    float worst = 0;
    for (std::size_t i = 0; i < f.colors().size(); ++i) {
      worst = std::max(worst, glm::length(f.colors()[i] - d.colors()[i]));
    }
    EXPECT_LT(worst, 1e-4f) << int(path);
  }
}

}  // namespace
}  // namespace tessera::shading
