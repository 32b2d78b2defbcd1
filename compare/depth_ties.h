// depth_ties.h — the depth-tie-aware primitive-ID compare of `tessera diff
// --ids A_IDS B_IDS --depth A_DEPTH B_DEPTH`: of the pixels covered in both ID
// images by different triangles, those where the two depth images hold
// depths within a tolerance of each other are ties (which triangle wins the
// depth test there is a matter of rounding), counted apart from the rest.
// Which depths: each depth image's value at the pixel, i.e. the depth of the
// triangle that image's ID names there (its winner, as its depth buffer
// stored it). The other candidate's depth is in neither image, but if the
// two renderers compute one triangle's depth at a pixel within e of each
// other, a pixel where they keep different winners holds stored depths
// within e of each other (docs/diff.md). Adjacent triangles of one surface
// whose shared edge passes within rounding of the pixel centre (the edge
// rule chose, not the depth test) meet the same test, and count as ties.
// Inputs: an IdCompareResult from compareIds, the two ID images and two
// one-channel depth images of their size. Does not: read files or print.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "compare/image_compare.h"

namespace tessera::compare {

// The default tie tolerance, in ULPs of the stored float depth (the depth
// quantum at that depth, so the same at every depth and in every depth
// convention): Tessera against llvmpipe over the reference scenes at three
// sizes, every tie lay within 25 ULPs and the only other different-triangle
// pixel 30414 ULPs apart (docs/diff.md has the figures).
inline constexpr std::uint32_t kDefaultTieUlps = 32;

// How close two depths must be for differing IDs to be a tie. Both depths
// must be finite.
struct DepthTolerance {
  enum class Unit { Ulp, Absolute };
  Unit unit = Unit::Ulp;
  std::uint32_t ulps = kDefaultTieUlps;  // Ulp: ulpDistance(zA, zB) <= ulps (float_compare.h)
  double absolute = 0;                   // Absolute: |zA - zB| <= absolute, in double

  bool within(float zA, float zB) const;
  // "32ulp" or the absolute value as "%.9g".
  std::string text() const;
};

struct DepthTies {
  // The depths at r.ties' first pixel and at r.different's first pixel
  // (NaN when there is none).
  float tieDepthA = 0, tieDepthB = 0, differentDepthA = 0, differentDepthB = 0;
  double maxTieGap = 0;           // the largest |zA - zB| over the ties
  std::uint64_t maxTieUlps = 0;   // the largest ULP distance over the ties
  std::vector<std::uint8_t> tieMask;  // 1 per tie pixel, row-major
};

// Moves the ties out of r.different into r.ties (each with its first pixel
// in row order). `depthA` and `depthB` have one channel and the ID images'
// size, else CompareError naming them.
DepthTies splitDepthTies(IdCompareResult& r, const IdImage& a, const IdImage& b, const Image& depthA,
                         const Image& depthB, const DepthTolerance& tolerance, const std::string& nameA = "A depth",
                         const std::string& nameB = "B depth");

}  // namespace tessera::compare
