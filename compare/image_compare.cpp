#include "compare/image_compare.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>

#include "image/image_codec.h"

namespace tessera::compare {
namespace {

std::string sizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

std::string layoutText(const Image& image) {
  std::string s = std::to_string(image.channels) + " channel(s)";
  if (!image.channelNames.empty()) {
    s += " (";
    for (std::size_t c = 0; c < image.channelNames.size(); ++c) s += (c ? "," : "") + image.channelNames[c];
    s += ")";
  }
  return s;
}

// The first `channels` channels of `image`.
Image leadingChannels(const Image& image, int channels) {
  Image out;
  out.width = image.width;
  out.height = image.height;
  out.channels = channels;
  out.channelNames.assign(image.channelNames.begin(),
                          image.channelNames.begin() + std::min<std::ptrdiff_t>(channels, image.channelNames.size()));
  out.alphaChannel = image.alphaChannel < channels ? image.alphaChannel : -1;
  out.pixels.resize(image.pixelCount() * std::size_t(channels));
  for (std::size_t p = 0; p < image.pixelCount(); ++p) {
    for (int c = 0; c < channels; ++c) {
      out.pixels[p * std::size_t(channels) + std::size_t(c)] = image.pixels[p * std::size_t(image.channels) + std::size_t(c)];
    }
  }
  return out;
}

bool sameValue(float a, float b) { return a == b || (std::isnan(a) && std::isnan(b)); }

// Records pixel `p` of a row-major image of width `w` as failing.
void fail(PixelFailures& f, std::size_t p, int w) {
  if (f.failing == 0) {
    f.firstX = int(p % std::size_t(w));
    f.firstY = int(p / std::size_t(w));
  }
  ++f.failing;
  f.failMask[p] = 1;
}

PixelFailures noFailures(const Image& a) {
  PixelFailures f;
  f.failMask.assign(a.pixelCount(), 0);
  return f;
}

// All values of `image` as toUnorm8 bytes, interleaved as the image.
std::vector<std::uint8_t> quantizeUnorm8(const Image& image) {
  std::vector<std::uint8_t> q(image.pixels.size());
  for (std::size_t i = 0; i < q.size(); ++i) q[i] = std::uint8_t(compare::toUnorm8(image.pixels[i]));
  return q;
}

// One threshold per channel, from one value for all or one per channel.
std::vector<int> perChannel(std::span<const int> threshold, int channels) {
  for (int t : threshold) {
    if (t < 0) throw CompareError("a threshold must be >= 0");
  }
  if (threshold.size() == 1) return std::vector<int>(std::size_t(channels), threshold[0]);
  if (threshold.size() != std::size_t(channels)) {
    throw CompareError("the threshold has " + std::to_string(threshold.size()) + " values for " +
                       std::to_string(channels) + " channel(s): give one value, or one per channel");
  }
  return {threshold.begin(), threshold.end()};
}

// The compares below assume this (the command checks it first, with names).
void requireComparable(const Image& a, const Image& b, const Mask& mask) {
  checkSameSize(a.width, a.height, b.width, b.height);
  if (a.channels != b.channels) throw CompareError("the images have different channel counts");
  if (!mask.all()) checkSameSize(a.width, a.height, mask.width, mask.height, "the images", "the mask");
}

// dEQP's per-pixel match: every channel within its threshold.
bool withinThreshold(const std::uint8_t* p, const std::uint8_t* q, const std::vector<int>& threshold) {
  for (std::size_t c = 0; c < threshold.size(); ++c) {
    if (std::abs(int(p[c]) - int(q[c])) > threshold[c]) return false;
  }
  return true;
}

// --- Statistics through ImageBufAlgo::compare (in the image module) --------

ErrorStats toErrorStats(const codec::CompareResult& r, double rescale) {
  ErrorStats s;
  // ImageBufAlgo::compare divides its sums by every value in the ROI;
  // masked-out pixels are zero in both copies, so they add nothing to the
  // sums, and the means over the compared pixels are the image's means times
  // pixels / compared pixels.
  s.meanAbs = r.meanError * rescale;
  s.rmse = r.rmsError * std::sqrt(rescale);
  s.psnr = s.rmse > 0 ? 20.0 * std::log10(1.0 / s.rmse) : std::numeric_limits<double>::infinity();
  s.maxAbs = r.maxError;
  if (r.maxError > 0) {
    s.worstX = r.maxX;
    s.worstY = r.maxY;
    s.worstChannel = r.maxC;
  }
  return s;
}

// --- Fuzzy compare (tcuFuzzyImageCompare.cpp) ------------------------------

constexpr int kFuzzyMinError = 4;  // dEQP MIN_ERR_THRESHOLD: per-channel differences up to 4 are free

using Rgba8 = std::array<std::uint8_t, 4>;

struct Rgba8Image {
  int width = 0, height = 0;
  std::vector<Rgba8> pixels;
  const Rgba8& at(int x, int y) const { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

// dEQP roundToUint8Sat: round half up, saturate.
std::uint8_t roundToUint8Sat(float v) { return std::uint8_t(std::clamp(int(v + 0.5f), 0, 255)); }

Rgba8Image toRgba8(const Image& image) {
  if (image.channels != 3 && image.channels != 4) {
    throw CompareError("the fuzzy compare needs RGB or RGBA images (dEQP's fuzzyCompare supports only those), not " +
                       layoutText(image));
  }
  Rgba8Image out{image.width, image.height, std::vector<Rgba8>(image.pixelCount())};
  for (std::size_t p = 0; p < out.pixels.size(); ++p) {
    for (int c = 0; c < 4; ++c) {
      out.pixels[p][std::size_t(c)] =
          c < image.channels ? std::uint8_t(compare::toUnorm8(image.pixels[p * std::size_t(image.channels) + std::size_t(c)]))
                             : std::uint8_t(255);
    }
  }
  return out;
}

// One pass of dEQP's separableConvolve with the kernel {0.1, 0.8, 0.1},
// along x (dx = 1) or y (dx = 0), coordinates clamped to the image, the sum
// accumulated in float in dEQP's order and rounded to 8 bits.
Rgba8Image blurPass(const Rgba8Image& src, bool alongX) {
  static constexpr float kKernel[3] = {0.1f, 0.8f, 0.1f};
  Rgba8Image dst{src.width, src.height, std::vector<Rgba8>(src.pixels.size())};
  for (int y = 0; y < src.height; ++y) {
    for (int x = 0; x < src.width; ++x) {
      std::array<float, 4> sum{};
      for (int k = 0; k < 3; ++k) {
        const int sx = alongX ? std::clamp(x + k - 1, 0, src.width - 1) : x;
        const int sy = alongX ? y : std::clamp(y + k - 1, 0, src.height - 1);
        const Rgba8& p = src.at(sx, sy);
        for (int c = 0; c < 4; ++c) sum[std::size_t(c)] += float(p[std::size_t(c)]) * kKernel[2 - k];
      }
      Rgba8& out = dst.pixels[std::size_t(y) * std::size_t(dst.width) + std::size_t(x)];
      for (int c = 0; c < 4; ++c) out[std::size_t(c)] = roundToUint8Sat(sum[std::size_t(c)]);
    }
  }
  return dst;
}

Rgba8Image fuzzyBlur(const Rgba8Image& image) { return blurPass(blurPass(image, true), false); }

// dEQP colorDistSquared: per channel max(|d| - 4, 0), squared, summed.
std::uint32_t colorDistSquared(const Rgba8& p, const Rgba8& q) {
  std::uint32_t sum = 0;
  for (int c = 0; c < 4; ++c) {
    const int d = std::max(std::abs(int(p[std::size_t(c)]) - int(q[std::size_t(c)])) - kFuzzyMinError, 0);
    sum += std::uint32_t(d * d);
  }
  return sum;
}

// dEQP bilinearSample: (u, v) in pixel units with pixel centres at +0.5,
// coordinates clamped, each channel rounded to 8 bits.
Rgba8 bilinearSample(const Rgba8Image& img, float u, float v) {
  const int x0 = int(std::floor(u - 0.5f)), y0 = int(std::floor(v - 0.5f));
  const float a = (u - 0.5f) - std::floor(u - 0.5f), b = (v - 0.5f) - std::floor(v - 0.5f);
  const int i0 = std::clamp(x0, 0, img.width - 1), i1 = std::clamp(x0 + 1, 0, img.width - 1);
  const int j0 = std::clamp(y0, 0, img.height - 1), j1 = std::clamp(y0 + 1, 0, img.height - 1);
  const Rgba8 &p00 = img.at(i0, j0), &p10 = img.at(i1, j0), &p01 = img.at(i0, j1), &p11 = img.at(i1, j1);
  Rgba8 out{};
  for (std::size_t c = 0; c < 4; ++c) {
    const float f = float(p00[c]) * (1.0f - a) * (1.0f - b) + float(p10[c]) * a * (1.0f - b) +
                    float(p01[c]) * (1.0f - a) * b + float(p11[c]) * a * b;
    out[c] = roundToUint8Sat(f);
  }
  return out;
}

// dEQP distSquaredToNeighbor: the smallest distance from `pixel` to
// `surface` at (x, y), its 8 neighbours inside the image, and bilinear
// samples in the square between the neighbours' centres. Our samples: a
// fixed grid at quarter-pixel steps (offsets -1 .. +1 from the centre),
// leaving out the 9 pixel centres already tried.
std::uint32_t distSquaredToNeighbour(const Rgba8& pixel, const Rgba8Image& surface, int x, int y) {
  std::uint32_t best = colorDistSquared(pixel, surface.at(x, y));
  for (int dy = -1; dy <= 1 && best != 0; ++dy) {
    for (int dx = -1; dx <= 1 && best != 0; ++dx) {
      const int sx = x + dx, sy = y + dy;
      if (sx < 0 || sy < 0 || sx >= surface.width || sy >= surface.height) continue;
      best = std::min(best, colorDistSquared(pixel, surface.at(sx, sy)));
    }
  }
  for (int j = 0; j <= 8 && best != 0; ++j) {
    for (int i = 0; i <= 8 && best != 0; ++i) {
      if (i % 4 == 0 && j % 4 == 0) continue;  // a pixel centre
      const float u = float(x) + 0.5f + float(i - 4) * 0.25f;
      const float v = float(y) + 0.5f + float(j - 4) * 0.25f;
      best = std::min(best, colorDistSquared(pixel, bilinearSample(surface, u, v)));
    }
  }
  return best;
}

}  // namespace

std::size_t Mask::count(std::size_t pixelCount) const {
  if (covered.empty()) return pixelCount;
  return std::size_t(std::count_if(covered.begin(), covered.end(), [](std::uint8_t m) { return m != 0; }));
}

void checkSameSize(int widthA, int heightA, int widthB, int heightB, const std::string& nameA,
                   const std::string& nameB) {
  if (widthA != widthB || heightA != heightB) {
    throw CompareError(nameA + " is " + sizeText(widthA, heightA) + " but " + nameB + " is " +
                       sizeText(widthB, heightB) + ": the images must have the same size");
  }
}

void matchChannelLayouts(Image& a, Image& b, const std::string& nameA, const std::string& nameB) {
  if (a.channels == b.channels) return;
  // RGBA against RGB: compare the colour channels.
  Image& wider = a.channels > b.channels ? a : b;
  const Image& narrower = a.channels > b.channels ? b : a;
  if (wider.channels == 4 && narrower.channels == 3 && wider.alphaChannel == 3) {
    wider = leadingChannels(wider, 3);
    return;
  }
  throw CompareError(nameA + " has " + layoutText(a) + " but " + nameB + " has " + layoutText(b) +
                     ": the channel layouts must match (or be RGBA and RGB)");
}

Mask maskFromAlpha(const Image& a, const Image& b, const std::string& nameA, const std::string& nameB) {
  checkSameSize(a.width, a.height, b.width, b.height, nameA, nameB);
  for (const auto& [image, name] : {std::pair{&a, &nameA}, std::pair{&b, &nameB}}) {
    if (image->alphaChannel < 0) {
      throw CompareError(*name + " has no alpha channel (" + layoutText(*image) + "), so --mask alpha cannot apply");
    }
  }
  Mask m{a.width, a.height, std::vector<std::uint8_t>(a.pixelCount())};
  for (std::size_t p = 0; p < a.pixelCount(); ++p) {
    const float alphaA = a.pixels[p * std::size_t(a.channels) + std::size_t(a.alphaChannel)];
    const float alphaB = b.pixels[p * std::size_t(b.channels) + std::size_t(b.alphaChannel)];
    m.covered[p] = alphaA > 0.0f && alphaB > 0.0f;
  }
  return m;
}

Mask maskFromIds(const IdImage& a, const IdImage& b, const std::string& nameA, const std::string& nameB) {
  checkSameSize(a.width, a.height, b.width, b.height, nameA, nameB);
  Mask m{a.width, a.height, std::vector<std::uint8_t>(a.ids.size())};
  for (std::size_t p = 0; p < a.ids.size(); ++p) m.covered[p] = a.ids[p] != kNoId && b.ids[p] != kNoId;
  return m;
}

Mask maskFromSameIds(const IdImage& a, const IdImage& b, const std::string& nameA, const std::string& nameB) {
  Mask m = maskFromIds(a, b, nameA, nameB);
  for (std::size_t p = 0; p < a.ids.size(); ++p) m.covered[p] = m.covered[p] && a.ids[p] == b.ids[p];
  return m;
}

Mask intersectMasks(const Mask& m, const Mask& n) {
  if (m.all()) return n;
  if (n.all()) return m;
  checkSameSize(m.width, m.height, n.width, n.height, "the first mask", "the second mask");
  Mask out{m.width, m.height, std::vector<std::uint8_t>(m.covered.size())};
  for (std::size_t p = 0; p < m.covered.size(); ++p) out.covered[p] = m.covered[p] && n.covered[p];
  return out;
}

NonFinite findNonFiniteMismatches(const Image& a, const Image& b, const Mask& mask) {
  requireComparable(a, b, mask);
  NonFinite nf;
  const std::size_t channels = std::size_t(a.channels);
  for (std::size_t p = 0; p < a.pixelCount(); ++p) {
    if (!mask.test(p)) continue;
    bool mismatch = false;
    for (std::size_t c = 0; c < channels && !mismatch; ++c) {
      const float va = a.pixels[p * channels + c], vb = b.pixels[p * channels + c];
      mismatch = (!std::isfinite(va) || !std::isfinite(vb)) && !sameValue(va, vb);
    }
    if (!mismatch) continue;
    if (nf.count == 0) {
      nf.pixels.assign(a.pixelCount(), 0);
      nf.firstX = int(p % std::size_t(a.width));
      nf.firstY = int(p / std::size_t(a.width));
    }
    ++nf.count;
    nf.pixels[p] = 1;
  }
  return nf;
}

ImageStats computeStats(const Image& a, const Image& b, const Mask& mask, const NonFinite& nonFinite,
                        std::span<const double> thresholds) {
  requireComparable(a, b, mask);
  const std::size_t pixels = a.pixelCount(), channels = std::size_t(a.channels);
  // Copies in which every pixel left out (masked out, or a non-finite
  // mismatch) is 0 in both, and so is every non-finite value that the other
  // image shares (NaN against NaN is no difference).
  std::vector<float> copyA(a.pixels.size()), copyB(b.pixels.size());
  ImageStats stats;
  for (std::size_t p = 0; p < pixels; ++p) {
    if (!mask.test(p) || (nonFinite.count != 0 && nonFinite.pixels[p])) continue;
    ++stats.comparedPixels;
    for (std::size_t c = 0; c < channels; ++c) {
      const float va = a.pixels[p * channels + c], vb = b.pixels[p * channels + c];
      const bool finite = std::isfinite(va) && std::isfinite(vb);
      copyA[p * channels + c] = finite ? va : 0.0f;
      copyB[p * channels + c] = finite ? vb : 0.0f;
    }
  }
  stats.channels.resize(channels);
  for (double t : thresholds) stats.overThreshold.push_back({t, 0, 0.0});
  if (stats.comparedPixels == 0) return stats;

  const codec::Codec& codec = codec::imageCodec();
  codec::CompareRequest request;
  request.a = copyA.data();
  request.b = copyB.data();
  request.width = a.width;
  request.height = a.height;
  request.channels = a.channels;
  const double rescale = double(pixels) / double(stats.comparedPixels);
  stats.overall = toErrorStats(codec.compare(request), rescale);
  for (std::size_t c = 0; c < channels; ++c) {
    codec::CompareRequest channel = request;
    channel.channelBegin = int(c);
    channel.channelEnd = int(c) + 1;
    stats.channels[c] = toErrorStats(codec.compare(channel), rescale);
  }
  for (ThresholdCount& tc : stats.overThreshold) {
    // failCount counts the pixels with some channel over failThreshold (strictly).
    codec::CompareRequest counted = request;
    counted.failThreshold = counted.warnThreshold = float(tc.threshold > 0 ? tc.threshold + kThresholdSlack : 0.0);
    tc.pixels = codec.compare(counted).failCount;
    tc.share = double(tc.pixels) / double(stats.comparedPixels);
  }
  return stats;
}

int toUnorm8(float v) {
  const float c = v > 0.0f ? (v < 1.0f ? v : 1.0f) : 0.0f;  // NaN -> 0
  return int(std::lround(double(c) * 255.0));
}

PixelFailures exactCompare(const Image& a, const Image& b, const Mask& mask) {
  requireComparable(a, b, mask);
  PixelFailures f = noFailures(a);
  const std::size_t channels = std::size_t(a.channels);
  for (std::size_t p = 0; p < a.pixelCount(); ++p) {
    if (!mask.test(p)) continue;
    for (std::size_t c = 0; c < channels; ++c) {
      if (!sameValue(a.pixels[p * channels + c], b.pixels[p * channels + c])) {
        fail(f, p, a.width);
        break;
      }
    }
  }
  return f;
}

PixelFailures intThresholdCompare(const Image& a, const Image& b, std::span<const int> threshold, const Mask& mask) {
  requireComparable(a, b, mask);
  const std::vector<int> t = perChannel(threshold, a.channels);
  const std::vector<std::uint8_t> qa = quantizeUnorm8(a), qb = quantizeUnorm8(b);
  const std::size_t channels = std::size_t(a.channels);
  PixelFailures f = noFailures(a);
  for (std::size_t p = 0; p < a.pixelCount(); ++p) {
    if (mask.test(p) && !withinThreshold(&qa[p * channels], &qb[p * channels], t)) fail(f, p, a.width);
  }
  return f;
}

PixelFailures intThresholdPositionDeviationCompare(const Image& a, const Image& b, std::span<const int> threshold,
                                                   int maxDeviation, const Mask& mask) {
  requireComparable(a, b, mask);
  if (maxDeviation < 0) throw CompareError("the position deviation must be >= 0");
  const std::vector<int> t = perChannel(threshold, a.channels);
  const std::vector<std::uint8_t> qa = quantizeUnorm8(a), qb = quantizeUnorm8(b);
  const std::size_t channels = std::size_t(a.channels), w = std::size_t(a.width);
  const int n = maxDeviation;
  // Does `pixel` match some value of `other` within n of (x, y)?
  auto foundNear = [&](const std::uint8_t* pixel, const std::vector<std::uint8_t>& other, int x, int y) {
    for (int sy = std::max(0, y - n); sy <= std::min(a.height - 1, y + n); ++sy) {
      for (int sx = std::max(0, x - n); sx <= std::min(a.width - 1, x + n); ++sx) {
        if (withinThreshold(pixel, &other[(std::size_t(sy) * w + std::size_t(sx)) * channels], t)) return true;
      }
    }
    return false;
  };
  PixelFailures f = noFailures(a);
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      const std::size_t p = std::size_t(y) * w + std::size_t(x);
      if (!mask.test(p)) continue;
      const std::uint8_t* pa = &qa[p * channels];
      const std::uint8_t* pb = &qb[p * channels];
      if (withinThreshold(pa, pb, t)) continue;
      // Both directions, as dEQP: A's pixel somewhere near in B, and B's near in A.
      if (!foundNear(pa, qb, x, y) || !foundNear(pb, qa, x, y)) fail(f, p, a.width);
    }
  }
  return f;
}

FuzzyResult fuzzyCompare(const Image& a, const Image& b, const Mask& mask) {
  requireComparable(a, b, mask);
  const Rgba8Image fa = fuzzyBlur(toRgba8(a)), fb = fuzzyBlur(toRgba8(b));
  FuzzyResult r;
  r.contributing = noFailures(a);
  std::uint64_t sum4 = 0;
  // dEQP leaves out the one-pixel border: its neighbourhood is incomplete.
  for (int y = 1; y < a.height - 1; ++y) {
    for (int x = 1; x < a.width - 1; ++x) {
      const std::size_t p = std::size_t(y) * std::size_t(a.width) + std::size_t(x);
      if (!mask.test(p)) continue;
      const std::uint32_t d2 =
          std::min(distSquaredToNeighbour(fa.at(x, y), fb, x, y), distSquaredToNeighbour(fb.at(x, y), fa, x, y));
      if (d2 == 0) continue;
      const std::uint64_t next = sum4 + std::uint64_t(d2) * std::uint64_t(d2);
      sum4 = next >= sum4 ? next : ~std::uint64_t(0);  // saturate, as dEQP does
      fail(r.contributing, p, a.width);
    }
  }
  const double scale = 255.0 - kFuzzyMinError;  // the largest per-channel distance, 251
  r.error = double(sum4) / (scale * scale * scale * scale);
  return r;
}

IdCompareResult compareIds(const IdImage& a, const IdImage& b, const std::string& nameA, const std::string& nameB) {
  checkSameSize(a.width, a.height, b.width, b.height, nameA, nameB);
  IdCompareResult r;
  r.pixels = a.ids.size();
  auto record = [&](IdMismatches& m, std::size_t p) {
    if (m.count++ == 0) {
      m.firstX = int(p % std::size_t(a.width));
      m.firstY = int(p / std::size_t(a.width));
      m.firstA = a.ids[p];
      m.firstB = b.ids[p];
    }
  };
  for (std::size_t p = 0; p < a.ids.size(); ++p) {
    const bool inA = a.ids[p] != kNoId, inB = b.ids[p] != kNoId;
    r.coveredA += inA;
    r.coveredB += inB;
    if (inA && inB) {
      if (a.ids[p] == b.ids[p]) {
        ++r.sameTriangle;
      } else {
        record(r.different, p);
      }
    } else if (inA) {
      record(r.onlyA, p);
    } else if (inB) {
      record(r.onlyB, p);
    }
  }
  return r;
}

std::vector<std::uint8_t> idMismatchMask(const IdImage& a, const IdImage& b) {
  std::vector<std::uint8_t> m(a.ids.size());
  for (std::size_t p = 0; p < m.size(); ++p) m[p] = a.ids[p] != b.ids[p];
  return m;
}

}  // namespace tessera::compare
