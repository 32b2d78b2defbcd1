// diff_arguments.cpp — `tessera diff`'s command line: the --test
// specifications (parseDiffTest), the options and their checks
// (parseDiffArguments), and the help generated from them (diffHelp).
// Does not: read or compare images (diff_command.cpp runs the compare).
#include <charconv>
#include <cstdint>
#include <cmath>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cli/command_line.h"
#include "cli/output_file.h"
#include "compare/diff_command.h"

namespace tessera::compare {
namespace {

namespace fs = std::filesystem;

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

// A non-negative number or fraction: "0.004", "1/255", "1e-6".
double parseFraction(std::string_view what, std::string_view text) {
  const std::string name(what);
  double value = 0;
  if (const std::size_t slash = text.find('/'); slash != std::string_view::npos) {
    const double num = parseNumber(name, text.substr(0, slash));
    const double den = parseNumber(name, text.substr(slash + 1));
    if (den <= 0) throw DiffUsageError(name + ": '" + std::string(text) + "' divides by a non-positive number");
    value = num / den;
  } else {
    value = parseNumber(name, text);
  }
  if (value < 0) throw DiffUsageError(name + ": '" + std::string(text) + "' is negative");
  return value;
}

// A threshold: "0.004", "1/255".
double parseThreshold(std::string_view text) { return parseFraction("--threshold", text); }

// The whole of `text` as a decimal integer in [0, 2^32 - 1].
std::uint32_t parseUint32(std::string_view what, std::string_view text) {
  std::uint64_t value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec == std::errc::invalid_argument || end != text.data() + text.size()) {
    throw DiffUsageError(usageMessage(std::string(what) + ": '" + std::string(text) + "' is not an integer"));
  }
  if (ec == std::errc::result_out_of_range || value > 0xFFFFFFFFu) {
    throw DiffUsageError(std::string(what) + ": " + std::string(text) + " is out of range 0..4294967295");
  }
  return std::uint32_t(value);
}

// One to four comma-separated values of a --test spec, one per channel.
template <class Parse>
auto parseChannelValues(std::string_view test, std::string_view args, Parse parse) {
  std::vector<decltype(parse(std::string_view()))> values;
  for (std::string_view part : splitCommas(args)) values.push_back(parse(part));
  if (values.size() > 4) throw DiffUsageError(std::string(test) + ": at most 4 values (one per channel)");
  return values;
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
  } else if (name == "float") {
    requireArgs("float:T or float:T,T,T,T (|A - B| on the float values)");
    t.kind = DiffTest::Kind::Float;
    t.floatThreshold =
        parseChannelValues("--test float", args, [](std::string_view v) { return parseFraction("--test float", v); });
  } else if (name == "relative") {
    requireArgs("relative:R or relative:R,R,R,R (|A - B| <= R max(|A|, |B|))");
    t.kind = DiffTest::Kind::Relative;
    t.floatThreshold = parseChannelValues("--test relative", args,
                                          [](std::string_view v) { return parseFraction("--test relative", v); });
  } else if (name == "ulp") {
    requireArgs("ulp:N or ulp:N,N,N,N (ULPs of the float values)");
    t.kind = DiffTest::Kind::Ulp;
    t.ulpThreshold =
        parseChannelValues("--test ulp", args, [](std::string_view v) { return parseUint32("--test ulp", v); });
  } else {
    throw DiffUsageError(usageMessage("--test: unknown test '" + std::string(spec) +
                                      "' (threshold:T, deviation:T,N, fuzzy:E, psnr:DB, exact, float:T, "
                                      "relative:R or ulp:N)"));
  }
  return t;
}

DepthTolerance parseTieDepth(std::string_view text) {
  DepthTolerance tolerance;
  if (text.ends_with("ulp")) {
    tolerance.unit = DepthTolerance::Unit::Ulp;
    tolerance.ulps = parseUint32("--tie-depth", text.substr(0, text.size() - 3));
  } else {
    tolerance.unit = DepthTolerance::Unit::Absolute;
    tolerance.absolute = parseFraction("--tie-depth", text);
  }
  return tolerance;
}

namespace {

// The words of a `tessera diff` command line, before their checks.
struct DiffWords {
  std::vector<std::string> files;
  std::optional<std::string> test, thresholds, mask, json, diffImage, tieDepth, ties;
  std::pair<std::string, std::string> maskIds, maskSameIds, depth;
  const CLI::Option* maskIdsOption = nullptr;
  const CLI::Option* maskSameIdsOption = nullptr;
  const CLI::Option* depthOption = nullptr;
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
                "  float:T[,T...]      every channel's |A - B| <= T on the\n"
                "                      float values (no 8-bit levels; T a\n"
                "                      number or fraction); dEQP\n"
                "                      floatThresholdCompare\n"
                "  relative:R[,R...]   |A - B| <= R max(|A|, |B|) (0 = 0;\n"
                "                      a value against 0 needs R >= 1)\n"
                "  ulp:N[,N...]        every channel at most N floats\n"
                "                      apart (ULPs; denormals as 0, +0 =\n"
                "                      -0, NaN = NaN); dEQP floatUlp-\n"
                "                      ThresholdCompare; the test for\n"
                "                      depth images\n"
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
  w.maskSameIdsOption = app->add_option("--mask-same-ids", w.maskSameIds,
                                        "compare only pixels covered by the same triangle in both\n"
                                        "ID images: for depth, where A and B stored one triangle's\n"
                                        "depth (pixels with different triangles: --depth)")
                            ->type_name("A_IDS B_IDS");
  cli::addFlag(*app, "--ids", o.ids,
               "A and B are primitive-ID images (one uint32 channel;\n"
               "detected without --ids too): exact compare, mismatches\n"
               "split into covered only in A, only in B, and a different\n"
               "triangle");
  w.depthOption = app->add_option("--depth", w.depth,
                                  "with --ids: the depth images of A and B (one float\n"
                                  "channel, or the Z of --exr-layers); a pixel where the\n"
                                  "triangles differ but A's and B's stored depths lie\n"
                                  "within --tie-depth of each other is a tie, counted\n"
                                  "apart, and passes unless --ties fail")
                      ->type_name("A_DEPTH B_DEPTH");
  cli::addValue(*app, "--tie-depth", w.tieDepth, "TOL",
                "the tie tolerance: Nulp (ULPs of the float depth) or a\n"
                "depth difference (1e-6, 1/1048576); default " +
                    std::to_string(kDefaultTieUlps) + "ulp");
  cli::addValue(*app, "--ties", w.ties, "pass|fail", "whether depth ties pass (default) or fail the ID test");
  cli::addValue(*app, "--json", w.json, "PATH|-",
                "write the results as JSON to PATH, or to stdout with '-'\n"
                "(the summary then goes to stderr)");
  cli::addValue(*app, "--diff-image", w.diffImage, "PATH",
                "write a heat map (8-bit sRGB RGB, .png recommended): per\n"
                "pixel the largest channel difference d on the viridis\n"
                "ramp at log2(1 + 255 d) / 8 (1 level = 1/8, 15 levels =\n"
                "1/2, 255 = top); pixels failing the test red; equal pixels\n"
                "grey (A's luminance); outside the mask black. float:,\n"
                "relative: and ulp: ramp the ULP distance u instead, at\n"
                "log2(1 + u) / 16. ID images: orange only in A, blue only\n"
                "in B, red another triangle, yellow a depth tie");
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
  auto& [files, test, thresholds, mask, json, diffImage, tieDepth, ties, maskIds, maskSameIds, depth, maskIdsOption,
         maskSameIdsOption, depthOption] = w;

  for (const auto& [option, value] :
       {std::pair{"--test", &test}, std::pair{"--threshold", &thresholds}, std::pair{"--mask", &mask},
        std::pair{"--json", &json}, std::pair{"--diff-image", &diffImage}, std::pair{"--tie-depth", &tieDepth},
        std::pair{"--ties", &ties}}) {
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
  if (maskSameIdsOption->count() > 0) {
    if (maskSameIds.first.empty() || maskSameIds.second.empty()) {
      throw DiffUsageError("--mask-same-ids: empty file name");
    }
    o.maskSameIds = std::pair{fs::path(maskSameIds.first), fs::path(maskSameIds.second)};
  }
  if (depthOption->count() > 0) {
    if (depth.first.empty() || depth.second.empty()) throw DiffUsageError("--depth: empty file name");
    o.depth = std::pair{fs::path(depth.first), fs::path(depth.second)};
  }
  if (tieDepth) o.tieDepth = parseTieDepth(*tieDepth);
  if (ties) {
    if (*ties != "pass" && *ties != "fail") {
      throw DiffUsageError(usageMessage("--ties: '" + *ties + "' is neither pass nor fail"));
    }
    o.tiesFail = *ties == "fail";
  }
  for (const auto& [option, given] :
       {std::pair{"--tie-depth", tieDepth.has_value()}, std::pair{"--ties", ties.has_value()}}) {
    if (given && !o.depth) throw DiffUsageError(usageMessage(std::string(option) + " needs --depth A_DEPTH B_DEPTH"));
  }
  if (o.depth && !o.ids) {
    throw DiffUsageError(usageMessage("--depth breaks ties of primitive-ID images: it needs --ids"));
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
  if (o.maskSameIds) {
    inputs.push_back({"--mask-same-ids A_IDS", o.maskSameIds->first});
    inputs.push_back({"--mask-same-ids B_IDS", o.maskSameIds->second});
  }
  if (o.depth) {
    inputs.push_back({"--depth A_DEPTH", o.depth->first});
    inputs.push_back({"--depth B_DEPTH", o.depth->second});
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

}  // namespace tessera::compare
