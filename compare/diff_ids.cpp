// diff_ids.cpp — `tessera diff` on primitive-ID images: the exact compare,
// its mismatches split by kind, and with --depth the depth ties split off
// (depth_ties.h); the summary, the JSON and the ID heat map.
#include <optional>
#include <ostream>

#include "compare/depth_ties.h"
#include "compare/diff_output.h"
#include "compare/float_compare.h"

namespace tessera::compare {
namespace {

std::string idText(std::uint32_t id) { return id == kNoId ? std::string("none") : std::to_string(id); }

// "depth A 0.5, B 0.50000006 (1 ULP(s) apart)": the depths as stored (9
// digits tell any two floats apart).
std::string depthPair(float zA, float zB) {
  const std::uint64_t u = ulpDistance(zA, zB);
  return "depth A " + num(zA, 9) + ", B " + num(zB, 9) +
         (u == kNoUlpDistance ? std::string(" (not comparable)") : " (" + std::to_string(u) + " ULP(s) apart)");
}

Json jsonMismatch(const IdMismatches& m, std::optional<std::pair<float, float>> depths = std::nullopt) {
  Json first = nullptr;
  if (m.count) {
    first = {{"x", m.firstX}, {"y", m.firstY}, {"a", m.firstA}, {"b", m.firstB}};
    if (depths) {
      first["depth_a"] = jsonNumber(depths->first);
      first["depth_b"] = jsonNumber(depths->second);
    }
  }
  return Json{{"count", m.count}, {"first", first}};
}

}  // namespace

int runIdDiff(const DiffOptions& o, const IdImage& a, const IdImage& b, std::ostream& summary, std::ostream& out) {
  IdCompareResult r = compareIds(a, b, o.a.string(), o.b.string());
  std::optional<DepthTies> ties;
  if (o.depth) {
    const Image depthA = readDepthFile(o.depth->first), depthB = readDepthFile(o.depth->second);
    ties = splitDepthTies(r, a, b, depthA, depthB, o.tieDepth, o.depth->first.string(), o.depth->second.string());
  }
  const std::size_t failing = r.mismatching() - (o.tiesFail ? 0 : r.ties.count);
  const bool passed = failing == 0;
  summary << o.a.string() << " vs " << o.b.string() << ": primitive IDs, " << a.width << "x" << a.height << " ("
          << r.pixels << " pixels; positions (x, y), row 0 at the top)\n";
  summary << "covered: " << r.coveredA << " in A, " << r.coveredB << " in B; the same triangle: " << r.sameTriangle
          << "\n";
  summary << "mismatching pixels: " << r.mismatching() << " ("
          << percent(r.pixels ? double(r.mismatching()) / double(r.pixels) : 0.0) << ")\n";
  auto line = [&](const char* name, const IdMismatches& m, std::optional<std::pair<float, float>> depths) {
    summary << "  " << padRight(name, 20) << pad(std::to_string(m.count), 9);
    if (m.count) {
      summary << ", the first at " << position(m.firstX, m.firstY) << ": A " << idText(m.firstA) << ", B "
              << idText(m.firstB);
      if (depths) summary << "; " << depthPair(depths->first, depths->second);
    }
    summary << "\n";
  };
  line("covered only in A", r.onlyA, std::nullopt);
  line("covered only in B", r.onlyB, std::nullopt);
  std::optional<std::pair<float, float>> differentDepths, tieDepths;
  if (ties) {
    differentDepths = std::pair{ties->differentDepthA, ties->differentDepthB};
    tieDepths = std::pair{ties->tieDepthA, ties->tieDepthB};
  }
  line("different triangle", r.different, differentDepths);
  if (ties) {
    line("depth tie", r.ties, tieDepths);
    summary << "ties: " << r.ties.count << " (different triangles whose depths in " << o.depth->first.string()
            << " and " << o.depth->second.string() << " lie within " << o.tieDepth.text() << " of each other";
    if (r.ties.count) {
      summary << "; the farthest apart " << ties->maxTieUlps << " ULP(s), " << num(ties->maxTieGap);
    }
    summary << "): " << (o.tiesFail ? "they fail (--ties fail)" : "they pass (--ties fail fails them)") << "\n";
    summary << "test exact, ties " << (o.tiesFail ? "fail" : "pass") << ": " << (passed ? "PASS" : "FAIL") << "\n";
  } else {
    summary << "test exact: " << (passed ? "PASS" : "FAIL") << "\n";
  }

  Json json{{"a", o.a.string()},
            {"b", o.b.string()},
            {"kind", "ids"},
            {"width", a.width},
            {"height", a.height},
            {"pixels", r.pixels},
            {"covered_a", r.coveredA},
            {"covered_b", r.coveredB},
            {"same_triangle", r.sameTriangle},
            {"mismatching", r.mismatching()},
            {"only_in_a", jsonMismatch(r.onlyA)},
            {"only_in_b", jsonMismatch(r.onlyB)},
            {"different_triangle", jsonMismatch(r.different, differentDepths)}};
  Json test{{"spec", "exact"}};
  if (ties) {
    Json tolerance{{"text", o.tieDepth.text()}};
    if (o.tieDepth.unit == DepthTolerance::Unit::Ulp) {
      tolerance["ulps"] = o.tieDepth.ulps;
    } else {
      tolerance["absolute"] = o.tieDepth.absolute;
    }
    json["depth"] = Json::array({o.depth->first.string(), o.depth->second.string()});
    json["depth_ties"] = jsonMismatch(r.ties, tieDepths);
    json["depth_ties"]["tolerance"] = tolerance;
    json["depth_ties"]["max_gap"] = ties->maxTieGap;
    json["depth_ties"]["max_ulps"] = ties->maxTieUlps;
    json["depth_ties"]["pass"] = !o.tiesFail;
    json["failing_pixels"] = failing;
    test["ties"] = o.tiesFail ? "fail" : "pass";
  }
  test["passed"] = passed;
  json["test"] = test;
  json["passed"] = passed;
  return finish(passed, o, json,
                [&] { return idHeatMap(a, b, ties ? ties->tieMask : std::vector<std::uint8_t>{}); }, out);
}

}  // namespace tessera::compare
