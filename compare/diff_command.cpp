// diff_command.cpp — `tessera diff` run: reads the two images, compares
// them, prints the summary, writes the JSON and heat map, and maps the test's
// outcome to the exit status. Its command line is in diff_arguments.cpp.
#include "compare/diff_command.h"

#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <ostream>

#include <nlohmann/json.hpp>

#include "cli/output_file.h"
#include "compare/heat_map.h"
#include "compare/image_compare.h"
#include "compare/image_files.h"

namespace tessera::compare {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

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
