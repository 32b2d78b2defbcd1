// isa.h — the instruction-set targets of the per-tile back end and their
// run-time choice.
//
// Tessera is one binary for every x86-64 machine: the back-end kernels
// (coverage, depth, interpolation, shading, framebuffer write) are compiled
// once per target from one portable C++ body, each copy under a GCC
// `target` attribute with everything below it inlined (`flatten`), and a
// CPUID check picks the copy at run time (raster/tile_kernels.h). The body
// uses only correctly rounded IEEE operations in a fixed order (no FMA: the
// build has -ffp-contract=off and nothing calls fma but the AVX2 and
// AVX-512 RGBA8 pack, whose one rounding is exact: lanesPackUnorm8 in lanes.h; no
// fast-math; no approximate reciprocals), so every target produces the same bits as the
// scalar path; a test renders every reference scene on every target and
// compares bytes.
//   scalar  portable C++, compiled without auto-vectorization: the reference
//           path, and what a non-x86 build runs
//   sse4    SSE4.2 + POPCNT (4 float lanes per register)
//   avx2    AVX2 + FMA + BMI1/2 + LZCNT + F16C (8 lanes; the FMA only for
//           the exact RGBA8 pack)
//   avx512  AVX-512 F/BW/DQ/VL on top of avx2 (16 lanes; packets stay 8
//           pixels wide, see docs/simd.md)
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace tessera::raster {

enum class Isa { Scalar, Sse4, Avx2, Avx512 };

inline constexpr Isa kAllIsas[] = {Isa::Scalar, Isa::Sse4, Isa::Avx2, Isa::Avx512};

// "scalar", "sse4", "avx2", "avx512".
std::string_view isaName(Isa isa);

// The name's target, or nullopt for an unknown name ("auto" is not a target).
std::optional<Isa> parseIsa(std::string_view name);

// Whether this CPU (and OS: AVX state saved by the kernel) can run `isa`.
bool cpuSupports(Isa isa);

// The widest target this CPU supports.
Isa bestIsa();

// Resolves a request: "auto" (or empty) -> bestIsa(); a target name -> that
// target. Throws std::invalid_argument naming `what` (e.g. "--isa" or
// "TESSERA_ISA") for an unknown name or a target this CPU lacks.
Isa resolveIsa(std::string_view request, std::string_view what);

// The target to use by default: TESSERA_ISA from the environment when set
// (resolved as above, so a bad value throws), otherwise bestIsa().
Isa defaultIsa();

}  // namespace tessera::raster
