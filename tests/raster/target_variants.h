// target_variants.h — the checks of a vectorized kernel on every
// instruction set this CPU has (lane_exp_log_test.cpp, lanes_test.cpp): the
// kernel's loop compiled for each target, and which of them can run here.
#pragma once

#include <array>

namespace tessera::testing {

// One function compiled for the default target and for SSE4.2, AVX2 and
// AVX-512 ([[gnu::target]]), with whether this CPU can run each.
template <class Fn>
struct TargetVariant {
  const char* name;
  Fn fn;
  bool supported;
};
template <class Fn>
std::array<TargetVariant<Fn>, 4> targetVariants(Fn baseline, Fn sse42, Fn avx2, Fn avx512) {
  __builtin_cpu_init();
  return {{{"FloatLanes (default target)", baseline, true},
           {"sse4.2", sse42, __builtin_cpu_supports("sse4.2") != 0},
           {"avx2", avx2, __builtin_cpu_supports("avx2") != 0},
           {"avx512", avx512,
            __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                __builtin_cpu_supports("avx512dq")}}};
}

}  // namespace tessera::testing
