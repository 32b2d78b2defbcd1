// compare/heat_map: the documented scale, the ramp's stops, and each kind of
// pixel of a heat map at a known position.
#include "compare/heat_map.h"

#include <cmath>

#include <gtest/gtest.h>

namespace tessera::compare {
namespace {

TEST(HeatScale, LogarithmicInEightBitLevels) {
  EXPECT_EQ(heatPosition(0.0), 0.0);
  EXPECT_DOUBLE_EQ(heatPosition(1.0 / 255), 1.0 / 8);
  EXPECT_DOUBLE_EQ(heatPosition(3.0 / 255), 2.0 / 8);
  EXPECT_DOUBLE_EQ(heatPosition(15.0 / 255), 4.0 / 8);
  EXPECT_DOUBLE_EQ(heatPosition(1.0), 1.0);
  EXPECT_EQ(heatPosition(5.0), 1.0);
  EXPECT_EQ(heatPosition(std::nan("")), 0.0);
}

TEST(HeatRamp, ViridisStopsAndLinearBetween) {
  EXPECT_EQ(rampColor(0.0), (Rgb8{68, 1, 84}));
  EXPECT_EQ(rampColor(0.25), (Rgb8{59, 82, 139}));
  EXPECT_EQ(rampColor(0.5), (Rgb8{33, 145, 140}));
  EXPECT_EQ(rampColor(0.75), (Rgb8{94, 201, 98}));
  EXPECT_EQ(rampColor(1.0), (Rgb8{253, 231, 37}));
  EXPECT_EQ(rampColor(2.0), (Rgb8{253, 231, 37}));
  // Half way from the first stop to the second: (63.5, 41.5, 111.5) rounded.
  EXPECT_EQ(rampColor(0.125), (Rgb8{64, 42, 112}));
}

// 5x1 RGB: equal white, equal black, 3 levels off, failing, outside the mask.
TEST(ColorHeatMap, EachKindOfPixel) {
  Image a;
  a.width = 5;
  a.height = 1;
  a.channels = 3;
  a.pixels = {1, 1, 1, 0, 0, 0, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f, 0.5f};
  Image b = a;
  b.pixels[2 * 3 + 1] += 3.0f / 255;  // (2, 0): G three levels up
  b.pixels[3 * 3 + 0] = 0;            // (3, 0): failing
  b.pixels[4 * 3 + 2] = 0;            // (4, 0): differs, but outside the mask
  const Mask mask{5, 1, {1, 1, 1, 1, 0}};
  const std::vector<std::uint8_t> failing{0, 0, 0, 1, 0};
  const Rgb8Image map = colorHeatMap(a, b, mask, failing);
  ASSERT_EQ(map.pixels.size(), 5u);
  EXPECT_EQ(map.at(0, 0), (Rgb8{64, 64, 64}));  // equal: grey 16 + 48 * luminance 1
  EXPECT_EQ(map.at(1, 0), (Rgb8{16, 16, 16}));  // equal, black in A: never black
  EXPECT_EQ(map.at(2, 0), rampColor(heatPosition(double(b.pixels[7]) - double(a.pixels[7]))));
  EXPECT_EQ(map.at(2, 0), (Rgb8{59, 82, 139}));  // three levels: 2/8 up the ramp, a stop
  EXPECT_EQ(map.at(3, 0), kFailColor);
  EXPECT_EQ(map.at(4, 0), kNotComparedColor);
  // Without a test's failures the failing pixel shows its difference (0.5: near the top).
  EXPECT_EQ(colorHeatMap(a, b, mask, {}).at(3, 0), rampColor(heatPosition(0.5)));
}

TEST(IdHeatMap, OneColourPerKind) {
  const IdImage a{5, 1, {3, 3, kNoId, 4, kNoId}};
  const IdImage b{5, 1, {3, kNoId, 7, 5, kNoId}};
  const Rgb8Image map = idHeatMap(a, b);
  EXPECT_EQ(map.at(0, 0), kSameIdColor);
  EXPECT_EQ(map.at(1, 0), kOnlyInAColor);
  EXPECT_EQ(map.at(2, 0), kOnlyInBColor);
  EXPECT_EQ(map.at(3, 0), kOtherIdColor);
  EXPECT_EQ(map.at(4, 0), kBothEmptyColor);
}

}  // namespace
}  // namespace tessera::compare
