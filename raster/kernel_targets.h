// kernel_targets.h — the GCC `target` attributes of the per-instruction-set
// kernel entries (isa.h says why one body serves every target), for the
// back end's (raster/tile_kernels.cpp) and the shading's
// (shading/fragment_kernels_*.cpp, shading/lighting_kernels_*.cpp).
//
// A kernel entry is a function whose body is one of the back end's portable
// bodies, declared with one of these attributes and `flatten`: everything it
// calls is inlined into it and compiled for that target, while the
// out-of-line copies of the same inline functions stay baseline code (so
// the linker can never hand an AVX-512 copy to the baseline path). The
// scalar entries live in translation units compiled without
// auto-vectorization.
#pragma once

// Target attributes of the kernel entries. The FMA is used for the two
// fused multiply-adds Tessera calls: the RGBA8 pack's, which is exact
// (raster/lanes.h, lanesPackUnorm8), and the fast tier's Fused contraction
// (raster/lane_fast_math.h, kernelFusedMulAdd). AVX2's attribute names
// "fma"; the AVX-512 kernels use AVX-512F's own 512-bit FMA (an 8-lane
// fused multiply-add there would need "fma" too: GCC's avx512f does not
// imply it). -ffp-contract=off keeps the compiler from forming any other,
// which SSE4's lack of one would turn into a difference between the
// targets' bits.
// Sanitizer builds leave out `flatten`: inlining every shader into each
// entry under ASan takes GCC more than ten minutes per file, and without it
// the entries call the same (baseline-compiled) code, so results are the same.
// TESSERA_KERNELS_FLATTENED says which (raster/lane_fast_math.h,
// kernelFusedMulAdd, needs it).
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define TESSERA_KERNEL_FLATTEN
#define TESSERA_KERNELS_FLATTENED 0
#else
#define TESSERA_KERNEL_FLATTEN flatten
#define TESSERA_KERNELS_FLATTENED 1
#endif

// The features of each target, written once for its kernel and path
// entries (a path compiled for other features than its kernel would not be
// the same code).
#define TESSERA_FEATURES_AVX2 "avx2,fma,bmi,bmi2,lzcnt,popcnt,f16c"
#define TESSERA_FEATURES_AVX512 \
  "avx512f,avx512bw,avx512dq,avx512vl,avx2,bmi,bmi2,lzcnt,popcnt,f16c,prefer-vector-width=512"
#define TESSERA_TARGET_SSE4 __attribute__((target("sse4.2,popcnt"), TESSERA_KERNEL_FLATTEN))
#define TESSERA_TARGET_AVX2 __attribute__((target(TESSERA_FEATURES_AVX2), TESSERA_KERNEL_FLATTEN))
#define TESSERA_TARGET_AVX512 __attribute__((target(TESSERA_FEATURES_AVX512), TESSERA_KERNEL_FLATTEN))
#define TESSERA_TARGET_SCALAR __attribute__((TESSERA_KERNEL_FLATTEN))

// The AVX2 and AVX-512 entries of pass 2's paths (raster/shade_pass.h,
// TESSERA_PASS2_PATH_ENTRIES): flattened like the kernel entries, and never
// inlined into them, so that each path is a function of its own.
#define TESSERA_PATH_TARGET_AVX2 __attribute__((target(TESSERA_FEATURES_AVX2), TESSERA_KERNEL_FLATTEN, noinline))
#define TESSERA_PATH_TARGET_AVX512 __attribute__((target(TESSERA_FEATURES_AVX512), TESSERA_KERNEL_FLATTEN, noinline))

// The built-in fragment shaders' pass-2 entries for the scalar and SSE4
// targets (shading/fragment_kernels_{scalar,sse4}.cpp, and the fast tier's)
// leave out `flatten`. With it, GCC took 220-310 s per file in Release
// (2-packet-wide vectors split into SSE pairs, in functions of 100 KB of
// code), half the Release build's compile time, against 25-30 s without;
// and the out-of-line functions such an entry calls are baseline code,
// which for the scalar target is its own code and for SSE4 gives the same
// bits (only correctly rounded operations, no FMA). Measured at 1 thread,
// alternated (--isa scalar / sse4, same bytes): scalar as fast as with
// `flatten` (full-screen layer 107 against 107 ms, bunny in Phong 60-77
// against 79-89 ms), SSE4 12 % slower on the full-screen layer (117 against
// 105 ms) and 10-30 % faster on the bunny (59-78 against 85-87 ms).
#define TESSERA_SHADE_TARGET_SSE4 __attribute__((target("sse4.2,popcnt")))
#define TESSERA_SHADE_TARGET_SCALAR
