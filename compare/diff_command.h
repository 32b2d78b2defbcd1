// diff_command.h — the `tessera diff A B` command: parses its arguments into
// DiffOptions, reads the two images, compares them (compare/image_compare.h),
// prints a summary, optionally writes JSON and a heat map (both staged,
// cli/output_file.h, and renamed into place only once both are written), and
// returns the exit status against the chosen test.
// Exit status: 0 the test passes, 1 it fails, 2 an error (bad usage, an
// unreadable or unwritable file, images of different sizes or layouts).
// Does not: render anything; it takes its arguments and streams as
// parameters, so tests run it in-process.
#pragma once

#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "cli/usage_error.h"
#include "compare/depth_ties.h"

namespace tessera::compare {

inline constexpr int kDiffPass = 0;
inline constexpr int kDiffFail = 1;
inline constexpr int kDiffError = 2;

// A bad command line (exit status 2): the one usage error of every command.
using DiffUsageError = cli::UsageError;

// The pass/fail test, from --test SPEC.
struct DiffTest {
  enum class Kind { Psnr, Threshold, Deviation, Fuzzy, Exact, Float, Relative, Ulp };
  Kind kind = Kind::Threshold;
  std::string spec = "threshold:1";  // as written
  double minPsnr = 0;                // psnr:DB, overall PSNR >= DB
  std::vector<int> threshold{1};     // threshold:T[,T...] and deviation:T,N, in 8-bit levels
  int maxDeviation = 0;              // deviation:T,N
  double maxFuzzyError = 0;          // fuzzy:E, dEQP fuzzy error <= E
  std::vector<double> floatThreshold;      // float:T[,T...] (|a - b|) and relative:R[,R...]
  std::vector<std::uint32_t> ulpThreshold;  // ulp:N[,N...]

  // float:, relative: and ulp: compare the float values (float_compare.h).
  bool isFloat() const { return kind == Kind::Float || kind == Kind::Relative || kind == Kind::Ulp; }
};

// Parses "psnr:60", "threshold:2", "threshold:2,2,2,0", "deviation:2,1",
// "fuzzy:0.05", "exact", "float:1e-6", "float:1/1024,0,0,0", "relative:1e-6"
// or "ulp:4" (at most 4 values each); throws DiffUsageError.
DiffTest parseDiffTest(std::string_view spec);

// --tie-depth: "32ulp" (ULPs of the stored depth) or a depth difference
// ("1e-6", "1/1048576"); throws DiffUsageError.
DepthTolerance parseTieDepth(std::string_view text);

struct DiffOptions {
  std::filesystem::path a, b;
  DiffTest test;
  bool testGiven = false;
  // --threshold: values normalized to [0, 1], with their text ("1/255").
  std::vector<double> thresholds{0.0, 1.0 / 255.0, 8.0 / 255.0};
  std::vector<std::string> thresholdTexts{"0", "1/255", "8/255"};
  bool maskAlpha = false;
  std::optional<std::pair<std::filesystem::path, std::filesystem::path>> maskIds;
  std::optional<std::pair<std::filesystem::path, std::filesystem::path>> maskSameIds;  // --mask-same-ids
  bool ids = false;
  // --depth A_DEPTH B_DEPTH (with --ids): different triangles whose depths
  // lie within tieDepth of each other are ties, passing unless tiesFail.
  std::optional<std::pair<std::filesystem::path, std::filesystem::path>> depth;
  DepthTolerance tieDepth;  // --tie-depth, default kDefaultTieUlps ULPs
  bool tiesFail = false;    // --ties fail
  std::optional<std::string> json;  // "-" = stdout
  std::optional<std::filesystem::path> diffImage;
  bool help = false;
};

// Parses the arguments after `diff`; throws DiffUsageError naming the option
// (a bad or repeated option, not two images, an output naming an input).
DiffOptions parseDiffArguments(std::span<const std::string> args);

// `tessera diff --help`, generated from the declared options (cli/help.h).
std::string diffHelp();

// Runs `tessera diff ARGS...`: the summary goes to `out` (to `err` when the
// JSON goes to stdout with --json -), errors to `err` as one line
// "tessera diff: message". Returns kDiffPass, kDiffFail or kDiffError.
int runDiff(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace tessera::compare
