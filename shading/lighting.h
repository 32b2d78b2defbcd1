// lighting.h — the ONE implementation of the lecture's lighting equation,
// used by every shading path (CPU application side with F = float, vertex
// shader with F = float, fragment shader with F = FloatLanes) and by the
// ground truth (reference/, F = double with tables prepared in double):
//   I = emission + globalAmbient*k_a
//       + sum_i [ k_a*L_ia + f(d_i)*spot_i*( k_d*L_id*max(l.n,0) + k_s*L_is*max(r.v or n.h,0)^alpha ) ]
// Inputs: a LightingEnvironment + Material (shading/light.h) and the camera,
// turned once per draw into eye-space tables (prepareLighting); then per
// point an eye-space position and unit normal -> linear RGBA, unclamped.
// Does not: clamp (the pipeline clamps at the framebuffer write), pick
// front/back materials (the shaders do), or transform geometry.
#pragma once

#include <optional>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "raster/lane_vec.h"
#include "raster/lanes.h"
#include "shading/lane_math.h"
#include "shading/light.h"
#include "shading/math_tier.h"

namespace tessera::shading {

// Which terms a draw can possibly produce. A term that no light/material of
// the draw has is compiled out of the instantiation chosen for the draw
// (`if constexpr`), so "features a scene lacks cost nothing". Removing a
// feature that the data does not use never changes a result bit: the removed
// code would have added exactly 0 (specular) or multiplied by exactly 1
// (attenuation 1/(1+0d+0d^2), no spot).
struct LightingFeatures {
  bool hasSpecular = true;     // some k_s*L_is is non-zero
  bool hasAttenuation = true;  // some positional light has attenuation other than (1, 0, 0)
  bool hasSpot = true;         // some light has a cone (cutoff != 180)
};
inline constexpr LightingFeatures kAllLightingFeatures{};

// Whether a draw with features f evaluates a pow (the specular term or a
// spot's falloff): the only arithmetic the math tiers do differently
// (shading/math_tier.h), so without one the fast tier runs the exact code.
constexpr bool lightingHasPow(const LightingFeatures& f) { return f.hasSpecular || f.hasSpot; }

// The per-draw tables below are templates on their scalar type T: float for
// every rasterizer path, double for the ground-truth renderer (reference/),
// which evaluates the same equation in double. The float instantiations are
// the types the shaders use (EyeLight, MaterialTerms, PreparedLighting).

// One light in eye space, the per-draw form of shading::Light.
template <class T>
struct BasicEyeLight {
  using Vec3 = glm::vec<3, T>;
  // Positional (w = 1): the light's eye-space position. Directional (w = 0):
  // the unit eye-space direction towards the light (the lecture's "distance
  // light source": l is the same for every point).
  Vec3 position{T(0)};
  bool positional = false;
  Vec3 attenuation{T(1), T(0), T(0)};  // (a, b, c) of f(d) = 1/(a + b d + c d^2)
  bool hasSpot = false;
  Vec3 spotAxis{T(0), T(0), T(-1)};  // unit, eye space
  T spotCosCutoff = T(-1);           // cos(cutoff); a point is inside when cos(angle) >= this
  T spotExponent = T(0);             // e of cos^e
};
using EyeLight = BasicEyeLight<float>;

// A material combined with every light of the draw: the lecture's
// ambient_product, diffuse_product, specular_product ("the products ... only
// needed to be calculated once for all vertices of the material").
template <class T>
struct BasicMaterialTerms {
  using Vec3 = glm::vec<3, T>;
  // emission + globalAmbient*k_a + sum_i k_a*L_ia. Folded into one constant
  // because the lecture's per-light ambient term depends on nothing per point.
  Vec3 constant{T(0)};
  T alpha = T(1);      // the result's alpha: the material's diffuse alpha
  T shininess = T(0);  // alpha of the specular term
  std::vector<Vec3> diffuseProducts;   // k_d*L_id per light (RGB)
  std::vector<Vec3> specularProducts;  // k_s*L_is per light (RGB)
};
using MaterialTerms = BasicMaterialTerms<float>;

// Everything the lighting equation needs for one draw.
template <class T>
struct BasicPreparedLighting {
  std::vector<BasicEyeLight<T>> lights;
  SpecularModel specularModel = SpecularModel::Blinn;
  BasicMaterialTerms<T> front;
  std::optional<BasicMaterialTerms<T>> back;  // set: two-sided lighting
  LightingFeatures features;                  // the smallest feature set that is exact for this draw
};
using PreparedLighting = BasicPreparedLighting<float>;

// Builds the eye-space light table and the material products for one draw,
// computed in T (float or double; instantiated for both in lighting.cpp).
// Camera-frame lights are used as given; world-frame lights are transformed
// by eyeFromWorld (positions as points, directions and spot axes as
// directions), as the lecture's two cases prescribe. Throws
// std::invalid_argument on a light the equation cannot evaluate (position w
// other than 0 or 1, zero direction or spot axis, attenuation negative, all
// zero or non-finite, cutoff outside [0, 90] and not 180, negative exponent)
// or a negative shininess.
template <class T>
BasicPreparedLighting<T> prepareLighting(const LightingEnvironment& environment, const glm::mat<4, 4, T>& eyeFromWorld,
                                         const Material& front, const std::optional<Material>& back);
extern template BasicPreparedLighting<float> prepareLighting<float>(const LightingEnvironment&, const glm::mat4&,
                                                                    const Material&, const std::optional<Material>&);
extern template BasicPreparedLighting<double> prepareLighting<double>(const LightingEnvironment&, const glm::dmat4&,
                                                                      const Material&, const std::optional<Material>&);

// Smallest denominator a + b d + c d^2 used. Reached with a = 0 at d = 0 (a
// light on the surface: there l is the zero vector, so diffuse and specular
// are 0 and a finite f(d) keeps 0 * f(d) from becoming NaN) and with tiny
// accepted attenuations such as a = 1e-40, whose 1/a is inf in float
// (docs/numerics.md G4, test StiffLight.ExtremeAttenuations).
inline constexpr float kMinAttenuationDenominator = 1e-30f;

// The lighting equation at eye-space point `posEye` with unit eye-space
// normal `normalEye`, viewer at the eye-space origin, for material `m` (one
// of lighting.front / *lighting.back). Lane-generic: F = float or
// raster::FloatLanes with float tables (T = float), bit-identical per lane;
// F = double with double tables (T = double) for the ground truth. kF must
// contain every feature of lighting.features (a superset gives the same
// bits, just slower). kMath = MathTier::Fast (float tables only) takes the
// fast tier's pow (powUniformExponentFor, shading/lane_math.h; its bound in
// docs/fast-math.md); everything else is the same code in both tiers.
// kC = Contraction::Fused (fast tier only) fuses the products and sums
// marked "kC" below: the same operations in the same order, each product
// added without its own rounding (shading/math_tier.h).
template <LightingFeatures kF, class F, MathTier kMath = MathTier::Exact, Contraction kC = Contraction::Rounded,
          class T>
LaneVec4<F> evaluateLighting(const BasicPreparedLighting<T>& lighting, const BasicMaterialTerms<T>& m,
                             const LaneVec3<F>& posEye, const LaneVec3<F>& normalEye) {
  static_assert(kC == Contraction::Rounded || kMath == MathTier::Fast, "the exact tier rounds every operation");
  using raster::lanesMax;
  using raster::lanesSelect;
  using raster::lanesSqrt;

  const LaneVec3<F>& n = normalEye;
  // v: from the point towards the viewer at the eye-space origin (lecture:
  // "the viewer position is always at origin (0.0,0.0,0.0) according to the
  // camera frame"). DEVIATION (lecture, "Lighting in the vertex shader"): the
  // lecture writes V = normalize(eye_position - vPosition) with the
  // untransformed model-space vertex; we use the eye-space point, as its own
  // text ("after applying the model view matrix, the eye point become the
  // origin") requires.
  const LaneVec3<F> v = safeNormalize<kC>(-posEye);

  // emission + global ambient*k_a + sum_i k_a*L_ia (lecture, "Ambient
  // Reflection": I_a = k_a L_a summed over the sources, plus "the global
  // ambient light"; emission: the material's "self-illumination color").
  // DEVIATION (OpenGL fixed-function, not the lecture): OpenGL multiplies the
  // per-light ambient by attenuation and spot factor; the lecture's shaders
  // (color = ambient + attenuation * (diffuse + specular)) do not, and we follow the lecture.
  F red(m.constant.r), green(m.constant.g), blue(m.constant.b);

  // Light i's term, added to red, green, blue.
  auto addLight = [&](std::size_t i) [[gnu::always_inline]] {
    const BasicEyeLight<T>& light = lighting.lights[i];

    // l: unit vector from the point towards the light; d: the distance.
    LaneVec3<F> l;
    F attenuation(1.0f);
    if (light.positional) {
      const LaneVec3<F> toLight = broadcast<F>(light.position) - posEye;
      const F dSquared = dotFor<kC>(toLight, toLight);
      const F d = lanesSqrt(dSquared);
      // 1/d with d = 0 (light on the surface) replaced by 0, so l = 0 there.
      l = toLight * lanesSelect(d > F(0.0f), F(1.0f) / d, F(0.0f));
      if constexpr (kF.hasAttenuation) {
        // f(d) = 1/(a + b d + c d^2) (lecture, "Point Sources": "for a softer
        // effect"); only positional lights are attenuated.
        // kC: (a + b d) + c d^2, or fma(c, d^2, fma(b, d, a)).
        const F denominator =
            mulAdd<kC>(F(light.attenuation.z), dSquared, mulAdd<kC>(F(light.attenuation.y), d, F(light.attenuation.x)));
        attenuation = F(1.0f) / lanesMax(denominator, F(kMinAttenuationDenominator));
      }
    } else {
      l = broadcast<F>(light.position);
    }

    // spot_i (lecture, "Spotlights"): 0 outside the cone, cos^e(theta)
    // inside, theta the angle between the spot axis and the ray from the
    // light to the point (-l).
    if constexpr (kF.hasSpot) {
      if (light.hasSpot) {
        const F cosTheta = -dotFor<kC>(l, broadcast<F>(light.spotAxis));
        // Base in [0, 1] (never NaN: lanesMax(NaN, 0) = 0), exponent >= 0
        // finite (prepareLighting checks it) and the same for every lane:
        // lanesPowUniformExponent's domain.
        const F falloff = powUniformExponentFor<kMath>(lanesMax(cosTheta, F(0.0f)), light.spotExponent);
        attenuation = attenuation * lanesSelect(cosTheta >= F(light.spotCosCutoff), falloff, F(0.0f));
      }
    }

    // Diffuse (lecture, "Diffuse Reflection"): k_d L_d max(l.n, 0).
    const F lDotN = dotFor<kC>(l, n);
    const F diffuse = lanesMax(lDotN, F(0.0f));
    const glm::vec<3, T>& kdLd = m.diffuseProducts[i];
    F r = F(kdLd.r) * diffuse, g = F(kdLd.g) * diffuse, b = F(kdLd.b) * diffuse;

    if constexpr (kF.hasSpecular) {
      // Specular (lecture, "Specular Reflection"): k_s L_s max(r.v, 0)^alpha
      // with r = 2(l.n)n - l ("Computation of Vectors"), or the modified
      // Phong/Blinn max(n.h, 0)^alpha' with h = (l + v)/|l + v|.
      F cosine;
      if (lighting.specularModel == SpecularModel::Phong) {
        // kC: (2 l.n) n_i - l_i, or fma(2 l.n, n_i, -l_i).
        const F twoLDotN = F(2.0f) * lDotN;
        const LaneVec3<F> reflected{mulAdd<kC>(twoLDotN, n.x, -l.x), mulAdd<kC>(twoLDotN, n.y, -l.y),
                                    mulAdd<kC>(twoLDotN, n.z, -l.z)};
        cosine = dotFor<kC>(reflected, v);
      } else {
        const LaneVec3<F> half = safeNormalize<kC>(l + v);
        cosine = dotFor<kC>(n, half);
      }
      // A light behind the face (l.n <= 0) gives no highlight either: r.v or
      // n.h can be positive there, but the light does not reach the surface.
      const F specular =
          lanesSelect(lDotN > F(0.0f), powUniformExponentFor<kMath>(lanesMax(cosine, F(0.0f)), m.shininess), F(0.0f));
      const glm::vec<3, T>& ksLs = m.specularProducts[i];
      r = mulAdd<kC>(F(ksLs.r), specular, r);
      g = mulAdd<kC>(F(ksLs.g), specular, g);
      b = mulAdd<kC>(F(ksLs.b), specular, b);
    }

    // f(d) spot (diffuse + specular), the lecture's
    // color = ambient + attenuation * (diffuse + specular).
    red = mulAdd<kC>(attenuation, r, red);
    green = mulAdd<kC>(attenuation, g, green);
    blue = mulAdd<kC>(attenuation, b, blue);
  };
  // One light, the common case, without a loop: around a loop whose trip
  // count it cannot see, GCC spilled every packet value live across it (the
  // interpolated varyings, 14 zmm registers) and rebuilt the constants after
  // it. Measured on the development machine's Zen 4, the Blinn-Phong packet
  // loop (lighting and pack, 1 thread, 2.07 Mpx): exact 7.4 -> 7.0 ms, fast
  // 5.6 -> 5.1 ms. The same operations in the same order either way.
  const std::size_t lightCount = lighting.lights.size();
  if (lightCount == 1) {
    addLight(0);
  } else {
    for (std::size_t i = 0; i < lightCount; ++i) addLight(i);
  }
  return {red, green, blue, F(m.alpha)};
}

// Calls fn(LightingFeaturesTag<kF>{}) with the instantiation matching
// `features`, once per draw; fn is typically a template lambda
// `[&]<LightingFeatures kF>(LightingFeaturesTag<kF>) { ... }`.
template <LightingFeatures kF>
struct LightingFeaturesTag {
  static constexpr LightingFeatures value = kF;
};

template <class Fn>
decltype(auto) dispatchLightingFeatures(const LightingFeatures& features, Fn&& fn) {
  const int key = (features.hasSpecular ? 4 : 0) | (features.hasAttenuation ? 2 : 0) | (features.hasSpot ? 1 : 0);
  switch (key) {
    case 0: return fn(LightingFeaturesTag<LightingFeatures{false, false, false}>{});
    case 1: return fn(LightingFeaturesTag<LightingFeatures{false, false, true}>{});
    case 2: return fn(LightingFeaturesTag<LightingFeatures{false, true, false}>{});
    case 3: return fn(LightingFeaturesTag<LightingFeatures{false, true, true}>{});
    case 4: return fn(LightingFeaturesTag<LightingFeatures{true, false, false}>{});
    case 5: return fn(LightingFeaturesTag<LightingFeatures{true, false, true}>{});
    case 6: return fn(LightingFeaturesTag<LightingFeatures{true, true, false}>{});
    default: return fn(LightingFeaturesTag<LightingFeatures{true, true, true}>{});
  }
}

}  // namespace tessera::shading
