#include "compare/heat_map.h"

#include <algorithm>
#include <cmath>

#include "compare/float_compare.h"

namespace tessera::compare {

double heatPosition(double d) {
  if (!(d > 0)) return 0.0;  // also NaN
  return std::min(std::log2(1.0 + 255.0 * d) / 8.0, 1.0);
}

Rgb8 rampColor(double t) {
  static constexpr Rgb8 kStops[5] = {{68, 1, 84}, {59, 82, 139}, {33, 145, 140}, {94, 201, 98}, {253, 231, 37}};
  const double s = std::clamp(t, 0.0, 1.0) * 4.0;
  const int i = std::min(int(s), 3);
  const double f = s - double(i);
  Rgb8 out{};
  for (std::size_t c = 0; c < 3; ++c) {
    out[c] = std::uint8_t(std::lround(double(kStops[i][c]) * (1.0 - f) + double(kStops[i + 1][c]) * f));
  }
  return out;
}

namespace {

// The heat map of colorHeatMap and ulpHeatMap: `position(pa, pb)` is the
// ramp position of the pixel's difference, or a negative value where the
// pixel's values are all equal.
template <class Position>
Rgb8Image heatMap(const Image& a, const Image& b, const Mask& mask, const std::vector<std::uint8_t>& failing,
                  Position position) {
  Rgb8Image out{a.width, a.height, std::vector<Rgb8>(a.pixelCount())};
  const std::size_t channels = std::size_t(a.channels);
  for (std::size_t p = 0; p < a.pixelCount(); ++p) {
    if (!failing.empty() && failing[p]) {
      out.pixels[p] = kFailColor;
      continue;
    }
    if (!mask.test(p)) {
      out.pixels[p] = kNotComparedColor;
      continue;
    }
    const float* pa = &a.pixels[p * channels];
    const float* pb = &b.pixels[p * channels];
    if (const double t = position(pa, pb); t >= 0) {
      out.pixels[p] = rampColor(t);
      continue;
    }
    // Context: Rec. 709 luminance of A (its first channel if not colour).
    const double y = channels >= 3 ? 0.2126 * pa[0] + 0.7152 * pa[1] + 0.0722 * pa[2] : double(pa[0]);
    const auto grey = std::uint8_t(std::lround(16.0 + 48.0 * std::clamp(std::isnan(y) ? 0.0 : y, 0.0, 1.0)));
    out.pixels[p] = {grey, grey, grey};
  }
  return out;
}

bool sameValue(float a, float b) { return a == b || (std::isnan(a) && std::isnan(b)); }

}  // namespace

Rgb8Image colorHeatMap(const Image& a, const Image& b, const Mask& mask, const std::vector<std::uint8_t>& failing) {
  const std::size_t channels = std::size_t(a.channels);
  return heatMap(a, b, mask, failing, [&](const float* pa, const float* pb) {
    double d = 0;
    for (std::size_t c = 0; c < channels; ++c) {
      if (sameValue(pa[c], pb[c])) continue;
      const double dc = std::fabs(double(pa[c]) - double(pb[c]));
      d = std::isnan(dc) ? 1.0 : std::max(d, dc);  // NaN against a number: top of the ramp
    }
    return d > 0 ? heatPosition(d) : -1.0;
  });
}

double ulpHeatPosition(std::uint64_t u) {
  if (u == kNoUlpDistance) return 1.0;
  return std::min(std::log2(1.0 + double(u)) / 16.0, 1.0);
}

Rgb8Image ulpHeatMap(const Image& a, const Image& b, const Mask& mask, const std::vector<std::uint8_t>& failing) {
  const std::size_t channels = std::size_t(a.channels);
  return heatMap(a, b, mask, failing, [&](const float* pa, const float* pb) {
    std::uint64_t u = 0;
    for (std::size_t c = 0; c < channels; ++c) u = std::max(u, ulpDistance(pa[c], pb[c]));
    return u > 0 ? ulpHeatPosition(u) : -1.0;
  });
}

Rgb8Image idHeatMap(const IdImage& a, const IdImage& b, const std::vector<std::uint8_t>& ties) {
  checkSameSize(a.width, a.height, b.width, b.height);
  Rgb8Image out{a.width, a.height, std::vector<Rgb8>(a.ids.size())};
  for (std::size_t p = 0; p < a.ids.size(); ++p) {
    const bool inA = a.ids[p] != kNoId, inB = b.ids[p] != kNoId;
    if (!ties.empty() && ties[p]) {
      out.pixels[p] = kTieIdColor;
    } else if (inA && inB) {
      out.pixels[p] = a.ids[p] == b.ids[p] ? kSameIdColor : kOtherIdColor;
    } else if (inA) {
      out.pixels[p] = kOnlyInAColor;
    } else {
      out.pixels[p] = inB ? kOnlyInBColor : kBothEmptyColor;
    }
  }
  return out;
}

}  // namespace tessera::compare
