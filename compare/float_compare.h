// float_compare.h — per-pixel tests on the float values themselves, with no
// 8-bit quantization: for depth images (one float channel Z) and float
// colour, as `tessera diff --test float:T, relative:R, ulp:N` run them.
// They follow the Khronos CTS (VK-GL-CTS framework/common/tcuImageCompare.cpp):
// floatThresholdCompare (per channel |a - b| <= threshold) and
// floatUlpThresholdCompare (per channel ULP distance <= threshold, denormals
// counted as zero: its computeFloatFlushRelaxedULPDiff); the relative test has
// no dEQP counterpart. Written from those definitions, not from their code.
// Inputs: two images of the same size and channel layout, a mask.
// Outputs: the failing pixels and the largest error per channel.
// Does not: read files or print (compare/diff_command.h).
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "compare/image_compare.h"

namespace tessera::compare {

// The ULP distance of two floats: how many representable floats lie between
// them, stepping from one to the other, with every denormal counted as 0
// (dEQP's "flush relaxed" distance: a GPU that flushes denormals to zero is
// 0 ULPs from one that keeps them). So +0 and -0 are 0 apart, 1.0 and its
// float neighbours 1 apart either side, FLT_MIN and -FLT_MIN 2 apart (through
// zero), a denormal and FLT_MIN 1 apart. Two NaNs are 0 apart and two equal
// infinities 0 apart; NaN against anything else, and an infinity against
// anything but itself, return kNoUlpDistance (dEQP counts +inf as one step
// above FLT_MAX; here, as everywhere in `tessera diff`, a value that is not
// finite in one image only fails).
inline constexpr std::uint64_t kNoUlpDistance = ~std::uint64_t(0);
std::uint64_t ulpDistance(float a, float b);

// The relative difference |a - b| / max(|a|, |b|) in double; 0 when a == b
// (so +0 against -0 is 0), 1 when exactly one of them is zero. NaN when it
// is undefined (NaN, or an infinity, against another value).
double relativeDifference(float a, float b);

// A float test's outcome: the failing pixels, and per channel the largest
// error over the compared pixels whose values are both finite (or the same
// NaN or infinity): |a - b|, the relative difference, or the ULP distance.
struct FloatFailures {
  PixelFailures failures;
  std::vector<double> maxError;  // per channel
  double worstError = 0;         // the largest of maxError
  int worstX = -1, worstY = -1, worstChannel = -1;  // -1 when every error is 0
};

// Per-pixel thresholds, one value for all channels or one per channel (else
// CompareError); a pixel fails when some channel exceeds its threshold or
// holds NaN or an infinity the other image does not hold too.

// dEQP floatThresholdCompare: passes when |a - b| <= threshold[c], the
// difference taken in double (exact for floats within a factor 2^29 of each
// other), so a difference of exactly T passes and one a ULP more fails.
FloatFailures floatThresholdCompare(const Image& a, const Image& b, std::span<const double> threshold,
                                    const Mask& mask);

// Passes when |a - b| <= threshold[c] * max(|a|, |b|), in double: scale-free,
// for values that span magnitudes (reversed-Z depth). a == b always passes
// (both zero included); a value against 0 passes only with threshold >= 1.
FloatFailures relativeThresholdCompare(const Image& a, const Image& b, std::span<const double> threshold,
                                       const Mask& mask);

// dEQP floatUlpThresholdCompare: passes when ulpDistance(a, b) <= threshold[c].
FloatFailures floatUlpThresholdCompare(const Image& a, const Image& b, std::span<const std::uint32_t> threshold,
                                       const Mask& mask);

}  // namespace tessera::compare
