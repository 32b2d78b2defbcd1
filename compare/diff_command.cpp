#include "compare/diff_command.h"

#include "cli/command_line.h"
#include "cli/output_file.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <ostream>

#include <nlohmann/json.hpp>

#include "compare/heat_map.h"
#include "compare/image_compare.h"
#include "compare/image_files.h"

namespace tessera::compare {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

std::string usageMessage(const std::string& message) { return message + " (see tessera diff --help)"; }

// The whole of `text` as a decimal integer in [lo, hi].
int parseInt(std::string_view what, std::string_view text, int lo, int hi) {
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
    throw DiffUsageError(usageMessage(std::string(what) + ": '" + std::string(text) + "' is not an integer"));
  }
  if (value < lo || value > hi) {
    throw DiffUsageError(std::string(what) + ": " + std::string(text) + " is out of range " + std::to_string(lo) +
                         ".." + std::to_string(hi));
  }
  return value;
}

// The whole of `text` as a finite decimal number.
double parseNumber(std::string_view what, std::string_view text) {
  double value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
    throw DiffUsageError(usageMessage(std::string(what) + ": '" + std::string(text) + "' is not a number"));
  }
  return value;
}

std::vector<std::string_view> splitCommas(std::string_view text) {
  std::vector<std::string_view> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    parts.push_back(text.substr(start, comma - start));
    if (comma == std::string_view::npos) return parts;
    start = comma + 1;
  }
}

// A threshold: "0.004", "1/255".
double parseThreshold(std::string_view text) {
  double value = 0;
  if (const std::size_t slash = text.find('/'); slash != std::string_view::npos) {
    const double num = parseNumber("--threshold", text.substr(0, slash));
    const double den = parseNumber("--threshold", text.substr(slash + 1));
    if (den <= 0) throw DiffUsageError("--threshold: '" + std::string(text) + "' divides by a non-positive number");
    value = num / den;
  } else {
    value = parseNumber("--threshold", text);
  }
  if (value < 0) throw DiffUsageError("--threshold: '" + std::string(text) + "' is negative");
  return value;
}

// --- Formatting -------------------------------------------------------------

std::string num(double v, int precision = 6) {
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

std::string position(int x, int y) { return "(" + std::to_string(x) + ", " + std::to_string(y) + ")"; }

std::string pad(std::string s, std::size_t width) {
  if (s.size() < width) s.insert(0, width - s.size(), ' ');
  return s;
}

std::string padRight(std::string s, std::size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}

std::string joined(const std::vector<std::string>& parts, const char* separator = ",") {
  std::string s;
  for (std::size_t i = 0; i < parts.size(); ++i) s += (i ? separator : "") + parts[i];
  return s;
}

std::vector<float> pixelValues(const Image& image, int x, int y) {
  std::vector<float> v;
  for (int c = 0; c < image.channels; ++c) v.push_back(image.at(x, y, c));
  return v;
}

std::string tuple(const std::vector<float>& v) {
  std::vector<std::string> parts;
  for (float f : v) parts.push_back(num(f));
  return "(" + joined(parts, ", ") + ")";
}

// JSON has no infinity or NaN: those become null.
Json jsonNumber(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json jsonPosition(int x, int y) { return x < 0 ? Json(nullptr) : Json{{"x", x}, {"y", y}}; }

Json jsonValues(const std::vector<float>& v) {
  Json a = Json::array();
  for (float f : v) a.push_back(jsonNumber(f));
  return a;
}

// --- The test ---------------------------------------------------------------

struct TestOutcome {
  bool passed = false;
  std::string definition;  // what the test is, in a line
  std::string result;      // what it found, in a line
  std::vector<std::uint8_t> failMask;  // per pixel, for the heat map; empty if none
  Json json;
};

std::string thresholdText(const std::vector<int>& t) {
  std::vector<std::string> parts;
  for (int v : t) parts.push_back(std::to_string(v));
  return joined(parts);
}

Json jsonInts(const std::vector<int>& t) {
  Json a = Json::array();
  for (int v : t) a.push_back(v);
  return a;
}

// Adds the pixels with NaN/Inf in one image only to a per-pixel test.
void addNonFinite(PixelFailures& f, const NonFinite& nonFinite, int width) {
  for (std::size_t p = 0; p < nonFinite.pixels.size(); ++p) {
    if (!nonFinite.pixels[p] || f.failMask[p]) continue;
    if (f.failing == 0 || std::size_t(f.firstY) * std::size_t(width) + std::size_t(f.firstX) > p) {
      f.firstX = int(p % std::size_t(width));
      f.firstY = int(p / std::size_t(width));
    }
    ++f.failing;
    f.failMask[p] = 1;
  }
}

TestOutcome pixelOutcome(PixelFailures f, const NonFinite& nonFinite, const Image& a, std::size_t compared) {
  addNonFinite(f, nonFinite, a.width);
  TestOutcome o;
  o.passed = f.failing == 0 && compared + nonFinite.count > 0;
  o.result = std::to_string(f.failing) + " pixel(s) fail";
  if (compared + nonFinite.count > 0) o.result += " (" + percent(double(f.failing) / double(compared + nonFinite.count)) + ")";
  if (f.failing) o.result += ", the first at " + position(f.firstX, f.firstY);
  o.json = {{"failing_pixels", f.failing}, {"first_failing", jsonPosition(f.firstX, f.firstY)}};
  o.failMask = std::move(f.failMask);
  return o;
}

TestOutcome runColorTest(const DiffTest& test, const Image& a, const Image& b, const Mask& mask,
                         const NonFinite& nonFinite, const ImageStats& stats) {
  TestOutcome o;
  switch (test.kind) {
    case DiffTest::Kind::Exact:
      o = pixelOutcome(exactCompare(a, b, mask), nonFinite, a, stats.comparedPixels);
      o.definition = "every compared value equal";
      break;
    case DiffTest::Kind::Threshold:
      o = pixelOutcome(intThresholdCompare(a, b, test.threshold, mask), nonFinite, a, stats.comparedPixels);
      o.definition = "dEQP intThresholdCompare: every channel within " + thresholdText(test.threshold) +
                     " 8-bit level(s)";
      o.json["threshold"] = jsonInts(test.threshold);
      break;
    case DiffTest::Kind::Deviation:
      o = pixelOutcome(intThresholdPositionDeviationCompare(a, b, test.threshold, test.maxDeviation, mask),
                       nonFinite, a, stats.comparedPixels);
      o.definition = "dEQP intThresholdPositionDeviationCompare: within " + thresholdText(test.threshold) +
                     " 8-bit level(s) of a pixel at most " + std::to_string(test.maxDeviation) +
                     " pixel(s) away, checked both ways";
      o.json["threshold"] = jsonInts(test.threshold);
      o.json["max_deviation"] = test.maxDeviation;
      break;
    case DiffTest::Kind::Fuzzy: {
      FuzzyResult r = fuzzyCompare(a, b, mask);
      TestOutcome px = pixelOutcome(std::move(r.contributing), nonFinite, a, stats.comparedPixels);
      o.failMask = std::move(px.failMask);
      o.passed = r.error <= test.maxFuzzyError && nonFinite.count == 0 && stats.comparedPixels > 0;
      o.definition = "dEQP fuzzyCompare: error <= " + num(test.maxFuzzyError);
      o.result = "error " + num(r.error) + "; " + px.result + " (contribute to the error";
      o.result += nonFinite.count ? ", or hold NaN/Inf in one image only)" : ")";
      o.json = {{"error", r.error}, {"max_error", test.maxFuzzyError}, {"contributing_pixels", px.json["failing_pixels"]},
                {"first_contributing", px.json["first_failing"]}};
      break;
    }
    case DiffTest::Kind::Psnr:
      o.passed = stats.overall.psnr >= test.minPsnr && nonFinite.count == 0 && stats.comparedPixels > 0;
      o.definition = "overall PSNR >= " + num(test.minPsnr) + " dB";
      o.result = "PSNR " + num(stats.overall.psnr, 5) + " dB";
      if (nonFinite.count) o.result += "; " + std::to_string(nonFinite.count) + " pixel(s) with NaN/Inf in one image only";
      o.json = {{"psnr", jsonNumber(stats.overall.psnr)}, {"min_psnr", test.minPsnr}};
      if (nonFinite.count) o.failMask = nonFinite.pixels;
      break;
  }
  if (stats.comparedPixels + nonFinite.count == 0) o.result += "; no pixel compared (the mask is empty): FAIL";
  o.json["passed"] = o.passed;
  return o;
}

// --- Output -----------------------------------------------------------------

Json jsonErrorStats(const ErrorStats& s, const Image& a, const Image& b) {
  Json j{{"mean_abs", s.meanAbs}, {"rmse", s.rmse}, {"max_abs", s.maxAbs}, {"psnr", jsonNumber(s.psnr)}};
  if (s.worstX < 0) {
    j["worst"] = nullptr;
  } else {
    j["worst"] = {{"x", s.worstX},
                  {"y", s.worstY},
                  {"channel", a.channelNames[std::size_t(s.worstChannel)]},
                  {"a", jsonValues(pixelValues(a, s.worstX, s.worstY))},
                  {"b", jsonValues(pixelValues(b, s.worstX, s.worstY))}};
  }
  return j;
}

std::string statsRow(const std::string& name, const ErrorStats& s) {
  return padRight(name, 8) + pad(num(s.meanAbs), 14) + pad(num(s.rmse), 14) + pad(num(s.maxAbs), 14) +
         pad(num(s.psnr, 5), 11) + "\n";
}

std::string describeMask(const DiffOptions& o) {
  std::vector<std::string> parts;
  if (o.maskAlpha) parts.push_back("alpha > 0 in both");
  if (o.maskIds) parts.push_back("covered in both " + o.maskIds->first.string() + " and " + o.maskIds->second.string());
  return parts.empty() ? "none" : joined(parts, ", and ");
}

// Writes the JSON file and the heat map as `tessera render` writes its
// outputs (cli/output_file.h): both are staged, and renamed into place only
// once both are written, so a failure leaves every existing file as it was.
// JSON for "-" goes to `out`, after the files.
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

int runIds(const DiffOptions& o, const IdImage& a, const IdImage& b, std::ostream& summary, std::ostream& out) {
  const IdCompareResult r = compareIds(a, b, o.a.string(), o.b.string());
  const bool passed = r.mismatching() == 0;
  summary << o.a.string() << " vs " << o.b.string() << ": primitive IDs, " << a.width << "x" << a.height << " ("
          << r.pixels << " pixels; positions (x, y), row 0 at the top)\n";
  summary << "covered: " << r.coveredA << " in A, " << r.coveredB << " in B; the same triangle: " << r.sameTriangle
          << "\n";
  summary << "mismatching pixels: " << r.mismatching() << " ("
          << percent(r.pixels ? double(r.mismatching()) / double(r.pixels) : 0.0) << ")\n";
  auto line = [&](const char* name, const IdMismatches& m) {
    summary << "  " << padRight(name, 20) << pad(std::to_string(m.count), 9);
    if (m.count) {
      summary << ", the first at " << position(m.firstX, m.firstY) << ": A ";
      summary << (m.firstA == kNoId ? std::string("none") : std::to_string(m.firstA)) << ", B ";
      summary << (m.firstB == kNoId ? std::string("none") : std::to_string(m.firstB));
    }
    summary << "\n";
  };
  line("covered only in A", r.onlyA);
  line("covered only in B", r.onlyB);
  line("different triangle", r.different);
  summary << "test exact: " << (passed ? "PASS" : "FAIL") << "\n";

  auto jsonMismatch = [](const IdMismatches& m) {
    Json first = nullptr;
    if (m.count) first = {{"x", m.firstX}, {"y", m.firstY}, {"a", m.firstA}, {"b", m.firstB}};
    return Json{{"count", m.count}, {"first", first}};
  };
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
            {"different_triangle", jsonMismatch(r.different)},
            {"test", {{"spec", "exact"}, {"passed", passed}}},
            {"passed", passed}};
  return finish(passed, o, json, [&] { return idHeatMap(a, b); }, out);
}

int runColor(const DiffOptions& o, ImageFile& fileA, ImageFile& fileB, std::ostream& summary, std::ostream& out) {
  Image& a = fileA.color;
  Image& b = fileB.color;
  const std::string nameA = o.a.string(), nameB = o.b.string();
  checkSameSize(a.width, a.height, b.width, b.height, nameA, nameB);
  const int channelsA = a.channels, channelsB = b.channels;
  Mask mask;
  if (o.maskAlpha) mask = maskFromAlpha(a, b, nameA, nameB);  // before an RGBA/RGB match drops an alpha
  matchChannelLayouts(a, b, nameA, nameB);
  if (o.maskIds) {
    const IdImage idsA = readIdFile(o.maskIds->first), idsB = readIdFile(o.maskIds->second);
    checkSameSize(a.width, a.height, idsA.width, idsA.height, nameA, o.maskIds->first.string());
    checkSameSize(a.width, a.height, idsB.width, idsB.height, nameA, o.maskIds->second.string());
    mask = intersectMasks(mask, maskFromIds(idsA, idsB));
  }
  const NonFinite nonFinite = findNonFiniteMismatches(a, b, mask);
  const ImageStats stats = computeStats(a, b, mask, nonFinite, o.thresholds);
  const TestOutcome test = runColorTest(o.test, a, b, mask, nonFinite, stats);
  const std::size_t pixels = a.pixelCount(), inMask = mask.count(pixels);

  // The summary.
  summary << nameA << " vs " << nameB << ": " << a.width << "x" << a.height << ", channels "
          << joined(a.channelNames) << " (A " << fileA.storedType << ", B " << fileB.storedType << ")";
  if (channelsA != channelsB) summary << ", alpha of the RGBA image ignored";
  summary << "\n";
  summary << "compared: " << stats.comparedPixels << " of " << pixels << " pixels ("
          << percent(pixels ? double(stats.comparedPixels) / double(pixels) : 0.0) << "), mask: " << describeMask(o)
          << "\n";
  if (nonFinite.count) {
    summary << "NaN/Inf in one image only: " << nonFinite.count << " pixel(s), the first at "
            << position(nonFinite.firstX, nonFinite.firstY) << " (left out of the statistics, failing every test)\n";
  }
  summary << padRight("channel", 8) << pad("mean abs", 14) << pad("RMSE", 14) << pad("max abs", 14)
          << pad("PSNR dB", 11) << "\n";
  for (std::size_t c = 0; c < stats.channels.size(); ++c) summary << statsRow(a.channelNames[c], stats.channels[c]);
  summary << statsRow("all", stats.overall);
  if (stats.overall.worstX >= 0) {
    const ErrorStats& s = stats.overall;
    summary << "worst pixel " << position(s.worstX, s.worstY) << " (x, y; row 0 at the top), channel "
            << a.channelNames[std::size_t(s.worstChannel)] << ", |A - B| = " << num(s.maxAbs) << ":\n"
            << "  A = " << tuple(pixelValues(a, s.worstX, s.worstY)) << "\n"
            << "  B = " << tuple(pixelValues(b, s.worstX, s.worstY)) << "\n";
  } else if (stats.comparedPixels) {
    summary << "no difference\n";
  }
  for (std::size_t i = 0; i < stats.overThreshold.size(); ++i) {
    const ThresholdCount& t = stats.overThreshold[i];
    summary << (i == 0 ? "pixels off by more than " : "                        ")
            << padRight(o.thresholdTexts[i] + ":", 8) << pad(std::to_string(t.pixels), 9) << " ("
            << percent(t.share) << ")\n";
  }
  summary << "test " << o.test.spec << " (" << test.definition << "): " << (test.passed ? "PASS" : "FAIL") << "\n"
          << "  " << test.result << "\n";

  // The JSON.
  Json channelNames = Json::array();
  for (const std::string& n : a.channelNames) channelNames.push_back(n);
  Json perChannel = Json::object();
  for (std::size_t c = 0; c < stats.channels.size(); ++c) {
    perChannel[a.channelNames[c]] = jsonErrorStats(stats.channels[c], a, b);
  }
  Json over = Json::array();
  for (std::size_t i = 0; i < stats.overThreshold.size(); ++i) {
    const ThresholdCount& t = stats.overThreshold[i];
    over.push_back({{"threshold", t.threshold}, {"text", o.thresholdTexts[i]}, {"pixels", t.pixels}, {"share", t.share}});
  }
  Json testJson{{"spec", o.test.spec}, {"definition", test.definition}};
  testJson.update(test.json);
  Json json{{"a", nameA},
            {"b", nameB},
            {"kind", "color"},
            {"width", a.width},
            {"height", a.height},
            {"channels", channelNames},
            {"stored_types", {{"a", fileA.storedType}, {"b", fileB.storedType}}},
            {"mask",
             {{"alpha", o.maskAlpha},
              {"ids", o.maskIds ? Json::array({o.maskIds->first.string(), o.maskIds->second.string()}) : Json(nullptr)},
              {"pixels", inMask},
              {"share", pixels ? double(inMask) / double(pixels) : 0.0}}},
            {"compared_pixels", stats.comparedPixels},
            {"nonfinite_mismatches",
             {{"count", nonFinite.count}, {"first", jsonPosition(nonFinite.firstX, nonFinite.firstY)}}},
            {"overall", jsonErrorStats(stats.overall, a, b)},
            {"per_channel", perChannel},
            {"over_threshold", over},
            {"test", testJson},
            {"passed", test.passed}};
  return finish(test.passed, o, json, [&] { return colorHeatMap(a, b, mask, test.failMask); },
                out);
}

int run(const DiffOptions& o, std::ostream& out, std::ostream& err) {
  std::ostream& summary = o.json && *o.json == "-" ? err : out;
  ImageFile fileA = readImageFile(o.a);
  ImageFile fileB = readImageFile(o.b);
  if (o.ids || fileA.isIds || fileB.isIds) {
    for (const auto& [file, path] : {std::pair{&fileA, &o.a}, std::pair{&fileB, &o.b}}) {
      if (!file->isIds) {
        throw FileError(*path, std::string("not a primitive-ID image (want one uint32 channel, found ") +
                                   std::to_string(file->color.channels) + " channel(s) of " + file->storedType +
                                   ")" + (o.ids ? "" : ", but the other image is one"));
      }
    }
    if (o.testGiven && o.test.kind != DiffTest::Kind::Exact) {
      throw DiffUsageError("primitive-ID images are compared exactly: --test " + o.test.spec + " does not apply");
    }
    if (o.maskAlpha || o.maskIds) throw DiffUsageError("--mask and --mask-ids do not apply to primitive-ID images");
    return runIds(o, fileA.ids, fileB.ids, summary, out);
  }
  return runColor(o, fileA, fileB, summary, out);
}

}  // namespace

DiffTest parseDiffTest(std::string_view spec) {
  DiffTest t;
  t.spec = std::string(spec);
  const std::size_t colon = spec.find(':');
  const std::string_view name = spec.substr(0, colon);
  const std::string_view args = colon == std::string_view::npos ? std::string_view() : spec.substr(colon + 1);
  auto requireArgs = [&](const char* form) {
    if (colon == std::string_view::npos || args.empty()) {
      throw DiffUsageError(usageMessage("--test " + std::string(spec) + ": write " + form));
    }
  };
  if (name == "exact") {
    if (colon != std::string_view::npos) throw DiffUsageError("--test exact takes no value");
    t.kind = DiffTest::Kind::Exact;
  } else if (name == "psnr") {
    requireArgs("psnr:DB (for example psnr:60)");
    t.kind = DiffTest::Kind::Psnr;
    t.minPsnr = parseNumber("--test psnr", args);
  } else if (name == "threshold") {
    requireArgs("threshold:T or threshold:T,T,T,T (8-bit levels)");
    t.kind = DiffTest::Kind::Threshold;
    t.threshold.clear();
    for (std::string_view part : splitCommas(args)) t.threshold.push_back(parseInt("--test threshold", part, 0, 255));
    if (t.threshold.size() > 4) throw DiffUsageError("--test threshold: at most 4 values (one per channel)");
  } else if (name == "deviation") {
    requireArgs("deviation:T,N (T 8-bit levels, N pixels)");
    const std::vector<std::string_view> parts = splitCommas(args);
    if (parts.size() != 2) throw DiffUsageError(usageMessage("--test " + std::string(spec) + ": write deviation:T,N"));
    t.kind = DiffTest::Kind::Deviation;
    t.threshold = {parseInt("--test deviation threshold", parts[0], 0, 255)};
    t.maxDeviation = parseInt("--test deviation distance", parts[1], 0, 64);
  } else if (name == "fuzzy") {
    requireArgs("fuzzy:E (for example fuzzy:0.05)");
    t.kind = DiffTest::Kind::Fuzzy;
    t.maxFuzzyError = parseNumber("--test fuzzy", args);
    if (t.maxFuzzyError < 0) throw DiffUsageError("--test fuzzy: the error bound must be >= 0");
  } else {
    throw DiffUsageError(usageMessage("--test: unknown test '" + std::string(spec) +
                                      "' (threshold:T, deviation:T,N, fuzzy:E, psnr:DB or exact)"));
  }
  return t;
}

namespace {

// The words of a `tessera diff` command line, before their checks.
struct DiffWords {
  std::vector<std::string> files;
  std::optional<std::string> test, thresholds, mask, json, diffImage;
  std::pair<std::string, std::string> maskIds;
  const CLI::Option* maskIdsOption = nullptr;
};

// The diff command's options; its help is generated from them (cli/help.h).
std::unique_ptr<CLI::App> diffApp(DiffWords& w, DiffOptions& o) {
  auto app = cli::makeApp(
      "diff",
      "Compares image B with image A (PNG, EXR, TIFF: any file OpenImageIO reads) and\n"
      "exits 0 when the chosen test passes, 1 when it fails, 2 on an error (bad usage,\n"
      "an unreadable file, different sizes or channel layouts).\n"
      "\n"
      "Values are compared normalized: 8-bit files as byte/255, 16-bit as value/65535,\n"
      "float files as stored; no transfer function is undone (render Tessera's PNG with\n"
      "--srgb to compare with an sRGB-encoded image). RGBA against RGB compares R, G, B.\n"
      "Positions are (x, y) with row 0 at the top.\n"
      "\n"
      "The summary gives per channel and overall the mean abs difference, RMSE, max abs\n"
      "difference and PSNR = 20 log10(1 / RMSE) (peak 1.0), the worst pixel with both\n"
      "values, and how many pixels have some channel off by more than each threshold.",
      "Example: tessera diff mine.png tessera.png --test deviation:2,1 --diff-image d.png");
  cli::required(app->add_option("files", w.files, "the two images: A (the reference) and B")->type_name("A B"));
  cli::addValue(*app, "--test", w.test, "SPEC",
                "the pass/fail test (default threshold:1):\n"
                "  threshold:T[,T...]  every channel within T 8-bit levels\n"
                "                      (one T, or one per channel);\n"
                "                      dEQP intThresholdCompare\n"
                "  deviation:T,N       as threshold:T, but a pixel also\n"
                "                      passes if A's value lies within T\n"
                "                      of a B pixel at most N pixels away\n"
                "                      in x and y and B's value within T\n"
                "                      of such an A pixel (both ways);\n"
                "                      absorbs edge-rule differences;\n"
                "                      dEQP intThresholdPositionDeviation-\n"
                "                      Compare\n"
                "  fuzzy:E             dEQP fuzzyCompare error <= E (dEQP\n"
                "                      suggests 0.02..0.05); RGB(A) only;\n"
                "                      deterministic: every pixel, fixed\n"
                "                      sample grid (see docs/diff.md)\n"
                "  psnr:DB             overall PSNR >= DB decibels\n"
                "  exact               every value equal (the only test,\n"
                "                      and the default, for ID images)\n"
                "8-bit levels: values as round(clamp(v,0,1)*255), the stored\n"
                "bytes of an 8-bit file. A pixel with NaN or Inf in one\n"
                "image only fails every test.");
  cli::addValue(*app, "--threshold", w.thresholds, "LIST",
                "thresholds for the pixel counts, normalized values or\n"
                "fractions, comma-separated (default 0,1/255,8/255)");
  cli::addValue(*app, "--mask", w.mask, "alpha", "compare only pixels whose alpha is > 0 in both images");
  w.maskIdsOption = app->add_option("--mask-ids", w.maskIds,
                                    "compare only pixels covered in both primitive-ID images\n"
                                    "(tessera render --primitive-ids; 4294967295 = none)")
                        ->type_name("A_IDS B_IDS");
  cli::addFlag(*app, "--ids", o.ids,
               "A and B are primitive-ID images (one uint32 channel;\n"
               "detected without --ids too): exact compare, mismatches\n"
               "split into covered only in A, only in B, and a different\n"
               "triangle");
  cli::addValue(*app, "--json", w.json, "PATH|-",
                "write the results as JSON to PATH, or to stdout with '-'\n"
                "(the summary then goes to stderr)");
  cli::addValue(*app, "--diff-image", w.diffImage, "PATH",
                "write a heat map (8-bit sRGB RGB, .png recommended): per\n"
                "pixel the largest channel difference d on the viridis\n"
                "ramp at log2(1 + 255 d) / 8 (1 level = 1/8, 15 levels =\n"
                "1/2, 255 = top); pixels failing the test red; equal pixels\n"
                "grey (A's luminance); outside the mask black. ID images:\n"
                "orange only in A, blue only in B, red another triangle");
  cli::addFlag(*app, "-h,--help", o.help, "show this help");
  return app;
}

}  // namespace

DiffOptions parseDiffArguments(std::span<const std::string> args) {
  DiffWords w;
  DiffOptions o;
  // The App stays alive to the end: w.maskIdsOption points into it.
  const auto app = diffApp(w, o);
  cli::parse(*app, args);
  auto& [files, test, thresholds, mask, json, diffImage, maskIds, maskIdsOption] = w;

  for (const auto& [option, value] : {std::pair{"--test", &test}, std::pair{"--threshold", &thresholds},
                                      std::pair{"--mask", &mask}, std::pair{"--json", &json},
                                      std::pair{"--diff-image", &diffImage}}) {
    if (*value && (*value)->empty()) throw DiffUsageError(std::string(option) + ": empty value");
  }
  if (test) {
    o.test = parseDiffTest(*test);
    o.testGiven = true;
  }
  if (thresholds) {
    o.thresholds.clear();
    o.thresholdTexts.clear();
    for (std::string_view part : splitCommas(*thresholds)) {
      o.thresholds.push_back(parseThreshold(part));
      o.thresholdTexts.emplace_back(part);
    }
  }
  if (mask) {
    if (*mask != "alpha") throw DiffUsageError(usageMessage("--mask: '" + *mask + "' is not a mask (use --mask alpha)"));
    o.maskAlpha = true;
  }
  if (maskIdsOption->count() > 0) {
    if (maskIds.first.empty() || maskIds.second.empty()) throw DiffUsageError("--mask-ids: empty file name");
    o.maskIds = std::pair{fs::path(maskIds.first), fs::path(maskIds.second)};
  }
  o.json = json;
  if (diffImage) o.diffImage = fs::path(*diffImage);
  if (o.help) return o;
  if (files.size() != 2) {
    throw DiffUsageError(usageMessage("want two images A B, got " + std::to_string(files.size())));
  }
  o.a = files[0];
  o.b = files[1];
  // An output written over an input would destroy what was compared, and
  // two outputs in one file would leave only one (symlinks and hard links
  // count as the same file: cli/output_file.h).
  std::vector<cli::PathRole> outputs, inputs{{"image A", o.a}, {"image B", o.b}};
  if (o.json && *o.json != "-") outputs.push_back({"--json", fs::path(*o.json)});
  if (o.diffImage) outputs.push_back({"--diff-image", *o.diffImage});
  if (o.maskIds) {
    inputs.push_back({"--mask-ids A_IDS", o.maskIds->first});
    inputs.push_back({"--mask-ids B_IDS", o.maskIds->second});
  }
  if (auto conflict = cli::findPathConflict(outputs, inputs)) throw DiffUsageError(*conflict);
  if (o.ids) o.test = o.testGiven ? o.test : parseDiffTest("exact");
  return o;
}

std::string diffHelp() {
  DiffWords words;
  DiffOptions unused;
  return diffApp(words, unused)->help();
}

int runDiff(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  try {
    const DiffOptions options = parseDiffArguments(args);
    if (options.help) {
      out << diffHelp();
      return kDiffPass;
    }
    return run(options, out, err);
  } catch (const std::exception& e) {  // DiffUsageError, FileError, CompareError, bad_alloc
    err << "tessera diff: " << e.what() << "\n";
    return kDiffError;
  }
}

}  // namespace tessera::compare
