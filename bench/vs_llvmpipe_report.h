// vs_llvmpipe_report.h — the output of tessera-vs-llvmpipe
// (bench/tessera_vs_llvmpipe.cpp): what one run measured, and its summary,
// Markdown row and CSV row with their header lines, for each --math choice.
// Does not: measure anything (the tool's run() does) or parse options.
//
// A column means the same in every --math choice: the "Tessera" columns
// (tessera_* in CSV) are the exact tier's, the "fast" ones (fast_*) the fast
// tier's, and each choice prints the columns of the tiers it ran. So
// --math exact prints the columns the tool printed before it had the
// option, and a script reading them by name reads the same thing with both.
#pragma once

#include <cstddef>
#include <optional>
#include <string>

#include "glsl/cross_check.h"

namespace tessera::bench {

// Which Tessera tiers a run times (--math).
enum class MathChoice { Exact, Fast, Both };

struct Timing {
  double median = 0, min = 0;
};

// One tier's frames: at N threads, and at 1 thread unless skipped.
struct TierTimes {
  Timing frames;
  std::optional<Timing> oneThread;
};

// Fast against exact over the 8-bit colour plane: pixels whose value differs
// in any channel, and the largest difference of a channel in levels.
struct EightBitDifference {
  std::size_t pixels = 0, differing = 0;
  int maxLevels = 0;
};

struct Report {
  MathChoice math = MathChoice::Exact;
  std::string name;  // the row's label
  int width = 0, height = 0, threads = 0, frames = 0, warmup = 0;
  unsigned long long triangles = 0;
  std::optional<TierTimes> exact, fast;  // the tiers `math` ran
  Timing llvmpipe;
  std::string llvmpipeRenderer, llvmpipeVersion;  // GL_RENDERER, GL_VERSION
  double peakMiB = 0, startMiB = 0;
  glsl::CrossCheck check;                      // the exact tier against llvmpipe
  std::optional<EightBitDifference> fastVsExact;  // with MathChoice::Both
};

// The header lines (a Markdown header and its rule, or the CSV header) of
// the columns `math` prints.
void printMarkdownHeader(MathChoice math);
void printCsvHeader(MathChoice math);

void printMarkdownRow(const Report& report);
void printCsvRow(const Report& report);
void printSummary(const Report& report);

}  // namespace tessera::bench
