// pow_bench.cpp — pow per 8-pixel packet: std::pow per lane (what lanesPow
// was) against raster::lanesPow (raster/lane_exp_log.h), the latter as the
// default build compiles it (x86-64 baseline: SSE2, where GCC keeps the
// kernel scalar per lane) and compiled for SSE4.2, AVX2 and AVX-512 as the
// per-ISA kernels will be. A float-only variant of the same algorithm shape
// (no double intermediates; not accurate, see below) shows what the double
// precision costs. Inputs: the specular term's, base in [0, 1], shininess
// in [1, 128]. Items are lanes (8 per packet).
#include <bit>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "raster/lane_exp_log.h"
#include "raster/lanes.h"

namespace {

using tessera::raster::FloatLanes;
using tessera::raster::kLanes;

constexpr int kPackets = 512;

struct Inputs {
  std::vector<FloatLanes> base, exponent;
};

const Inputs& inputs() {
  static const Inputs in = [] {
    Inputs r;
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (int p = 0; p < kPackets; ++p) {
      FloatLanes b, e;
      for (int i = 0; i < kLanes; ++i) b[i] = unit(rng), e[i] = 1.0f + 127.0f * unit(rng);
      r.base.push_back(b);
      r.exponent.push_back(e);
    }
    return r;
  }();
  return in;
}

template <class Fn>
void runPackets(benchmark::State& state, Fn&& fn) {
  const Inputs& in = inputs();
  FloatLanes out;
  for (auto _ : state) {
    for (int p = 0; p < kPackets; ++p) {
      fn(in.base[p], in.exponent[p], out);
      benchmark::DoNotOptimize(out);
    }
  }
  state.SetItemsProcessed(state.iterations() * kPackets * kLanes);
}

void BM_Pow_StdPowPerLane(benchmark::State& state) {
  runPackets(state, [](const FloatLanes& b, const FloatLanes& e, FloatLanes& r) {
    for (int i = 0; i < kLanes; ++i) r[i] = std::pow(b[i], e[i]);
  });
}
BENCHMARK(BM_Pow_StdPowPerLane);

void BM_Pow_LanesPow(benchmark::State& state) {
  runPackets(state, [](const FloatLanes& b, const FloatLanes& e, FloatLanes& r) { r = tessera::raster::lanesPow(b, e); });
}
BENCHMARK(BM_Pow_LanesPow);

// The per-lane loop of lanesPow compiled for one instruction set.
#define TESSERA_POW_FOR_ISA(name, isa)                                                                      \
  [[gnu::target(isa), gnu::noinline]] void name(const FloatLanes& b, const FloatLanes& e, FloatLanes& r) { \
    for (int i = 0; i < kLanes; ++i) r.v[i] = tessera::raster::powLane(b.v[i], e.v[i]);                   \
  }
TESSERA_POW_FOR_ISA(powSse42, "sse4.2")
TESSERA_POW_FOR_ISA(powAvx2, "avx2")
TESSERA_POW_FOR_ISA(powAvx512, "avx512f,avx512vl,avx512dq")
#undef TESSERA_POW_FOR_ISA

enum class Isa { kSse42, kAvx2, kAvx512 };

bool supported(Isa isa) {
  __builtin_cpu_init();
  switch (isa) {
    case Isa::kSse42: return __builtin_cpu_supports("sse4.2");
    case Isa::kAvx2: return __builtin_cpu_supports("avx2");
    default:
      return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512dq");
  }
}

template <auto kFn, Isa kIsa>
void BM_Pow_LanesPowFor(benchmark::State& state) {
  if (!supported(kIsa)) {
    state.SkipWithError("not supported by this CPU");
    return;
  }
  runPackets(state, kFn);
}
BENCHMARK_TEMPLATE(BM_Pow_LanesPowFor, powSse42, Isa::kSse42)->Name("BM_Pow_LanesPow/sse4.2");
BENCHMARK_TEMPLATE(BM_Pow_LanesPowFor, powAvx2, Isa::kAvx2)->Name("BM_Pow_LanesPow/avx2");
BENCHMARK_TEMPLATE(BM_Pow_LanesPowFor, powAvx512, Isa::kAvx512)->Name("BM_Pow_LanesPow/avx512");

// For comparison only: exp2(e * log2 x) with the same reductions and
// polynomial shapes, all in float (Taylor coefficients rounded to float).
// Its error grows with |e log2 x| (log2 x carries ~2^-24 relative error that
// e multiplies): up to ~250 ULP measured on normal bases (denormal bases are
// not handled). That is what the double intermediates remove.
[[gnu::always_inline]] inline float floatOnlyPow(float x, float e) {
  const std::uint32_t offset = std::bit_cast<std::uint32_t>(x) - 0x3f3504f3u;  // sqrt(1/2)
  const float k = float(std::int32_t(offset) >> 23);
  const float m = std::bit_cast<float>((offset & 0x007fffffu) + 0x3f3504f3u);
  const float s = (m - 1.0f) / (m + 1.0f), z = s * s;
  const float log2m = s * (2.8853900817779268f + z * (0.9617966939259756f + z * (0.5770780163555854f + z * 0.4121985831f)));
  float y = e * (k + log2m);
  y = tessera::raster::exp_log_detail::select(y < -150.0f, -150.0f, y);
  const float n = (y + 0x1.8p23f) - 0x1.8p23f, r = y - n;
  const float p = 1.0f + r * (0.6931471806f + r * (0.2402265070f + r * (0.0555041087f + r * (0.0096181291f + r * 0.0013333558f))));
  // 2^n in two factors so that n down to -150 stays representable.
  const std::int32_t ni = std::int32_t(n);
  const float half1 = std::bit_cast<float>(std::uint32_t((ni >> 1) + 127) << 23);
  const float half2 = std::bit_cast<float>(std::uint32_t((ni - (ni >> 1)) + 127) << 23);
  return p * half1 * half2;
}

// The lighting's pow with a per-draw whole exponent (shininess 64: six
// squarings and one product in double, lanesPowUniformExponent), per ISA,
// against the unit-base kernel it replaces for such exponents.
#define TESSERA_UNIFORM_POW_FOR_ISA(name, isa, kernel)                                                        \
  [[gnu::target(isa), gnu::noinline]] void name(const FloatLanes& b, const FloatLanes&, FloatLanes& r) {     \
    r = kernel;                                                                                              \
  }
TESSERA_UNIFORM_POW_FOR_ISA(wholeAvx2, "avx2", tessera::raster::lanesPowUniformExponent(b, 64.0f))
TESSERA_UNIFORM_POW_FOR_ISA(wholeAvx512, "avx512f,avx512vl,avx512dq", tessera::raster::lanesPowUniformExponent(b, 64.0f))
TESSERA_UNIFORM_POW_FOR_ISA(unitBaseAvx2, "avx2", tessera::raster::lanesPowUnitBase(b, FloatLanes(64.0f)))
TESSERA_UNIFORM_POW_FOR_ISA(unitBaseAvx512, "avx512f,avx512vl,avx512dq", tessera::raster::lanesPowUnitBase(b, FloatLanes(64.0f)))
#undef TESSERA_UNIFORM_POW_FOR_ISA
BENCHMARK_TEMPLATE(BM_Pow_LanesPowFor, wholeAvx2, Isa::kAvx2)->Name("BM_Pow_WholeExponent/e:64/avx2");
BENCHMARK_TEMPLATE(BM_Pow_LanesPowFor, wholeAvx512, Isa::kAvx512)->Name("BM_Pow_WholeExponent/e:64/avx512");
BENCHMARK_TEMPLATE(BM_Pow_LanesPowFor, unitBaseAvx2, Isa::kAvx2)->Name("BM_Pow_UnitBase/e:64/avx2");
BENCHMARK_TEMPLATE(BM_Pow_LanesPowFor, unitBaseAvx512, Isa::kAvx512)->Name("BM_Pow_UnitBase/e:64/avx512");

[[gnu::target("avx2"), gnu::noinline]] void floatOnlyAvx2(const FloatLanes& b, const FloatLanes& e, FloatLanes& r) {
  for (int i = 0; i < kLanes; ++i) r.v[i] = floatOnlyPow(b.v[i], e.v[i]);
}
void BM_Pow_FloatOnlyForComparison(benchmark::State& state) {
  if (!supported(Isa::kAvx2)) {
    state.SkipWithError("not supported by this CPU");
    return;
  }
  runPackets(state, floatOnlyAvx2);
}
BENCHMARK(BM_Pow_FloatOnlyForComparison)->Name("BM_Pow_FloatOnlyForComparison/avx2");

}  // namespace
