// math_tier.h — the arithmetic tier of the float shading (`tessera render
// --math exact|fast`, shading::Surface::math): exact, the reference
// arithmetic with every guarantee of docs/numerics.md, or fast, cheaper
// approximations with documented, tested error bounds (docs/fast-math.md).
// Does not: choose float or double (shading::Precision does; the double path
// has one tier) or hold the kernels (raster/lane_fast_math.h).
#pragma once

namespace tessera::shading {

// Exact: IEEE square roots and divisions, the 1.5-ULP pow (raster/
// lane_exp_log.h). Fast: the Phong path's per-fragment lighting takes
// reciprocal square roots and reciprocals from a bit-pattern estimate and
// Newton steps, and whole exponents up to 1024 by squaring in float
// (raster/lane_fast_math.h); bit-identical on every target, deterministic
// for any thread count and tile size. The per-vertex and per-face lighting
// of the Gouraud and flat paths stay exact in both tiers.
enum class MathTier { Exact, Fast };

}  // namespace tessera::shading
