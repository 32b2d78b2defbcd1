// compare/float_compare and compare/depth_ties on images built here, with
// every expected figure worked out by hand in the comments: the ULP distance
// (neighbours, binades, zeros, denormals, NaN, infinities), the absolute,
// relative and ULP tests exactly at their thresholds and one ULP over, the
// float tests' heat map, and the split of differing IDs into depth ties.
#include "compare/float_compare.h"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "compare/depth_ties.h"
#include "compare/heat_map.h"

namespace tessera::compare {
namespace {

using Limits = std::numeric_limits<float>;
const float kNan = Limits::quiet_NaN(), kInf = Limits::infinity();

float fromBits(std::uint32_t bits) { return std::bit_cast<float>(bits); }
float plusUlps(float x, int n) { return fromBits(std::bit_cast<std::uint32_t>(x) + std::uint32_t(n)); }

// A row of `values.size() / channels` pixels.
Image row(std::vector<float> values, int channels = 1) {
  Image image;
  image.width = int(values.size()) / channels;
  image.height = 1;
  image.channels = channels;
  for (int c = 0; c < channels; ++c) image.channelNames.push_back(channels == 1 ? "Z" : c == 0 ? "R" : "G");
  image.pixels = std::move(values);
  return image;
}

std::vector<std::uint8_t> mask(const PixelFailures& f) { return f.failMask; }

TEST(UlpDistance, NeighboursBinadesAndZeros) {
  EXPECT_EQ(ulpDistance(1.0f, std::nextafter(1.0f, 2.0f)), 1u);
  EXPECT_EQ(ulpDistance(1.0f, std::nextafter(1.0f, 0.0f)), 1u);  // 1 - 2^-24: one step down, across the binade
  EXPECT_EQ(ulpDistance(1.0f, fromBits(0x3F800004u)), 4u);
  EXPECT_EQ(ulpDistance(fromBits(0x3F800004u), 1.0f), 4u);      // symmetric
  EXPECT_EQ(ulpDistance(0.5f, 1.0f), 8388608u);                 // one binade: 2^23 floats
  EXPECT_EQ(ulpDistance(0.0f, -0.0f), 0u);
  EXPECT_EQ(ulpDistance(Limits::min(), -Limits::min()), 2u);    // FLT_MIN, 0, -FLT_MIN
  EXPECT_EQ(ulpDistance(-1.0f, 1.0f), 2u * (0x3F800000u - 0x00800000u + 1u));
  // FLT_MAX to -FLT_MAX: 2 (0x7F7FFFFF - 0x00800000 + 1) = 2 * 0x7F000000.
  EXPECT_EQ(ulpDistance(Limits::max(), -Limits::max()), 4261412864u);
}

TEST(UlpDistance, DenormalsCountAsZero) {
  const float denormal = Limits::denorm_min(), largestDenormal = fromBits(0x007FFFFFu);
  EXPECT_EQ(ulpDistance(denormal, 0.0f), 0u);
  EXPECT_EQ(ulpDistance(largestDenormal, -denormal), 0u);
  EXPECT_EQ(ulpDistance(largestDenormal, Limits::min()), 1u);  // the smallest normal is the next float up from 0
  EXPECT_EQ(ulpDistance(-largestDenormal, Limits::min()), 1u);
}

TEST(UlpDistance, NanAndInfinities) {
  EXPECT_EQ(ulpDistance(kNan, kNan), 0u);
  EXPECT_EQ(ulpDistance(kNan, 1.0f), kNoUlpDistance);
  EXPECT_EQ(ulpDistance(0.0f, kNan), kNoUlpDistance);
  EXPECT_EQ(ulpDistance(kInf, kInf), 0u);
  EXPECT_EQ(ulpDistance(-kInf, -kInf), 0u);
  EXPECT_EQ(ulpDistance(kInf, Limits::max()), kNoUlpDistance);  // dEQP would say 1
  EXPECT_EQ(ulpDistance(kInf, -kInf), kNoUlpDistance);
}

TEST(RelativeDifference, ByHand) {
  EXPECT_EQ(relativeDifference(0.75f, 1.0f), 0.25);
  EXPECT_EQ(relativeDifference(-0.0f, 0.0f), 0.0);
  EXPECT_EQ(relativeDifference(0.0f, 1e-30f), 1.0);
  EXPECT_EQ(relativeDifference(1.0f, -1.0f), 2.0);
  EXPECT_TRUE(std::isnan(relativeDifference(kNan, 1.0f)));
}

// |A - B| <= T in double: 0.5 + 2^-10 is exactly 2^-10 from 0.5 and passes
// float:2^-10; its next float up (spacing 2^-24 in [0.5, 1)) fails.
TEST(FloatThreshold, ExactlyAtTheThresholdPassesOneUlpOverFails) {
  const float t = 0.0009765625f;  // 2^-10
  const Image a = row({0.5f, 0.5f, 0.25f, -0.0f, kNan, kInf, 0.5f});
  const Image b = row({0.5f + t, std::nextafter(0.5f + t, 1.0f), 0.25f, 0.0f, kNan, kInf, -kInf});
  const double threshold[] = {0.0009765625};
  const FloatFailures f = floatThresholdCompare(a, b, threshold, {});
  EXPECT_EQ(mask(f.failures), (std::vector<std::uint8_t>{0, 1, 0, 0, 0, 0, 1}));  // the last: -inf in B only
  EXPECT_EQ(f.failures.failing, 2u);
  EXPECT_EQ(f.failures.firstX, 1);
  EXPECT_EQ(f.maxError[0], 0.0009765625 + 0.000000059604644775390625);  // 2^-10 + 2^-24
  EXPECT_EQ(f.worstX, 1);
  EXPECT_EQ(f.worstChannel, 0);
  const double zero[] = {0.0};
  EXPECT_EQ(floatThresholdCompare(a, b, zero, {}).failures.failing, 3u);  // -0 = +0, NaN = NaN, inf = inf
}

TEST(FloatThreshold, PerChannelThresholdsAndTheMask) {
  const Image a = row({0.0f, 0.0f, 0.0f, 0.0f}, 2), b = row({0.0f, 0.25f, 0.5f, 0.0f}, 2);
  const double loose[] = {0.5, 0.25}, tight[] = {0.25, 0.25};
  EXPECT_EQ(floatThresholdCompare(a, b, loose, {}).failures.failing, 0u);
  const FloatFailures f = floatThresholdCompare(a, b, tight, {});
  EXPECT_EQ(mask(f.failures), (std::vector<std::uint8_t>{0, 1}));  // pixel 1's R is 0.5 off
  EXPECT_EQ(f.maxError, (std::vector<double>{0.5, 0.25}));
  EXPECT_EQ(f.worstChannel, 0);
  const Mask first{2, 1, {1, 0}};
  EXPECT_EQ(floatThresholdCompare(a, b, tight, first).failures.failing, 0u);
  const double three[] = {0.1, 0.1, 0.1};
  EXPECT_THROW(floatThresholdCompare(a, b, three, {}), CompareError);
  const double negative[] = {-0.1};
  EXPECT_THROW(floatThresholdCompare(a, b, negative, {}), CompareError);
}

// |A - B| <= R max(|A|, |B|): 0.75 against 1 is 0.25 off at scale 1, so
// relative:0.25 passes it; the float below 0.75 (0.75 - 2^-24) is 0.25 +
// 2^-24 off and fails. 0 against 0 passes; 0 against 1e-30 needs R >= 1;
// 1 against -1 is 2 off at scale 1.
TEST(RelativeThreshold, BoundaryZerosAndSigns) {
  const Image a = row({0.75f, std::nextafter(0.75f, 0.0f), 0.0f, 0.0f, 1.0f});
  const Image b = row({1.0f, 1.0f, -0.0f, 1e-30f, -1.0f});
  const double quarter[] = {0.25}, one[] = {1.0}, two[] = {2.0};
  const FloatFailures q = relativeThresholdCompare(a, b, quarter, {});
  EXPECT_EQ(mask(q.failures), (std::vector<std::uint8_t>{0, 1, 0, 1, 1}));
  EXPECT_EQ(q.maxError[0], 2.0);
  EXPECT_EQ(q.worstX, 4);
  EXPECT_EQ(mask(relativeThresholdCompare(a, b, one, {}).failures), (std::vector<std::uint8_t>{0, 0, 0, 0, 1}));
  EXPECT_EQ(relativeThresholdCompare(a, b, two, {}).failures.failing, 0u);
}

// ulp:4 passes 1.0 against 4 floats up and fails 5 up; +0/-0 and NaN/NaN
// pass; FLT_MIN against -FLT_MIN is 2 apart; NaN against 1 fails however
// large N is.
TEST(UlpThreshold, BoundaryZerosNanAndInfinity) {
  const Image a = row({1.0f, 1.0f, 0.0f, Limits::min(), kNan, kInf, 1.0f});
  const Image b = row({plusUlps(1.0f, 4), plusUlps(1.0f, 5), -0.0f, -Limits::min(), kNan, kInf, kNan});
  const std::uint32_t four[] = {4}, two[] = {2}, one[] = {1}, huge[] = {0xFFFFFFFFu};
  const FloatFailures f = floatUlpThresholdCompare(a, b, four, {});
  EXPECT_EQ(mask(f.failures), (std::vector<std::uint8_t>{0, 1, 0, 0, 0, 0, 1}));
  EXPECT_EQ(f.maxError[0], 5.0);  // NaN against 1 has no distance: not in the maximum
  EXPECT_EQ(f.worstX, 1);
  EXPECT_EQ(mask(floatUlpThresholdCompare(a, b, two, {}).failures), (std::vector<std::uint8_t>{1, 1, 0, 0, 0, 0, 1}));
  EXPECT_EQ(mask(floatUlpThresholdCompare(a, b, one, {}).failures), (std::vector<std::uint8_t>{1, 1, 0, 1, 0, 0, 1}));
  EXPECT_EQ(floatUlpThresholdCompare(a, b, huge, {}).failures.failing, 1u);
  const Image sameA = row({0.5f, 2.0f}, 2), sameB = row({0.5f, plusUlps(2.0f, 8)}, 2);
  const std::uint32_t perChannel[] = {0, 8}, swapped[] = {8, 0};
  EXPECT_EQ(floatUlpThresholdCompare(sameA, sameB, perChannel, {}).failures.failing, 0u);
  EXPECT_EQ(floatUlpThresholdCompare(sameA, sameB, swapped, {}).failures.failing, 1u);
}

// The float tests' heat map ramps the ULP distance at log2(1 + u) / 16:
// 15 ULPs at 1/4 (viridis's second stop), 255 at 1/2 (the third).
TEST(UlpHeatMap, RampsUlpsFailsRedEqualGrey) {
  const Image a = row({0.5f, 0.5f, 0.5f, 0.5f, 0.5f});
  const Image b = row({0.5f, plusUlps(0.5f, 15), plusUlps(0.5f, 255), 0.25f, 0.75f});
  const std::vector<std::uint8_t> failing{0, 0, 0, 1, 0};
  const Mask m{5, 1, {1, 1, 1, 1, 0}};
  const Rgb8Image map = ulpHeatMap(a, b, m, failing);
  EXPECT_EQ(map.at(0, 0), (Rgb8{40, 40, 40}));  // equal: 16 + 48 * 0.5
  EXPECT_EQ(map.at(1, 0), (Rgb8{59, 82, 139}));
  EXPECT_EQ(map.at(2, 0), (Rgb8{33, 145, 140}));
  EXPECT_EQ(map.at(3, 0), kFailColor);
  EXPECT_EQ(map.at(4, 0), kNotComparedColor);
  EXPECT_EQ(ulpHeatPosition(0xFFFFu), 1.0);
  EXPECT_EQ(ulpHeatPosition(kNoUlpDistance), 1.0);
}

// IDs 5x1, "." = none:  A  0 1 2 3 .    B  0 9 8 7 4
// depth A                  .5 .5 .5 .5 1     B  .5, .5 + 32 ULPs, .5 + 33 ULPs, NaN, .25
// With the default 32 ULPs: (1, 0) ties (exactly at the tolerance); (2, 0)
// is one ULP over and (3, 0) has no finite depth: different triangles;
// (4, 0) is covered in B only, whatever the depths.
struct TiedIds : ::testing::Test {
  const IdImage a{5, 1, {0, 1, 2, 3, kNoId}};
  const IdImage b{5, 1, {0, 9, 8, 7, 4}};
  const Image depthA = row({0.5f, 0.5f, 0.5f, 0.5f, 1.0f});
  const Image depthB = row({0.5f, plusUlps(0.5f, 32), plusUlps(0.5f, 33), kNan, 0.25f});
};

TEST_F(TiedIds, TheDefaultToleranceIsThirtyTwoUlps) {
  IdCompareResult r = compareIds(a, b);
  EXPECT_EQ(r.different.count, 3u);
  const DepthTies t = splitDepthTies(r, a, b, depthA, depthB, DepthTolerance{});
  EXPECT_EQ(r.ties.count, 1u);
  EXPECT_EQ(r.ties.firstX, 1);
  EXPECT_EQ(r.ties.firstA, 1u);
  EXPECT_EQ(r.ties.firstB, 9u);
  EXPECT_EQ(r.different.count, 2u);
  EXPECT_EQ(r.different.firstX, 2);
  EXPECT_EQ(r.different.firstB, 8u);
  EXPECT_EQ(r.onlyB.count, 1u);
  EXPECT_EQ(r.mismatching(), 4u);  // ties are still mismatches, counted apart
  EXPECT_EQ(t.tieDepthA, 0.5f);
  EXPECT_EQ(t.tieDepthB, 0.5f + 0.0000019073486328125f);  // 32 * 2^-24 = 2^-19
  EXPECT_EQ(t.differentDepthB, plusUlps(0.5f, 33));
  EXPECT_EQ(t.maxTieUlps, 32u);
  EXPECT_EQ(t.maxTieGap, 0.0000019073486328125);
  EXPECT_EQ(t.tieMask, (std::vector<std::uint8_t>{0, 1, 0, 0, 0}));
  EXPECT_EQ(idHeatMap(a, b, t.tieMask).at(1, 0), kTieIdColor);
  EXPECT_EQ(idHeatMap(a, b, t.tieMask).at(2, 0), kOtherIdColor);
}

TEST_F(TiedIds, UlpAndAbsoluteTolerances) {
  auto tiesWith = [&](DepthTolerance tolerance) {
    IdCompareResult r = compareIds(a, b);
    splitDepthTies(r, a, b, depthA, depthB, tolerance);
    return r.ties.count;
  };
  EXPECT_EQ(tiesWith({DepthTolerance::Unit::Ulp, 31, 0}), 0u);
  EXPECT_EQ(tiesWith({DepthTolerance::Unit::Ulp, 33, 0}), 2u);
  EXPECT_EQ(tiesWith({DepthTolerance::Unit::Absolute, 0, 0.0000019073486328125}), 1u);  // 2^-19: exactly (1, 0)
  EXPECT_EQ(tiesWith({DepthTolerance::Unit::Absolute, 0, 1.0}), 2u);  // NaN never ties
  EXPECT_EQ((DepthTolerance{DepthTolerance::Unit::Absolute, 0, 1e-6}).text(), "1e-06");
  EXPECT_EQ(DepthTolerance{}.text(), "32ulp");
}

TEST_F(TiedIds, SameTriangleMaskKeepsOnlyPixelsOfOneTriangle) {
  EXPECT_EQ(maskFromSameIds(a, b).covered, (std::vector<std::uint8_t>{1, 0, 0, 0, 0}));
  EXPECT_EQ(maskFromSameIds(a, a).covered, (std::vector<std::uint8_t>{1, 1, 1, 1, 0}));  // (4, 0): none in A
  EXPECT_THROW(maskFromSameIds(a, IdImage{2, 1, {0, 1}}), CompareError);
}

TEST_F(TiedIds, DepthImagesMustHaveOneChannelAndTheIdsSize) {
  IdCompareResult r = compareIds(a, b);
  EXPECT_THROW(splitDepthTies(r, a, b, row({0.5f, 0.5f, 0.5f, 0.5f}), depthB, {}), CompareError);
  EXPECT_THROW(splitDepthTies(r, a, b, depthA, row(std::vector<float>(10, 0.5f), 2), {}), CompareError);
}

}  // namespace
}  // namespace tessera::compare
