// compare/image_compare: statistics checked against values computed by hand
// on small synthetic images, the dEQP compares on edges whose pass/fail is
// worked out in the comments, and the ID split on a hand-built pair.
#include "compare/image_compare.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace tessera::compare {
namespace {

// A width x height image of `channels` channels, every value `fill`.
Image uniform(int width, int height, int channels, float fill) {
  Image image;
  image.width = width;
  image.height = height;
  image.channels = channels;
  const char* names[] = {"R", "G", "B", "A"};
  for (int c = 0; c < channels; ++c) image.channelNames.push_back(channels == 1 ? "Y" : names[c]);
  if (channels == 4) image.alphaChannel = 3;
  image.pixels.assign(image.pixelCount() * std::size_t(channels), fill);
  return image;
}

float& at(Image& image, int x, int y, int c) {
  return image.pixels[(std::size_t(y) * std::size_t(image.width) + std::size_t(x)) * std::size_t(image.channels) +
                      std::size_t(c)];
}

// A black 1-channel image with columns x < edge white.
Image edge(int width, int height, int edgeX) {
  Image image = uniform(width, height, 1, 0.0f);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < edgeX; ++x) at(image, x, y, 0) = 1.0f;
  }
  return image;
}

std::vector<int> failingColumns(const PixelFailures& f, int width, int height) {
  std::vector<int> columns;
  for (int x = 0; x < width; ++x) {
    int n = 0;
    for (int y = 0; y < height; ++y) n += f.failMask[std::size_t(y) * std::size_t(width) + std::size_t(x)];
    if (n == height) {
      columns.push_back(x);
    } else {
      EXPECT_EQ(n, 0) << "column " << x << " fails in part";
    }
  }
  return columns;
}

ImageStats stats(const Image& a, const Image& b, const Mask& mask = {}, std::vector<double> thresholds = {}) {
  return computeStats(a, b, mask, findNonFiniteMismatches(a, b, mask), thresholds);
}

// 4x4 RGB, all 0.5; B differs at (1, 2) in R by +0.25 and at (3, 0) in G by -0.5.
struct TwoDifferences : ::testing::Test {
  Image a = uniform(4, 4, 3, 0.5f);
  Image b = [this] {
    Image b = a;
    at(b, 1, 2, 0) = 0.75f;
    at(b, 3, 0, 1) = 0.0f;
    return b;
  }();
};

TEST_F(TwoDifferences, OverallStatisticsByHand) {
  const ImageStats s = stats(a, b, {}, {0.0, 0.25, 0.3});
  EXPECT_EQ(s.comparedPixels, 16u);
  // 48 values; |d| = 0.25 and 0.5, the rest 0.
  EXPECT_DOUBLE_EQ(s.overall.meanAbs, 0.75 / 48);
  EXPECT_DOUBLE_EQ(s.overall.rmse, std::sqrt((0.0625 + 0.25) / 48));
  EXPECT_NEAR(s.overall.psnr, 20 * std::log10(1 / std::sqrt(0.3125 / 48)), 1e-9);
  EXPECT_NEAR(s.overall.psnr, 21.8639, 1e-4);
  EXPECT_DOUBLE_EQ(s.overall.maxAbs, 0.5);
  EXPECT_EQ(s.overall.worstX, 3);
  EXPECT_EQ(s.overall.worstY, 0);
  EXPECT_EQ(s.overall.worstChannel, 1);
  // Pixels with some channel off by more than 0: 2; by more than 0.25: only
  // the 0.5 one (0.25 is not more than 0.25); by more than 0.3: the same.
  ASSERT_EQ(s.overThreshold.size(), 3u);
  EXPECT_EQ(s.overThreshold[0].pixels, 2u);
  EXPECT_DOUBLE_EQ(s.overThreshold[0].share, 2.0 / 16);
  EXPECT_EQ(s.overThreshold[1].pixels, 1u);
  EXPECT_EQ(s.overThreshold[2].pixels, 1u);
}

TEST_F(TwoDifferences, PerChannelStatisticsByHand) {
  const ImageStats s = stats(a, b);
  ASSERT_EQ(s.channels.size(), 3u);
  // R: one value 0.25 in 16.
  EXPECT_DOUBLE_EQ(s.channels[0].meanAbs, 0.25 / 16);
  EXPECT_DOUBLE_EQ(s.channels[0].rmse, 0.0625);
  EXPECT_NEAR(s.channels[0].psnr, 20 * std::log10(16.0), 1e-9);  // 24.08 dB
  EXPECT_DOUBLE_EQ(s.channels[0].maxAbs, 0.25);
  EXPECT_EQ(s.channels[0].worstX, 1);
  EXPECT_EQ(s.channels[0].worstY, 2);
  // G: one value 0.5 in 16.
  EXPECT_DOUBLE_EQ(s.channels[1].rmse, 0.125);
  EXPECT_NEAR(s.channels[1].psnr, 20 * std::log10(8.0), 1e-9);
  EXPECT_EQ(s.channels[1].worstX, 3);
  EXPECT_EQ(s.channels[1].worstY, 0);
  // B: equal.
  EXPECT_EQ(s.channels[2].rmse, 0.0);
  EXPECT_TRUE(std::isinf(s.channels[2].psnr));
  EXPECT_EQ(s.channels[2].worstX, -1);
}

TEST_F(TwoDifferences, MaskRestrictsThePixelsAndTheMeans) {
  // The left column and (1, 2): 5 pixels; (3, 0) is left out.
  Mask mask{4, 4, std::vector<std::uint8_t>(16, 0)};
  for (int y = 0; y < 4; ++y) mask.covered[std::size_t(y) * 4] = 1;
  mask.covered[2 * 4 + 1] = 1;
  const ImageStats s = stats(a, b, mask, {0.0});
  EXPECT_EQ(s.comparedPixels, 5u);
  EXPECT_DOUBLE_EQ(s.overall.meanAbs, 0.25 / 15);
  EXPECT_NEAR(s.overall.rmse, std::sqrt(0.0625 / 15), 1e-15);
  EXPECT_DOUBLE_EQ(s.overall.maxAbs, 0.25);
  EXPECT_EQ(s.overall.worstX, 1);
  EXPECT_EQ(s.overall.worstY, 2);
  EXPECT_NEAR(s.channels[0].rmse, std::sqrt(0.0625 / 5), 1e-15);
  EXPECT_EQ(s.channels[1].maxAbs, 0.0);
  EXPECT_EQ(s.overThreshold[0].pixels, 1u);
  EXPECT_DOUBLE_EQ(s.overThreshold[0].share, 1.0 / 5);
}

TEST(Stats, IdenticalImagesHaveInfinitePsnrAndNoWorstPixel) {
  const Image a = uniform(3, 2, 4, 0.25f);
  const ImageStats s = stats(a, a, {}, {0.0});
  EXPECT_EQ(s.overall.maxAbs, 0.0);
  EXPECT_TRUE(std::isinf(s.overall.psnr));
  EXPECT_EQ(s.overall.worstX, -1);
  EXPECT_EQ(s.overThreshold[0].pixels, 0u);
}

// Decoded 8-bit values are k/255 rounded to float; a difference of exactly d
// levels must never count as more than d/255, and always as more than (d-1)/255.
TEST(Stats, EightBitDifferencesCountAtExactlyTheirThreshold) {
  for (int d = 1; d <= 8; ++d) {
    Image a = uniform(256 - d, 1, 1, 0.0f), b = a;
    for (int k = 0; k + d < 256; ++k) {
      at(a, k, 0, 0) = float(k) / 255.0f;
      at(b, k, 0, 0) = float(k + d) / 255.0f;
    }
    const ImageStats s = stats(a, b, {}, {double(d) / 255.0, double(d - 1) / 255.0});
    EXPECT_EQ(s.overThreshold[0].pixels, 0u) << d << " levels";
    EXPECT_EQ(s.overThreshold[1].pixels, std::size_t(256 - d)) << d << " levels";
  }
}

TEST(Stats, NonFiniteMismatchesAreCountedAndLeftOut) {
  Image a = uniform(2, 2, 1, 0.5f), b = a;
  at(a, 1, 0, 0) = std::numeric_limits<float>::quiet_NaN();  // NaN against 0.5: a mismatch
  at(a, 0, 1, 0) = std::numeric_limits<float>::quiet_NaN();  // NaN against NaN: equal
  at(b, 0, 1, 0) = std::numeric_limits<float>::quiet_NaN();
  at(b, 1, 1, 0) = 0.75f;
  const NonFinite nf = findNonFiniteMismatches(a, b, {});
  EXPECT_EQ(nf.count, 1u);
  EXPECT_EQ(nf.firstX, 1);
  EXPECT_EQ(nf.firstY, 0);
  const ImageStats s = computeStats(a, b, {}, nf, {});
  EXPECT_EQ(s.comparedPixels, 3u);
  EXPECT_DOUBLE_EQ(s.overall.maxAbs, 0.25);
  EXPECT_DOUBLE_EQ(s.overall.meanAbs, 0.25 / 3);
}

TEST(Unorm8, RoundsClampsAndSendsNanToZero) {
  EXPECT_EQ(toUnorm8(0.5f), 128);  // 127.5 rounds up
  EXPECT_EQ(toUnorm8(-1.0f), 0);
  EXPECT_EQ(toUnorm8(2.0f), 255);
  EXPECT_EQ(toUnorm8(std::numeric_limits<float>::quiet_NaN()), 0);
  for (int k = 0; k < 256; ++k) EXPECT_EQ(toUnorm8(float(k) / 255.0f), k);
}

TEST(IntThreshold, EveryChannelWithinItsLevels) {
  Image a = uniform(2, 1, 3, 100.0f / 255.0f), b = a;
  at(b, 1, 0, 1) = 102.0f / 255.0f;  // G off by 2 levels at (1, 0)
  const int two[] = {2}, one[] = {1}, perChannelPass[] = {0, 2, 0}, perChannelFail[] = {2, 1, 2};
  EXPECT_EQ(intThresholdCompare(a, b, two, {}).failing, 0u);
  const PixelFailures f = intThresholdCompare(a, b, one, {});
  EXPECT_EQ(f.failing, 1u);
  EXPECT_EQ(f.firstX, 1);
  EXPECT_EQ(f.firstY, 0);
  EXPECT_EQ(f.failMask, (std::vector<std::uint8_t>{0, 1}));
  EXPECT_EQ(intThresholdCompare(a, b, perChannelPass, {}).failing, 0u);
  EXPECT_EQ(intThresholdCompare(a, b, perChannelFail, {}).failing, 1u);
  const int wrongCount[] = {1, 1};
  EXPECT_THROW(intThresholdCompare(a, b, wrongCount, {}), CompareError);
}

// An edge at x = 4 in A; in B at 5 (one pixel further) or at 6 (two).
TEST(PositionDeviation, OnePixelEdgeShiftPassesTwoPixelsFailWithDeviationOne) {
  const Image a = edge(10, 6, 4), shifted1 = edge(10, 6, 5), shifted2 = edge(10, 6, 6);
  const int zero[] = {0};
  // Without position slack the shifted column fails.
  EXPECT_EQ(failingColumns(intThresholdCompare(a, shifted1, zero, {}), 10, 6), std::vector<int>{4});
  EXPECT_EQ(intThresholdPositionDeviationCompare(a, shifted1, zero, 1, {}).failing, 0u);
  // Two pixels: at x = 4 A is black but all of B's x = 3..5 white; at x = 5
  // B is white but all of A's x = 4..6 black. Both columns fail.
  const PixelFailures f = intThresholdPositionDeviationCompare(a, shifted2, zero, 1, {});
  EXPECT_EQ(failingColumns(f, 10, 6), (std::vector<int>{4, 5}));
  EXPECT_EQ(f.firstX, 4);
  EXPECT_EQ(f.firstY, 0);
  EXPECT_EQ(intThresholdPositionDeviationCompare(a, shifted2, zero, 2, {}).failing, 0u);
}

TEST(PositionDeviation, SymmetricInAAndB) {
  const Image a = edge(10, 6, 4), b = edge(10, 6, 6);
  const int zero[] = {0};
  EXPECT_EQ(intThresholdPositionDeviationCompare(a, b, zero, 1, {}).failMask,
            intThresholdPositionDeviationCompare(b, a, zero, 1, {}).failMask);
}

// A one-pixel line in B only: at the line B's white has no white near it in A,
// although A's black has black near it in B. Checking one way would pass it.
TEST(PositionDeviation, ThinFeatureMissingInOneImageFailsBothWays) {
  const Image a = uniform(9, 5, 1, 0.0f);
  Image b = a;
  for (int y = 0; y < 5; ++y) at(b, 4, y, 0) = 1.0f;
  const int zero[] = {0};
  EXPECT_EQ(failingColumns(intThresholdPositionDeviationCompare(a, b, zero, 1, {}), 9, 5), std::vector<int>{4});
  EXPECT_EQ(failingColumns(intThresholdPositionDeviationCompare(b, a, zero, 1, {}), 9, 5), std::vector<int>{4});
}

TEST(PositionDeviation, MaskedOutPixelsPass) {
  const Image a = edge(10, 6, 4), b = edge(10, 6, 6);
  Mask mask{10, 6, std::vector<std::uint8_t>(60, 1)};
  for (int y = 0; y < 6; ++y) mask.covered[std::size_t(y) * 10 + 5] = 0;
  const int zero[] = {0};
  EXPECT_EQ(failingColumns(intThresholdPositionDeviationCompare(a, b, zero, 1, mask), 10, 6), std::vector<int>{4});
}

// Uniform images: the blur keeps them uniform, every neighbour is the same,
// so each interior pixel's distance is the per-channel difference less 4.
TEST(Fuzzy, UniformDifferenceByHand) {
  const Image a = uniform(6, 5, 3, 100.0f / 255.0f);
  EXPECT_EQ(fuzzyCompare(a, a, {}).error, 0.0);
  // 4 levels are free (dEQP MIN_ERR_THRESHOLD).
  EXPECT_EQ(fuzzyCompare(a, uniform(6, 5, 3, 104.0f / 255.0f), {}).error, 0.0);
  // 10 levels in R, G, B (alpha 255 in both): dist2 = 3 * (10 - 4)^2 = 108 per
  // interior pixel, (6 - 2) * (5 - 2) = 12 of them.
  const FuzzyResult r = fuzzyCompare(a, uniform(6, 5, 3, 110.0f / 255.0f), {});
  EXPECT_DOUBLE_EQ(r.error, 12.0 * 108.0 * 108.0 / std::pow(251.0, 4));
  EXPECT_EQ(r.contributing.failing, 12u);
  EXPECT_EQ(r.contributing.firstX, 1);
  EXPECT_EQ(r.contributing.firstY, 1);
  EXPECT_EQ(r.contributing.failMask[0], 0);  // the border is left out
  // A mask leaving out half the interior halves the error.
  Mask mask{6, 5, std::vector<std::uint8_t>(30, 1)};
  for (int y = 0; y < 5; ++y) mask.covered[std::size_t(y) * 6 + 1] = mask.covered[std::size_t(y) * 6 + 2] = 0;
  EXPECT_DOUBLE_EQ(fuzzyCompare(a, uniform(6, 5, 3, 110.0f / 255.0f), mask).error, r.error / 2);
}

// dEQP: the fuzzy compare "compensates for 1-pixel deviations in geometry".
// A hard edge at x = 8 blurs to ..., 255, 230, 26, 0, ... (0.1 and 0.8 of
// 255, rounded); moved by one pixel, every blurred value reappears one pixel
// over, so every pixel finds an exact match among its neighbours. Moved by
// two (B: 255, 255, 230, 26 at x = 7..10), interior rows 1..14 contribute at
//   x = 8: A's 26 is 204 from B's nearest (230); B's 255 is 25 from A's 230:
//          min per channel 25 - 4 = 21, dist2 = 3 * 21^2;
//   x = 9: A's 0 is 26 from B's 26 at x = 10: 22, dist2 = 3 * 22^2;
// x = 7 and x = 10 find exact matches (A's 255 at x = 6, B's 0 at x = 11).
TEST(Fuzzy, AbsorbsAOnePixelEdgeShiftNotTwo) {
  auto rgb = [](const Image& grey) {
    Image out = uniform(grey.width, grey.height, 3, 0.0f);
    for (int y = 0; y < grey.height; ++y) {
      for (int x = 0; x < grey.width; ++x) {
        for (int c = 0; c < 3; ++c) at(out, x, y, c) = grey.at(x, y, 0);
      }
    }
    return out;
  };
  const Image a = rgb(edge(16, 16, 8));
  EXPECT_EQ(fuzzyCompare(a, rgb(edge(16, 16, 9)), {}).error, 0.0);
  const FuzzyResult two = fuzzyCompare(a, rgb(edge(16, 16, 10)), {});
  const double d8 = 3.0 * 21 * 21, d9 = 3.0 * 22 * 22;
  EXPECT_DOUBLE_EQ(two.error, 14.0 * (d8 * d8 + d9 * d9) / std::pow(251.0, 4));  // 0.0136
  EXPECT_EQ(two.contributing.failing, 28u);
  EXPECT_EQ(two.contributing.firstX, 8);
  EXPECT_EQ(two.contributing.firstY, 1);
}

TEST(Fuzzy, NeedsColourImages) {
  const Image grey = uniform(4, 4, 1, 0.0f);
  EXPECT_THROW(fuzzyCompare(grey, grey, {}), CompareError);
}

TEST(Exact, NanEqualsNanAndAnyOtherDifferenceFails) {
  Image a = uniform(3, 1, 1, 0.5f), b = a;
  at(a, 0, 0, 0) = at(b, 0, 0, 0) = std::numeric_limits<float>::quiet_NaN();
  at(b, 2, 0, 0) = std::nextafter(0.5f, 1.0f);
  const PixelFailures f = exactCompare(a, b, {});
  EXPECT_EQ(f.failing, 1u);
  EXPECT_EQ(f.firstX, 2);
}

// 4x3, "." = none:   A  0 0 . .     B  0 0 5 .
//                      1 1 2 .        . 1 3 .
//                      . . 4 4        . . 4 4
TEST(IdCompare, SplitsMismatchesByKind) {
  constexpr std::uint32_t N = kNoId;
  const IdImage a{4, 3, {0, 0, N, N, 1, 1, 2, N, N, N, 4, 4}};
  const IdImage b{4, 3, {0, 0, 5, N, N, 1, 3, N, N, N, 4, 4}};
  const IdCompareResult r = compareIds(a, b);
  EXPECT_EQ(r.pixels, 12u);
  EXPECT_EQ(r.coveredA, 7u);
  EXPECT_EQ(r.coveredB, 7u);
  EXPECT_EQ(r.sameTriangle, 5u);
  EXPECT_EQ(r.onlyA.count, 1u);  // (0, 1)
  EXPECT_EQ(r.onlyA.firstX, 0);
  EXPECT_EQ(r.onlyA.firstY, 1);
  EXPECT_EQ(r.onlyA.firstA, 1u);
  EXPECT_EQ(r.onlyA.firstB, N);
  EXPECT_EQ(r.onlyB.count, 1u);  // (2, 0)
  EXPECT_EQ(r.onlyB.firstX, 2);
  EXPECT_EQ(r.onlyB.firstY, 0);
  EXPECT_EQ(r.onlyB.firstB, 5u);
  EXPECT_EQ(r.different.count, 1u);  // (2, 1): 2 against 3
  EXPECT_EQ(r.different.firstX, 2);
  EXPECT_EQ(r.different.firstY, 1);
  EXPECT_EQ(r.different.firstA, 2u);
  EXPECT_EQ(r.different.firstB, 3u);
  EXPECT_EQ(r.mismatching(), 3u);
  EXPECT_EQ(idMismatchMask(a, b), (std::vector<std::uint8_t>{0, 0, 1, 0, 1, 0, 1, 0, 0, 0, 0, 0}));
}

TEST(IdCompare, SizeMismatchNamesBothImages) {
  const IdImage a{2, 2, std::vector<std::uint32_t>(4, 0)}, b{2, 3, std::vector<std::uint32_t>(6, 0)};
  try {
    compareIds(a, b, "a.tif", "b.tif");
    FAIL() << "no error";
  } catch (const CompareError& e) {
    EXPECT_STREQ(e.what(), "a.tif is 2x2 but b.tif is 2x3: the images must have the same size");
  }
}

TEST(Layouts, RgbaAgainstRgbComparesColourAndOtherCountsAreErrors) {
  Image rgba = uniform(2, 2, 4, 0.5f), rgb = uniform(2, 2, 3, 0.5f);
  matchChannelLayouts(rgba, rgb);
  EXPECT_EQ(rgba.channels, 3);
  EXPECT_EQ(rgba.pixels.size(), 12u);
  EXPECT_EQ(rgba.alphaChannel, -1);
  EXPECT_EQ(rgba.channelNames, (std::vector<std::string>{"R", "G", "B"}));
  Image grey = uniform(2, 2, 1, 0.5f), rgba2 = uniform(2, 2, 4, 0.5f);
  try {
    matchChannelLayouts(grey, rgba2, "g.png", "c.exr");
    FAIL() << "no error";
  } catch (const CompareError& e) {
    EXPECT_NE(std::string(e.what()).find("g.png has 1 channel(s) (Y) but c.exr has 4 channel(s) (R,G,B,A)"),
              std::string::npos)
        << e.what();
  }
}

TEST(Masks, FromAlphaIdsAndTheirIntersection) {
  Image a = uniform(3, 1, 4, 1.0f), b = a;
  at(a, 0, 0, 3) = 0.0f;
  at(b, 1, 0, 3) = 0.0f;
  const Mask alpha = maskFromAlpha(a, b);
  EXPECT_EQ(alpha.covered, (std::vector<std::uint8_t>{0, 0, 1}));
  EXPECT_EQ(alpha.count(3), 1u);
  EXPECT_THROW(maskFromAlpha(uniform(3, 1, 3, 1.0f), b), CompareError);
  const Mask ids = maskFromIds(IdImage{3, 1, {7, 8, kNoId}}, IdImage{3, 1, {7, 9, 1}});
  EXPECT_EQ(ids.covered, (std::vector<std::uint8_t>{1, 1, 0}));
  EXPECT_EQ(intersectMasks(alpha, ids).count(3), 0u);
  EXPECT_EQ(intersectMasks(Mask{}, ids).covered, ids.covered);
  EXPECT_EQ(Mask{}.count(3), 3u);
}

}  // namespace
}  // namespace tessera::compare
