// Sanitizer builds only (shading/CMakeLists.txt): the SSE4 and AVX2 tables
// of the built-in fragment shaders are the scalar target's.
//
// Why: under ASan and TSan the kernel entries are compiled without
// `flatten` (raster/kernel_targets.h), so the scalar, SSE4 and AVX2 entries
// run the same baseline-compiled bodies at the same 8-lane packet width;
// their translation units differ only in the target attribute of a
// one-line entry, and each took GCC over a minute under the sanitizers.
// Sharing the scalar table keeps every code path the sanitizers can tell
// apart: the 8-lane packets (scalar) and the 16-lane ones (the AVX-512
// table, still compiled). The Release suite runs the real per-target
// tables, and its cross-target identity tests compare them.
#include "shading/builtin_shaders.h"

namespace tessera::shading {

namespace sse4 {
const ShadeKernelTable& shadeKernels() { return scalar::shadeKernels(); }
const FastShadeKernelTable& fastShadeKernels() { return scalar::fastShadeKernels(); }
}  // namespace sse4

namespace avx2 {
const ShadeKernelTable& shadeKernels() { return scalar::shadeKernels(); }
const FastShadeKernelTable& fastShadeKernels() { return scalar::fastShadeKernels(); }
}  // namespace avx2

}  // namespace tessera::shading
