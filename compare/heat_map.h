// heat_map.h — pictures of where two images differ, for `tessera diff
// --diff-image`: per pixel the largest channel difference through a
// perceptual colour ramp, the pixels failing the chosen test in red; and for
// primitive-ID images one colour per kind of mismatch.
// Inputs: images and masks of compare/image_compare.h. Output: 8-bit RGB,
// sRGB-encoded colours, row 0 at the top.
// Does not: write files (compare/image_files.h) or decide what fails.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "compare/image_compare.h"

namespace tessera::compare {

using Rgb8 = std::array<std::uint8_t, 3>;

struct Rgb8Image {
  int width = 0;
  int height = 0;
  std::vector<Rgb8> pixels;  // row-major

  const Rgb8& at(int x, int y) const { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

// The colours, sRGB bytes.
inline constexpr Rgb8 kFailColor{255, 0, 0};        // fails the chosen test
inline constexpr Rgb8 kNotComparedColor{0, 0, 0};   // outside the mask
inline constexpr Rgb8 kOnlyInAColor{230, 159, 0};   // IDs: covered in A only (Okabe-Ito orange)
inline constexpr Rgb8 kOnlyInBColor{86, 180, 233};  // IDs: covered in B only (Okabe-Ito sky blue)
inline constexpr Rgb8 kOtherIdColor{255, 0, 0};     // IDs: a different triangle
inline constexpr Rgb8 kBothEmptyColor{16, 16, 16};  // IDs: no triangle in either
inline constexpr Rgb8 kSameIdColor{72, 72, 72};     // IDs: the same triangle
inline constexpr Rgb8 kTieIdColor{240, 228, 66};    // IDs: another triangle, a depth tie (Okabe-Ito yellow)

// Where a difference d >= 0 lies on the ramp, in [0, 1]: a logarithmic scale
// in 8-bit levels, t = log2(1 + 255 d) / 8, clamped. So one level (d = 1/255)
// is at 1/8, 3 levels at 2/8, 15 at 4/8, 63 at 6/8, and 255 (d = 1) or more
// at the top.
double heatPosition(double d);

// The colour ramp at t in [0, 1]: viridis (perceptually uniform, readable
// with colour-blindness), linearly interpolated between its five standard
// stops #440154, #3b528b, #21918c, #5ec962, #fde725.
Rgb8 rampColor(double t);

// Per pixel: kFailColor where failing[p] (failing may be empty: no test
// marks pixels); kNotComparedColor outside the mask; where the images agree
// exactly, grey from A's luminance (16 + 48 * Y, so never black) as context;
// elsewhere rampColor(heatPosition(max over channels |a - b|)).
Rgb8Image colorHeatMap(const Image& a, const Image& b, const Mask& mask, const std::vector<std::uint8_t>& failing);

// Where a ULP distance u lies on the ramp of the float tests: t =
// log2(1 + u) / 16, clamped: 1 ULP at 1/16, 15 ULPs at 1/4, 255 at 1/2,
// 4095 at 3/4, 65535 or more (or no distance: NaN against a number) at the top.
double ulpHeatPosition(std::uint64_t u);

// As colorHeatMap, but the ramp is rampColor(ulpHeatPosition(max over
// channels of ulpDistance(a, b))): the heat map of the float tests, which
// shows differences far below one 8-bit level (depth).
Rgb8Image ulpHeatMap(const Image& a, const Image& b, const Mask& mask, const std::vector<std::uint8_t>& failing);

// Per pixel of two ID images: kSameIdColor, kBothEmptyColor, kOnlyInAColor,
// kOnlyInBColor or kOtherIdColor; kTieIdColor where `ties` (empty, or one
// flag per pixel: compare/depth_ties.h) marks the pixel.
Rgb8Image idHeatMap(const IdImage& a, const IdImage& b, const std::vector<std::uint8_t>& ties = {});

}  // namespace tessera::compare
