// diff_command.cpp — `tessera diff` run: reads the two images, compares
// them, prints the summary, writes the JSON and heat map, and maps the test's
// outcome to the exit status. Its command line is in diff_arguments.cpp.
#include "compare/diff_command.h"

#include <cmath>
#include <ostream>

#include "compare/diff_output.h"
#include "compare/float_compare.h"
#include "compare/heat_map.h"
#include "compare/image_compare.h"
#include "compare/image_files.h"

namespace tessera::compare {
namespace {

// --- Formatting -------------------------------------------------------------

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

std::string valuesText(const std::vector<double>& t) {
  std::vector<std::string> parts;
  for (double v : t) parts.push_back(num(v, 9));
  return joined(parts);
}

std::string valuesText(const std::vector<std::uint32_t>& t) {
  std::vector<std::string> parts;
  for (std::uint32_t v : t) parts.push_back(std::to_string(v));
  return joined(parts);
}

// float:T, relative:R and ulp:N (float_compare.h): the failing pixels as
// the other per-pixel tests, and the largest error, per channel and where.
TestOutcome floatOutcome(const DiffTest& test, const Image& a, const Image& b, const Mask& mask,
                         const NonFinite& nonFinite, std::size_t compared) {
  FloatFailures f;
  std::string errorName, key;
  Json threshold = Json::array();
  TestOutcome o;
  if (test.kind == DiffTest::Kind::Ulp) {
    f = floatUlpThresholdCompare(a, b, test.ulpThreshold, mask);
    for (std::uint32_t t : test.ulpThreshold) threshold.push_back(t);
    o.definition = "dEQP floatUlpThresholdCompare: every channel within " + valuesText(test.ulpThreshold) +
                   " ULP(s) of the float value, denormals as 0";
    errorName = "max ULP distance ";
    key = "max_ulp";
  } else {
    const bool relative = test.kind == DiffTest::Kind::Relative;
    f = relative ? relativeThresholdCompare(a, b, test.floatThreshold, mask)
                 : floatThresholdCompare(a, b, test.floatThreshold, mask);
    for (double t : test.floatThreshold) threshold.push_back(t);
    o.definition = relative ? "every channel's |A - B| <= " + valuesText(test.floatThreshold) +
                                  " * max(|A|, |B|), on the float values"
                            : "dEQP floatThresholdCompare: every channel's |A - B| <= " +
                                  valuesText(test.floatThreshold) + ", on the float values";
    errorName = relative ? "max relative difference " : "max |A - B| ";
    key = relative ? "max_relative_error" : "max_abs_error";
  }
  const auto error = [&](double e) { return test.kind == DiffTest::Kind::Ulp ? Json(std::uint64_t(e)) : Json(e); };
  TestOutcome px = pixelOutcome(std::move(f.failures), nonFinite, a, compared);
  o.passed = px.passed;
  o.failMask = std::move(px.failMask);
  o.result = px.result + "; " + errorName + num(f.worstError, 9);
  if (f.worstX >= 0) {
    o.result += " at " + position(f.worstX, f.worstY) + ", channel " + a.channelNames[std::size_t(f.worstChannel)];
  }
  o.json = px.json;
  o.json["threshold"] = threshold;
  o.json[key] = error(f.worstError);
  Json perChannel = Json::object();
  for (std::size_t c = 0; c < f.maxError.size(); ++c) perChannel[a.channelNames[c]] = error(f.maxError[c]);
  o.json[key + "_per_channel"] = perChannel;
  o.json["worst"] = f.worstX < 0 ? Json(nullptr)
                                 : Json{{"x", f.worstX},
                                        {"y", f.worstY},
                                        {"channel", a.channelNames[std::size_t(f.worstChannel)]},
                                        {"a", jsonValues(pixelValues(a, f.worstX, f.worstY))},
                                        {"b", jsonValues(pixelValues(b, f.worstX, f.worstY))}};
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
    case DiffTest::Kind::Float:
    case DiffTest::Kind::Relative:
    case DiffTest::Kind::Ulp:
      o = floatOutcome(test, a, b, mask, nonFinite, stats.comparedPixels);
      break;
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

// The tests on 8-bit levels, and the stored types they blur.
bool eightBitTest(const DiffTest& t) {
  return t.kind == DiffTest::Kind::Threshold || t.kind == DiffTest::Kind::Deviation || t.kind == DiffTest::Kind::Fuzzy;
}
bool isFloatType(const std::string& storedType) {
  return storedType == "float" || storedType == "half" || storedType == "double";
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
  if (o.maskSameIds) {
    parts.push_back("the same triangle in both " + o.maskSameIds->first.string() + " and " +
                    o.maskSameIds->second.string());
  }
  return parts.empty() ? "none" : joined(parts, ", and ");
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
  for (const auto& [files, same] : {std::pair{&o.maskIds, false}, std::pair{&o.maskSameIds, true}}) {
    if (!*files) continue;
    const auto& [fileA, fileB] = **files;
    const IdImage idsA = readIdFile(fileA), idsB = readIdFile(fileB);
    checkSameSize(a.width, a.height, idsA.width, idsA.height, nameA, fileA.string());
    checkSameSize(a.width, a.height, idsB.width, idsB.height, nameA, fileB.string());
    mask = intersectMasks(mask, same ? maskFromSameIds(idsA, idsB) : maskFromIds(idsA, idsB));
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
  if (eightBitTest(o.test) && (isFloatType(fileA.storedType) || isFloatType(fileB.storedType))) {
    summary << "note: " << o.test.spec << " compares 8-bit levels, round(clamp(v, 0, 1) * 255); float images "
            << "(depth) want float:T, relative:R or ulp:N (docs/diff.md)\n";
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
              {"same_ids", o.maskSameIds ? Json::array({o.maskSameIds->first.string(), o.maskSameIds->second.string()})
                                         : Json(nullptr)},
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
  return finish(test.passed, o, json,
                [&] {
                  return o.test.isFloat() ? ulpHeatMap(a, b, mask, test.failMask)
                                          : colorHeatMap(a, b, mask, test.failMask);
                },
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
    if (o.maskAlpha || o.maskIds || o.maskSameIds) {
      throw DiffUsageError("--mask, --mask-ids and --mask-same-ids do not apply to primitive-ID images");
    }
    return runIdDiff(o, fileA.ids, fileB.ids, summary, out);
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
