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
// exponents up to 1024 by squaring in float (raster/lane_fast_math.h), and
// on the targets with the FMA its products and sums are fused (Contraction);
// deterministic for any thread count and tile size, bit-identical across
// the targets of one Contraction. The per-vertex and per-face lighting of
// the Gouraud and flat paths is exact in both tiers.
enum class MathTier { Exact, Fast };

// How the fast tier's per-fragment lighting evaluates a product plus a sum
// (dot products, the attenuation's polynomial, the sums of the terms):
// Rounded, each multiply and add rounded once (every target's plain
// arithmetic, the only form of the exact tier); Fused, a fused multiply-add
// rounded once (raster::kernelFusedMulAdd). Not a user's choice: the fast
// tier is Fused on the targets that have the FMA instruction (AVX2,
// AVX-512) and Rounded on the others (scalar, SSE4), where a fused
// multiply-add is a libm call per lane (docs/fast-math.md, "FMA").
enum class Contraction { Rounded, Fused };

}  // namespace tessera::shading
