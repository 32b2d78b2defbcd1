// image_compare.h — how far image B is from image A, on images in memory:
// error statistics (RMSE, max abs, PSNR, mean abs, pixels over thresholds,
// the worst pixel), the Khronos CTS / dEQP image comparisons (tcuImageCompare:
// integer threshold, threshold plus position deviation, fuzzy) and the exact
// comparison of primitive-ID images.
// Inputs: two images of the same size and channel layout (values normalized,
// 8-bit files as byte/255), optionally a mask of the pixels to compare.
// Outputs: plain result structs, per-pixel failure masks for the heat map.
// Does not: read or write files (compare/image_files.h), parse options or
// print (compare/diff_command.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace tessera::compare {

// Inputs that cannot be compared (sizes, layouts, a missing alpha channel).
struct CompareError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A decoded image: channels interleaved, rows top to bottom (row 0 = top).
struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<std::string> channelNames;  // one per channel ("R", "G", ...)
  int alphaChannel = -1;                  // index of the alpha channel, -1 if none
  std::vector<float> pixels;              // width * height * channels values

  std::size_t pixelCount() const { return std::size_t(width) * std::size_t(height); }
  float at(int x, int y, int c) const {
    return pixels[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * std::size_t(channels) + std::size_t(c)];
  }
};

// Tessera's primitive-ID value for "no triangle" (raster::kNoPrimitive).
inline constexpr std::uint32_t kNoId = 0xFFFFFFFFu;

// A primitive-ID image: one uint32 per pixel, row-major, row 0 at the top.
struct IdImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint32_t> ids;

  std::uint32_t at(int x, int y) const { return ids[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

// The pixels that take part in a comparison: one flag per pixel, row-major.
// A default-constructed Mask (no flags) means "every pixel".
struct Mask {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> covered;

  bool all() const { return covered.empty(); }
  bool test(std::size_t pixel) const { return covered.empty() || covered[pixel] != 0; }
  // Pixels compared in an image of `pixelCount` pixels.
  std::size_t count(std::size_t pixelCount) const;
};

// Throws CompareError naming both images and sizes unless the sizes agree.
// `nameA` and `nameB` say which is which in messages (file names).
void checkSameSize(int widthA, int heightA, int widthB, int heightB, const std::string& nameA = "A",
                   const std::string& nameB = "B");

// Makes a and b comparable channel for channel: the same channel count is
// kept as it is; RGBA against RGB (the extra channel being alpha) compares
// the colour channels and drops the alpha channel from the 4-channel image.
// Anything else throws CompareError naming both images and layouts.
void matchChannelLayouts(Image& a, Image& b, const std::string& nameA = "A", const std::string& nameB = "B");

// Pixels whose alpha is > 0 in both images; CompareError if either has no
// alpha channel.
Mask maskFromAlpha(const Image& a, const Image& b, const std::string& nameA = "A", const std::string& nameB = "B");
// Pixels covered (id != kNoId) in both ID images; CompareError if the sizes
// differ.
Mask maskFromIds(const IdImage& a, const IdImage& b, const std::string& nameA = "A", const std::string& nameB = "B");
// Pixels covered in both ID images by the same triangle (where two depth
// images hold the same triangle's depth); CompareError if the sizes differ.
Mask maskFromSameIds(const IdImage& a, const IdImage& b, const std::string& nameA = "A",
                     const std::string& nameB = "B");
// Pixels in both masks.
Mask intersectMasks(const Mask& m, const Mask& n);

// Pixels where one image holds NaN or ±Inf in some channel and the other not
// the same (both NaN, or the same infinity, count as equal). Such pixels are
// left out of the statistics and fail every test.
struct NonFinite {
  std::size_t count = 0;
  int firstX = -1, firstY = -1;
  std::vector<std::uint8_t> pixels;  // 1 per mismatching pixel; empty when count == 0
};
NonFinite findNonFiniteMismatches(const Image& a, const Image& b, const Mask& mask);

// --- Statistics (ImageBufAlgo::compare on the images in memory) -----------

// Differences |a - b| over one channel or over all channels together.
struct ErrorStats {
  double meanAbs = 0;
  double rmse = 0;
  double psnr = std::numeric_limits<double>::infinity();  // 20 log10(1 / rmse), peak 1.0; +inf when equal
  double maxAbs = 0;
  int worstX = -1, worstY = -1, worstChannel = -1;  // -1 when nothing differs
};

struct ThresholdCount {
  double threshold = 0;
  std::size_t pixels = 0;  // pixels where some channel differs by more than `threshold`
  double share = 0;        // pixels / compared pixels (0 when none is compared)
};

struct ImageStats {
  std::size_t comparedPixels = 0;  // in the mask, less the non-finite mismatches
  ErrorStats overall;
  std::vector<ErrorStats> channels;
  std::vector<ThresholdCount> overThreshold;
};

// A difference counts as "more than t" (t > 0) when it exceeds t by more than
// kThresholdSlack: decoding 8-bit values to float and subtracting them rounds
// by at most 4.5e-8 (measured over all 256x256 byte pairs), so without slack
// a difference of exactly k/255 would sometimes count as more than k/255.
inline constexpr double kThresholdSlack = 1.0 / (1 << 22);  // 2.4e-7, far below 1/255

// Statistics over the pixels in `mask` that are not in `nonFinite`.
ImageStats computeStats(const Image& a, const Image& b, const Mask& mask, const NonFinite& nonFinite,
                        std::span<const double> thresholds);

// --- Per-pixel tests --------------------------------------------------------

// The outcome of a per-pixel test: which pixels fail it.
struct PixelFailures {
  std::size_t failing = 0;
  int firstX = -1, firstY = -1;         // the first failing pixel in row order
  std::vector<std::uint8_t> failMask;   // 1 per failing pixel, row-major
};

// The 8-bit integer value the dEQP compares work on: round(clamp(v, 0, 1) * 255)
// (exactly the stored byte for 8-bit files; NaN goes to 0).
int toUnorm8(float v);

// Every compared value equal (NaN equals NaN).
PixelFailures exactCompare(const Image& a, const Image& b, const Mask& mask);

// dEQP intThresholdCompare (VK-GL-CTS framework/common/tcuImageCompare.cpp):
// a pixel passes when |a - b| <= threshold[c] in every channel c, on 8-bit
// integer values (toUnorm8). `threshold` has one value for all channels or
// one per channel.
PixelFailures intThresholdCompare(const Image& a, const Image& b, std::span<const int> threshold, const Mask& mask);

// dEQP intThresholdPositionDeviationCompare (tcuImageCompare.cpp, its helper
// findNumPositionDeviationFailingPixels), with acceptOutOfBoundsAsAnyValue =
// false and a deviation of `maxDeviation` pixels in x and in y. A pixel
// (x, y) passes when it matches within the threshold (as intThresholdCompare)
// or when BOTH
//   A(x, y) matches some B(x', y') and
//   B(x, y) matches some A(x', y'),
// |x' - x| <= maxDeviation, |y' - y| <= maxDeviation, (x', y') inside the
// image. The check runs in both directions, as dEQP's does, so the result
// does not depend on which image is called the reference: an edge that moved
// by one pixel passes with maxDeviation 1, a missing thin feature does not.
// Pixels outside the mask pass; their values still serve as neighbours.
PixelFailures intThresholdPositionDeviationCompare(const Image& a, const Image& b, std::span<const int> threshold,
                                                   int maxDeviation, const Mask& mask);

// dEQP fuzzyCompare (VK-GL-CTS framework/common/tcuFuzzyImageCompare.cpp,
// with the threshold test in tcuImageCompare.cpp fuzzyCompare): both images
// as 8-bit RGBA (RGB gets alpha 255) are blurred with the separable kernel
// {0.1, 0.8, 0.1} (edges clamped, rounded to 8 bits after each pass); then
// for every pixel not on the image border, the squared colour distance
// (per channel max(|d| - 4, 0), dEQP's MIN_ERR_THRESHOLD) to the closest of
// the other image's 3x3 neighbourhood and of bilinear samples between those
// pixels, taken from A to B and from B to A, the smaller of the two.
//   error = sum over pixels of dist2^2 / 251^4
// passes when error <= the threshold (dEQP suggests 0.02 to 0.05).
// Departures from dEQP, both for determinism: every pixel is sampled (dEQP
// skips a random 0..8 pixels between samples and scales the sum up; its
// error masks use every pixel too), and the bilinear samples lie on a fixed
// grid at quarter-pixel steps over the same neighbourhood (81 positions,
// the 9 pixel centres among them) instead of 32 random ones. So the error
// is a fixed function of the two images; it may differ slightly from a dEQP
// run's. Masked-out pixels contribute nothing.
struct FuzzyResult {
  double error = 0;
  PixelFailures contributing;  // pixels with a non-zero term in the sum
};
FuzzyResult fuzzyCompare(const Image& a, const Image& b, const Mask& mask);

// --- Primitive IDs ----------------------------------------------------------

struct IdMismatches {
  std::size_t count = 0;
  int firstX = -1, firstY = -1;  // first in row order
  std::uint32_t firstA = kNoId, firstB = kNoId;
};

struct IdCompareResult {
  std::size_t pixels = 0;
  std::size_t coveredA = 0, coveredB = 0;
  std::size_t sameTriangle = 0;  // covered in both by the same ID
  IdMismatches onlyA;            // covered in A, not in B
  IdMismatches onlyB;            // covered in B, not in A
  IdMismatches different;        // covered in both by different IDs (less the ties, when split)
  IdMismatches ties;             // different IDs whose depths tie (compare/depth_ties.h); else 0
  std::size_t mismatching() const { return onlyA.count + onlyB.count + different.count + ties.count; }
};

// Exact comparison; throws CompareError if the sizes differ.
IdCompareResult compareIds(const IdImage& a, const IdImage& b, const std::string& nameA = "A",
                           const std::string& nameB = "B");

// One flag per pixel whose IDs differ (row-major), for the heat map.
std::vector<std::uint8_t> idMismatchMask(const IdImage& a, const IdImage& b);

}  // namespace tessera::compare
