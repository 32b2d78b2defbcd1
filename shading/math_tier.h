// math_tier.h — the arithmetic tier of the float shading (`tessera render
// --math exact|fast`, shading::Surface::math): exact, the reference
// arithmetic with every guarantee of docs/numerics.md, or fast, a cheaper
// approximation with a documented, tested error bound (docs/fast-math.md).
// Does not: choose float or double (shading::Precision does; the double path
// has one tier) or hold the kernels (raster/lane_fast_math.h).
#pragma once

namespace tessera::shading {

// Exact: IEEE square roots and divisions, the pow kernels of raster/
// lane_exp_log.h. Fast: the Phong path's per-fragment pow takes whole
// exponents up to 1024 by squaring in float (raster/lane_fast_math.h);
// bit-identical on every target, deterministic for any thread count and
// tile size. The per-vertex and per-face lighting of the Gouraud and flat
// paths is exact in both tiers.
enum class MathTier { Exact, Fast };

}  // namespace tessera::shading
