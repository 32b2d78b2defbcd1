#include "raster/isa.h"

#include <cstdlib>
#include <stdexcept>

namespace tessera::raster {

std::string_view isaName(Isa isa) {
  switch (isa) {
    case Isa::Scalar: return "scalar";
    case Isa::Sse4: return "sse4";
    case Isa::Avx2: return "avx2";
    case Isa::Avx512: return "avx512";
  }
  return "scalar";
}

std::optional<Isa> parseIsa(std::string_view name) {
  for (Isa isa : kAllIsas) {
    if (name == isaName(isa)) return isa;
  }
  return std::nullopt;
}

bool cpuSupports(Isa isa) {
#if defined(__x86_64__) || defined(__i386__)
  // __builtin_cpu_supports also checks that the OS saves the AVX / AVX-512
  // register state (XGETBV), so a "yes" means the instructions will run.
  switch (isa) {
    case Isa::Scalar: return true;
    case Isa::Sse4: return __builtin_cpu_supports("sse4.2") && __builtin_cpu_supports("popcnt");
    case Isa::Avx2:
      return cpuSupports(Isa::Sse4) && __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") &&
             __builtin_cpu_supports("bmi") && __builtin_cpu_supports("bmi2") && __builtin_cpu_supports("f16c");
    case Isa::Avx512:
      return cpuSupports(Isa::Avx2) && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") &&
             __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl");
  }
  return false;
#else
  return isa == Isa::Scalar;
#endif
}

Isa bestIsa() {
  for (Isa isa : {Isa::Avx512, Isa::Avx2, Isa::Sse4}) {
    if (cpuSupports(isa)) return isa;
  }
  return Isa::Scalar;
}

Isa resolveIsa(std::string_view request, std::string_view what) {
  if (request.empty() || request == "auto") return bestIsa();
  const std::optional<Isa> isa = parseIsa(request);
  if (!isa) {
    throw std::invalid_argument(std::string(what) + ": unknown instruction set '" + std::string(request) +
                                "' (expected auto, scalar, sse4, avx2 or avx512)");
  }
  if (!cpuSupports(*isa)) {
    throw std::invalid_argument(std::string(what) + ": this CPU does not support " + std::string(request) +
                                " (best available: " + std::string(isaName(bestIsa())) + ")");
  }
  return *isa;
}

Isa defaultIsa() {
  const char* env = std::getenv("TESSERA_ISA");
  return env ? resolveIsa(env, "TESSERA_ISA") : bestIsa();
}

}  // namespace tessera::raster
