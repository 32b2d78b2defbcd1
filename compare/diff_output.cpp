// diff_output.cpp — the formatting and the output files of diff_output.h.
#include "compare/diff_output.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <ostream>

#include "cli/output_file.h"

namespace tessera::compare {

namespace fs = std::filesystem;

std::string num(double v, int precision) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", precision, v);
  return buf;
}

std::string percent(double share) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g%%", share * 100.0);
  return buf;
}

std::string position(int x, int y) {
  char buf[64];  // snprintf: GCC 12 warns (-Wrestrict, a false positive) on the chain of string + here
  std::snprintf(buf, sizeof buf, "(%d, %d)", x, y);
  return buf;
}

std::string pad(std::string s, std::size_t width) {
  if (s.size() < width) s.insert(0, width - s.size(), ' ');
  return s;
}

std::string padRight(std::string s, std::size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}

std::string joined(const std::vector<std::string>& parts, const char* separator) {
  std::string s;
  for (std::size_t i = 0; i < parts.size(); ++i) s += (i ? separator : "") + parts[i];
  return s;
}

Json jsonNumber(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json jsonPosition(int x, int y) { return x < 0 ? Json(nullptr) : Json{{"x", x}, {"y", y}}; }

int finish(bool passed, const DiffOptions& o, const Json& json, const std::function<Rgb8Image()>& heatMap,
           std::ostream& out) {
  const std::string text = o.json ? json.dump(2) + "\n" : std::string();
  std::optional<cli::StagedFile> jsonFile, image;
  if (o.json && *o.json != "-") {
    jsonFile.emplace(fs::path(*o.json));
    jsonFile->write(text);
  }
  if (o.diffImage) {
    image.emplace(*o.diffImage);
    stageRgb8Image(*image, heatMap());
  }
  if (jsonFile) jsonFile->commit();
  if (image) image->commit();
  if (o.json && *o.json == "-") out << text << std::flush;
  return passed ? kDiffPass : kDiffFail;
}

}  // namespace tessera::compare
