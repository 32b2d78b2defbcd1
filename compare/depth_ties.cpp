// depth_ties.cpp — splitting the different-triangle pixels of an ID compare
// into depth ties and the rest (depth_ties.h).
#include "compare/depth_ties.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <utility>

#include "compare/float_compare.h"

namespace tessera::compare {

bool DepthTolerance::within(float zA, float zB) const {
  if (!std::isfinite(zA) || !std::isfinite(zB)) return false;
  if (unit == Unit::Ulp) return ulpDistance(zA, zB) <= ulps;
  return std::fabs(double(zA) - double(zB)) <= absolute;
}

std::string DepthTolerance::text() const {
  if (unit == Unit::Ulp) return std::to_string(ulps) + "ulp";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", absolute);
  return buf;
}

DepthTies splitDepthTies(IdCompareResult& r, const IdImage& a, const IdImage& b, const Image& depthA,
                         const Image& depthB, const DepthTolerance& tolerance, const std::string& nameA,
                         const std::string& nameB) {
  checkSameSize(a.width, a.height, b.width, b.height);
  for (const auto& [depth, name] : {std::pair{&depthA, &nameA}, std::pair{&depthB, &nameB}}) {
    checkSameSize(depth->width, depth->height, a.width, a.height, *name, "primitive-ID image A");
    if (depth->channels != 1) {
      throw CompareError(*name + " has " + std::to_string(depth->channels) + " channels: a depth image has one");
    }
  }
  const float nan = std::numeric_limits<float>::quiet_NaN();
  DepthTies t{nan, nan, nan, nan, 0.0, 0, std::vector<std::uint8_t>(a.ids.size(), 0)};
  IdMismatches different, ties;
  const std::size_t w = std::size_t(a.width);
  for (std::size_t p = 0; p < a.ids.size(); ++p) {
    if (a.ids[p] == kNoId || b.ids[p] == kNoId || a.ids[p] == b.ids[p]) continue;
    const float zA = depthA.pixels[p], zB = depthB.pixels[p];
    const bool tie = tolerance.within(zA, zB);
    IdMismatches& m = tie ? ties : different;
    if (m.count++ == 0) {
      m.firstX = int(p % w);
      m.firstY = int(p / w);
      m.firstA = a.ids[p];
      m.firstB = b.ids[p];
      (tie ? t.tieDepthA : t.differentDepthA) = zA;
      (tie ? t.tieDepthB : t.differentDepthB) = zB;
    }
    if (!tie) continue;
    t.tieMask[p] = 1;
    t.maxTieGap = std::max(t.maxTieGap, std::fabs(double(zA) - double(zB)));
    t.maxTieUlps = std::max(t.maxTieUlps, ulpDistance(zA, zB));
  }
  r.different = different;
  r.ties = ties;
  return t;
}

}  // namespace tessera::compare
