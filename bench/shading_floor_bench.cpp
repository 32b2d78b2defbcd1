// The shading floor of this machine: what the lecture's per-fragment Blinn-Phong equation costs
// when nothing else is paid. One point light with attenuation 1/(a0 + a1 d + a2 d^2), shininess
// 64, over a 1920x1080 screen of structure-of-arrays eye-space positions and normals (what a
// rasterizer interpolates), vectorized by the compiler. No rasterization, no depth test, no
// interpolation, no framebuffer format: an upper bound on shading speed, against which the
// raster stage of bench/scenes/fullscreen-phong-1080p.json (the same plane, light and material)
// is read as a ratio (tools/floor_ratio.sh).
//
// Built on its own (target tessera_shading_floor_bench, bench/CMakeLists.txt) with -O3
// -ffast-math -fopenmp-simd and -march=native, linked with libmvec for glibc's vector powf. The
// fast-math flags are the point: the floor is the fastest this loop can run on this CPU
// (approximate reciprocals and square roots allowed, FMA contraction, vector powf), not the
// reference math. Tessera's own shaders keep exact, correctly rounded arithmetic without FMA
// (docs/simd.md), so a ratio near 1 is out of reach by design. It links no Tessera library.
// With the whole shininess 64 a compile-time constant, -ffast-math lets GCC 12 expand powf into
// six squarings (as Tessera's own kernel does for whole exponents; 64.5 also takes a square
// root), so libmvec's 16-lane powf is linked but called only for other exponents (64.3 calls it).
//
// Does not: check the colours against Tessera's (the checksum only keeps the stores alive).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <thread>
#include <vector>

namespace {

constexpr std::size_t kWidth = 1920;
constexpr std::size_t kHeight = 1080;
constexpr std::size_t kPixels = kWidth * kHeight;

// Inputs and outputs as separate arrays per component, so the loop below loads and stores
// whole vectors with no shuffles.
struct ShadingArrays {
  std::vector<float> px, py, pz;  // eye-space position
  std::vector<float> nx, ny, nz;  // eye-space normal, not normalized
  std::vector<float> r, g, b;     // shaded colour
};

// A dome seen from 4 units away: every pixel lit, normals varying across the screen.
ShadingArrays makeScreen() {
  ShadingArrays s;
  for (auto* v : {&s.px, &s.py, &s.pz, &s.nx, &s.ny, &s.nz, &s.r, &s.g, &s.b}) v->resize(kPixels);
  for (std::size_t i = 0; i < kPixels; ++i) {
    const float u = static_cast<float>(i % kWidth) / kWidth - 0.5f;
    const float w = static_cast<float>(i / kWidth) / kHeight - 0.5f;
    s.px[i] = u;
    s.py[i] = w;
    s.pz[i] = -4.f + 0.5f * std::sqrt(std::max(0.f, 1 - u * u - w * w));
    s.nx[i] = u;
    s.ny[i] = w;
    s.nz[i] = std::sqrt(std::max(0.01f, 1 - u * u - w * w));
  }
  return s;
}

// The lecture's equation for one point light, Blinn's half vector, per pixel in [begin, end).
void shadeRange(ShadingArrays& s, std::size_t begin, std::size_t end) {
  const float lx = 2.5f, ly = 2.5f, lz = -0.15f;  // light position, eye space
  const float ka = 0.2f, kdr = 1.f, kdg = 0.8f, kdb = 0.f, ks = 1.f, shininess = 64.f;
  const float La = 0.2f, Ld = 1.f, Ls = 1.f, globalAmbient = 0.2f;
  const float a0 = 1.f, a1 = 0.05f, a2 = 0.01f;  // attenuation 1/(a0 + a1 d + a2 d^2)
  const float* __restrict px = s.px.data();
  const float* __restrict py = s.py.data();
  const float* __restrict pz = s.pz.data();
  const float* __restrict nx = s.nx.data();
  const float* __restrict ny = s.ny.data();
  const float* __restrict nz = s.nz.data();
  float* __restrict R = s.r.data();
  float* __restrict G = s.g.data();
  float* __restrict B = s.b.data();
#pragma omp simd
  for (std::size_t i = begin; i < end; ++i) {
    // n: the interpolated normal, renormalized
    const float nInv = 1.f / std::sqrt(nx[i] * nx[i] + ny[i] * ny[i] + nz[i] * nz[i]);
    const float Nx = nx[i] * nInv, Ny = ny[i] * nInv, Nz = nz[i] * nInv;
    // l and d: towards the light, and its distance
    float Lx = lx - px[i], Ly = ly - py[i], Lz = lz - pz[i];
    const float d = std::sqrt(Lx * Lx + Ly * Ly + Lz * Lz);
    const float dInv = 1.f / d;
    Lx *= dInv;
    Ly *= dInv;
    Lz *= dInv;
    // v: towards the eye at the origin; h = (l + v) / |l + v|
    const float vInv = 1.f / std::sqrt(px[i] * px[i] + py[i] * py[i] + pz[i] * pz[i]);
    const float Hx = Lx - px[i] * vInv, Hy = Ly - py[i] * vInv, Hz = Lz - pz[i] * vInv;
    const float hInv = 1.f / std::sqrt(Hx * Hx + Hy * Hy + Hz * Hz);
    const float nDotL = std::max(Nx * Lx + Ny * Ly + Nz * Lz, 0.f);
    const float nDotH = std::max((Nx * Hx + Ny * Hy + Nz * Hz) * hInv, 0.f);
    const float specular = powf(nDotH, shininess);
    const float attenuation = 1.f / (a0 + a1 * d + a2 * d * d);
    const float ambient = ka * La + ka * globalAmbient;
    R[i] = std::min(ambient + attenuation * (kdr * Ld * nDotL + ks * Ls * specular), 1.f);
    G[i] = std::min(ambient + attenuation * (kdg * Ld * nDotL + ks * Ls * specular), 1.f);
    B[i] = std::min(ambient + attenuation * (kdb * Ld * nDotL + ks * Ls * specular), 1.f);
  }
}

// One frame: the screen split into `threads` equal ranges, one std::thread each (started and
// joined per frame, as a renderer's frame would fork and join).
void BM_ShadingFloor_BlinnPhong1080p(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  static ShadingArrays screen = makeScreen();
  for (auto _ : state) {
    std::vector<std::thread> workers;
    for (int k = 0; k < threads; ++k) {
      workers.emplace_back([k, threads] {
        shadeRange(screen, kPixels * k / threads, kPixels * (k + 1) / threads);
      });
    }
    for (auto& t : workers) t.join();
    benchmark::DoNotOptimize(screen.r.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * kPixels));
  float checksum = 0;
  for (std::size_t i = 0; i < kPixels; i += 997) checksum += screen.r[i] + screen.g[i] + screen.b[i];
  state.counters["checksum"] = checksum;
}

// The same frame with every thread shading one tile-sized block of 64 x 64 pixels (the dome's
// middle, its own copy per thread) over and over, as many pixels as the screen: the inputs and
// outputs stay in the core's caches (9 arrays of 16 KB), as a tiled rasterizer's tile does. The
// whole-screen floor above streams 75 MB a frame through memory, so on a slow-memory minute it
// reads slower than a tile loop that does more (tools/floor_ratio.sh prints both).
constexpr std::size_t kBlockPixels = 64 * 64;

ShadingArrays makeBlock() {
  const ShadingArrays screen = makeScreen();
  ShadingArrays block;
  for (auto* v : {&block.px, &block.py, &block.pz, &block.nx, &block.ny, &block.nz, &block.r, &block.g, &block.b}) {
    v->resize(kBlockPixels);
  }
  const std::size_t x0 = kWidth / 2 - 32, y0 = kHeight / 2 - 32;
  for (std::size_t y = 0; y < 64; ++y) {
    for (std::size_t x = 0; x < 64; ++x) {
      const std::size_t from = (y0 + y) * kWidth + x0 + x, to = y * 64 + x;
      block.px[to] = screen.px[from];
      block.py[to] = screen.py[from];
      block.pz[to] = screen.pz[from];
      block.nx[to] = screen.nx[from];
      block.ny[to] = screen.ny[from];
      block.nz[to] = screen.nz[from];
    }
  }
  return block;
}

void BM_ShadingFloor_BlinnPhong1080pInCache(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  static std::vector<ShadingArrays> blocks;  // one per thread
  while (blocks.size() < static_cast<std::size_t>(threads)) blocks.push_back(makeBlock());
  const std::size_t blockCount = (kPixels + kBlockPixels - 1) / kBlockPixels;  // 507: the screen's pixels, rounded up
  for (auto _ : state) {
    std::vector<std::thread> workers;
    for (int k = 0; k < threads; ++k) {
      workers.emplace_back([k, threads, blockCount] {
        for (std::size_t b = blockCount * k / threads; b < blockCount * (k + 1) / threads; ++b) {
          shadeRange(blocks[k], 0, kBlockPixels);
          benchmark::ClobberMemory();
        }
      });
    }
    for (auto& t : workers) t.join();
    benchmark::DoNotOptimize(blocks.front().r.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * blockCount * kBlockPixels));
}

// 15 single frames per thread count, reported as their mean, median, spread and minimum: the
// machine this was written on is shared, and a floor read in one minute may be 1.5x that of the
// next, which is why tools/floor_ratio.sh alternates it with the render it is compared with.
void frameSettings(benchmark::internal::Benchmark* b) {
  b->ArgName("threads")
      ->Arg(1)
      ->Arg(2)
      ->Unit(benchmark::kMillisecond)
      ->UseRealTime()
      ->Iterations(1)
      ->Repetitions(15)
      ->ReportAggregatesOnly(true)
      ->ComputeStatistics("min", [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); });
}
BENCHMARK(BM_ShadingFloor_BlinnPhong1080p)->Apply(frameSettings);
BENCHMARK(BM_ShadingFloor_BlinnPhong1080pInCache)->Apply(frameSettings);

}  // namespace

BENCHMARK_MAIN();
