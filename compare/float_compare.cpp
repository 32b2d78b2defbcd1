// float_compare.cpp — the float tests of float_compare.h: one loop over the
// compared values with a metric per test.
#include "compare/float_compare.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <string>

namespace tessera::compare {
namespace {

// One threshold per channel, from one value for all or one per channel.
template <class T>
std::vector<T> perChannel(std::span<const T> threshold, int channels) {
  for (T t : threshold) {
    if (!(t >= T(0))) throw CompareError("a threshold must be >= 0");
  }
  if (threshold.size() == 1) return std::vector<T>(std::size_t(channels), threshold[0]);
  if (threshold.size() != std::size_t(channels)) {
    throw CompareError("the threshold has " + std::to_string(threshold.size()) + " values for " +
                       std::to_string(channels) + " channel(s): give one value, or one per channel");
  }
  return {threshold.begin(), threshold.end()};
}

// The position of finite `x` in the sequence of floats with every denormal
// merged into zero: 0 for ±0 and the denormals, 1 for FLT_MIN, +1 per float
// above it; negative values mirrored. (Muller's "definition 5" of ulp(x), on
// a float space without denormals, as dEQP's getPositionOfIEEEFloatWithoutDenormals.)
std::int64_t flushedPosition(float x) {
  const std::uint32_t magnitude = std::bit_cast<std::uint32_t>(x) & 0x7FFFFFFFu;
  constexpr std::uint32_t kMinNormal = 0x00800000u;  // FLT_MIN's bits
  if (magnitude < kMinNormal) return 0;             // zero or denormal
  const std::int64_t position = std::int64_t(magnitude - kMinNormal) + 1;
  return std::signbit(x) ? -position : position;
}

bool sameValue(float a, float b) { return a == b || (std::isnan(a) && std::isnan(b)); }

// Runs `metric(a, b, channel) -> {error, passes}` over the compared values;
// equal values (the same NaN or infinity too) have error 0, and a value not
// finite in one image only fails without an error figure.
struct Verdict {
  double error;
  bool passes;
};

template <class Metric>
FloatFailures runCompare(const Image& a, const Image& b, const Mask& mask, Metric metric) {
  checkSameSize(a.width, a.height, b.width, b.height);
  if (a.channels != b.channels) throw CompareError("the images have different channel counts");
  if (!mask.all()) checkSameSize(a.width, a.height, mask.width, mask.height, "the images", "the mask");
  FloatFailures r;
  r.failures.failMask.assign(a.pixelCount(), 0);
  r.maxError.assign(std::size_t(a.channels), 0.0);
  const std::size_t channels = std::size_t(a.channels), w = std::size_t(a.width);
  for (std::size_t p = 0; p < a.pixelCount(); ++p) {
    if (!mask.test(p)) continue;
    bool failed = false;
    for (std::size_t c = 0; c < channels; ++c) {
      const float va = a.pixels[p * channels + c], vb = b.pixels[p * channels + c];
      if (sameValue(va, vb)) continue;
      if (!std::isfinite(va) || !std::isfinite(vb)) {
        failed = true;
        continue;
      }
      const Verdict v = metric(va, vb, c);
      failed = failed || !v.passes;
      if (v.error > r.maxError[c]) r.maxError[c] = v.error;
      if (v.error > r.worstError) {
        r.worstError = v.error;
        r.worstX = int(p % w);
        r.worstY = int(p / w);
        r.worstChannel = int(c);
      }
    }
    if (!failed) continue;
    PixelFailures& f = r.failures;
    if (f.failing++ == 0) {
      f.firstX = int(p % w);
      f.firstY = int(p / w);
    }
    f.failMask[p] = 1;
  }
  return r;
}

}  // namespace

std::uint64_t ulpDistance(float a, float b) {
  if (sameValue(a, b)) return 0;  // also +0 against -0, and equal infinities
  if (!std::isfinite(a) || !std::isfinite(b)) return kNoUlpDistance;
  const std::int64_t d = flushedPosition(a) - flushedPosition(b);
  return std::uint64_t(d < 0 ? -d : d);
}

double relativeDifference(float a, float b) {
  if (a == b) return 0.0;
  if (!std::isfinite(a) || !std::isfinite(b)) return std::nan("");
  const double da = a, db = b;
  return std::fabs(da - db) / std::max(std::fabs(da), std::fabs(db));
}

FloatFailures floatThresholdCompare(const Image& a, const Image& b, std::span<const double> threshold,
                                    const Mask& mask) {
  const std::vector<double> t = perChannel(threshold, a.channels);
  return runCompare(a, b, mask, [&](float va, float vb, std::size_t c) {
    const double d = std::fabs(double(va) - double(vb));
    return Verdict{d, d <= t[c]};
  });
}

FloatFailures relativeThresholdCompare(const Image& a, const Image& b, std::span<const double> threshold,
                                       const Mask& mask) {
  const std::vector<double> t = perChannel(threshold, a.channels);
  return runCompare(a, b, mask, [&](float va, float vb, std::size_t c) {
    const double d = std::fabs(double(va) - double(vb));
    const double scale = std::max(std::fabs(double(va)), std::fabs(double(vb)));
    // The test is the product form (no division), so that 0 against 0 and a
    // threshold of exactly the ratio both behave as written.
    return Verdict{relativeDifference(va, vb), d <= t[c] * scale};
  });
}

FloatFailures floatUlpThresholdCompare(const Image& a, const Image& b, std::span<const std::uint32_t> threshold,
                                       const Mask& mask) {
  const std::vector<std::uint32_t> t = perChannel(threshold, a.channels);
  return runCompare(a, b, mask, [&](float va, float vb, std::size_t c) {
    const std::uint64_t d = ulpDistance(va, vb);
    return Verdict{double(d), d <= t[c]};
  });
}

}  // namespace tessera::compare
