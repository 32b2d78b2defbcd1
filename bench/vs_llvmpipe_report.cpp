// vs_llvmpipe_report.cpp — tessera-vs-llvmpipe's output formats (see the header).
#include "bench/vs_llvmpipe_report.h"

#include <cstdarg>
#include <cstdio>
#include <string>
#include <vector>

namespace tessera::bench {
namespace {

std::string format(const char* fmt, ...) __attribute__((format(printf, 1, 2)));
std::string format(const char* fmt, ...) {
  char text[256];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(text, sizeof text, fmt, args);
  va_end(args);
  return text;
}

// One column of the table: a Markdown cell (none when its header is empty)
// and the CSV fields it stands for (none, one, or several). The header lines
// and the rows are both built from this one list, so they cannot disagree.
struct Column {
  std::string markdownHeader, markdownCell;
  std::vector<std::string> csvNames, csvValues;
};

// A tier's names in the two formats: the exact tier keeps the tool's names
// from before --math, the fast tier's carry "fast".
struct TierNames {
  const char* markdown;      // "Tessera", "Tessera fast"
  const char* ratio;         // "llvmpipe / Tessera"
  const char* oneThread;     // "Tessera 1-thread ms"
  const char* scaling;       // "scaling 1 -> N"
  const char* csvPrefix;     // "tessera", "fast"
  const char* csvRatio;      // "ratio", "ratio_fast"
  const char* csvScaling;    // "scaling", "fast_scaling"
};
constexpr TierNames kExactNames{"Tessera", "llvmpipe / Tessera", "Tessera 1-thread ms", "scaling 1 -> N",
                                "tessera", "ratio", "scaling"};
constexpr TierNames kFastNames{"Tessera fast", "llvmpipe / fast", "fast 1-thread ms", "fast scaling 1 -> N",
                               "fast", "ratio_fast", "fast_scaling"};

struct Tier {
  const TierNames* names;
  TierTimes times;  // zeros for a header
};

std::vector<Tier> tiersOf(const Report& r) {
  std::vector<Tier> tiers;
  if (r.math != MathChoice::Fast) tiers.push_back({&kExactNames, r.exact.value_or(TierTimes{})});
  if (r.math != MathChoice::Exact) tiers.push_back({&kFastNames, r.fast.value_or(TierTimes{})});
  return tiers;
}

double ratioOf(const Report& r, const Tier& t) { return r.llvmpipe.median / t.times.frames.median; }
double scalingOf(const Tier& t) { return t.times.oneThread ? t.times.oneThread->median / t.times.frames.median : 0.0; }

std::vector<Column> columns(const Report& r) {
  const std::vector<Tier> tiers = tiersOf(r);
  const compare::ErrorStats& e = r.check.color.overall;
  std::vector<Column> c;
  c.push_back({"scene", r.name, {"scene"}, {r.name}});
  c.push_back({"size", format("%dx%d", r.width, r.height), {"width", "height", "threads"},
               {format("%d", r.width), format("%d", r.height), format("%d", r.threads)}});
  c.push_back({"triangles", format("%llu", r.triangles), {"triangles"}, {format("%llu", r.triangles)}});
  for (const Tier& t : tiers) {
    const std::string p = t.names->csvPrefix;
    c.push_back({std::string(t.names->markdown) + " ms (median / min)",
                 format("%.1f / %.1f", t.times.frames.median, t.times.frames.min),
                 {p + "_ms_median", p + "_ms_min"},
                 {format("%.3f", t.times.frames.median), format("%.3f", t.times.frames.min)}});
  }
  c.push_back({"llvmpipe ms (median / min)", format("%.1f / %.1f", r.llvmpipe.median, r.llvmpipe.min),
               {"llvmpipe_ms_median", "llvmpipe_ms_min"},
               {format("%.3f", r.llvmpipe.median), format("%.3f", r.llvmpipe.min)}});
  for (const Tier& t : tiers) {
    c.push_back({t.names->ratio, format("%.1fx", ratioOf(r, t)), {t.names->csvRatio}, {format("%.3f", ratioOf(r, t))}});
  }
  // The 1-thread figures: "-" in Markdown and 0 in CSV when skipped.
  for (const Tier& t : tiers) {
    const double ms = t.times.oneThread ? t.times.oneThread->median : 0.0;
    c.push_back({t.names->oneThread, t.times.oneThread ? format("%.1f", ms) : "-",
                 {std::string(t.names->csvPrefix) + "_1thread_ms_median"}, {format("%.3f", ms)}});
  }
  for (const Tier& t : tiers) {
    c.push_back({t.names->scaling, t.times.oneThread ? format("%.2fx", scalingOf(t)) : "-", {t.names->csvScaling},
                 {format("%.3f", scalingOf(t))}});
  }
  c.push_back({"Tessera peak MiB (at start)", format("%.0f (%.0f)", r.peakMiB, r.startMiB),
               {"tessera_peak_mib", "start_mib"}, {format("%.1f", r.peakMiB), format("%.1f", r.startMiB)}});
  if (r.math == MathChoice::Both) {
    const EightBitDifference d = r.fastVsExact.value_or(EightBitDifference{});
    c.push_back({"fast vs exact, 8-bit px differing (max levels)", format("%zu (%d)", d.differing, d.maxLevels),
                 {"fast_vs_exact_differing_px", "fast_vs_exact_max_levels"},
                 {format("%zu", d.differing), format("%d", d.maxLevels)}});
  }
  c.push_back({"PSNR dB (covered in both)", format("%.1f", e.psnr), {"psnr_db"}, {format("%.2f", e.psnr)}});
  c.push_back({"RMSE", format("%.2g", e.rmse), {"rmse"}, {format("%.6g", e.rmse)}});
  c.push_back({"max abs", format("%.3g", e.maxAbs), {"max_abs"}, {format("%.6g", e.maxAbs)}});
  c.push_back({"only Tessera / only llvmpipe px", format("%zu / %zu", r.check.ids.onlyA.count, r.check.ids.onlyB.count),
               {"only_tessera", "only_llvmpipe"},
               {format("%zu", r.check.ids.onlyA.count), format("%zu", r.check.ids.onlyB.count)}});
  c.push_back({"", "", {"different_triangle"}, {format("%zu", r.check.ids.different.count)}});
  return c;
}

Report headerOnly(MathChoice math) {
  Report r;
  r.math = math;
  return r;
}

void printMarkdown(const std::vector<Column>& columns, std::string Column::*cell) {
  std::string line = "|";
  for (const Column& c : columns) {
    if (!c.markdownHeader.empty()) line += " " + c.*cell + " |";
  }
  std::puts(line.c_str());
}

void printCsv(const std::vector<Column>& columns, std::vector<std::string> Column::*fields) {
  std::string line;
  for (const Column& c : columns) {
    for (const std::string& f : c.*fields) line += (line.empty() ? "" : ",") + f;
  }
  std::puts(line.c_str());
}

}  // namespace

void printMarkdownHeader(MathChoice math) {
  const std::vector<Column> c = columns(headerOnly(math));
  printMarkdown(c, &Column::markdownHeader);
  std::string rule = "|";
  for (const Column& column : c) {
    if (!column.markdownHeader.empty()) rule += "---|";
  }
  std::puts(rule.c_str());
}

void printCsvHeader(MathChoice math) { printCsv(columns(headerOnly(math)), &Column::csvNames); }
void printMarkdownRow(const Report& report) { printMarkdown(columns(report), &Column::markdownCell); }
void printCsvRow(const Report& report) { printCsv(columns(report), &Column::csvValues); }

void printSummary(const Report& r) {
  const compare::ErrorStats& e = r.check.color.overall;
  const glsl::CrossCheck& check = r.check;
  std::printf("%s: %dx%d, %llu triangles, %d thread(s), %d frames after %d warm-up\n", r.name.c_str(), r.width,
              r.height, r.triangles, r.threads, r.frames, r.warmup);
  // "Tessera" is the exact tier (the lines the tool printed before --math),
  // "fast tier" the fast one.
  const std::vector<Tier> tiers = tiersOf(r);
  auto label = [](const Tier& t) { return t.names == &kExactNames ? "Tessera" : "fast tier"; };
  for (const Tier& t : tiers) {
    std::printf("  %-9s median %8.2f ms  min %8.2f ms\n", label(t), t.times.frames.median, t.times.frames.min);
  }
  std::printf("  llvmpipe  median %8.2f ms  min %8.2f ms  (%s, %s)\n", r.llvmpipe.median, r.llvmpipe.min,
              r.llvmpipeRenderer.c_str(), r.llvmpipeVersion.c_str());
  for (const Tier& t : tiers) std::printf("  ratio llvmpipe / %s (medians) %.2fx\n", label(t), ratioOf(r, t));
  for (const Tier& t : tiers) {
    if (t.times.oneThread) {
      std::printf("  %s 1 thread median %8.2f ms  scaling 1 -> %d threads %.2fx\n", label(t), t.times.oneThread->median,
                  r.threads, scalingOf(t));
    }
  }
  if (r.fastVsExact) {
    std::printf("  fast vs exact, 8-bit colour: %zu of %zu pixels differ, by at most %d level(s)\n",
                r.fastVsExact->differing, r.fastVsExact->pixels, r.fastVsExact->maxLevels);
  }
  std::printf("  Tessera peak resident size %.0f MiB (VmHWM, before llvmpipe starts; %.0f MiB at start)\n", r.peakMiB,
              r.startMiB);
  std::printf("  image difference%s over %zu pixels covered in both: RMSE %.3g, max abs %.3g, PSNR %.2f dB\n",
              r.math == MathChoice::Exact ? "" : " (exact tier)", check.color.comparedPixels, e.rmse, e.maxAbs,
              e.psnr);
  std::printf("  coverage: only Tessera %zu, only llvmpipe %zu (farthest %.4f px from an edge; %zu beyond 1/256 px), "
              "different triangle %zu\n",
              check.ids.onlyA.count, check.ids.onlyB.count, check.maxCoverageEdgeDistance, check.coverageFar,
              check.ids.different.count);
}

}  // namespace tessera::bench
