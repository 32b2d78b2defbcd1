// diff_output.h — what the runs of `tessera diff` share (diff_command.cpp
// for colour and depth, diff_ids.cpp for primitive IDs): number and
// position formatting for the summary, JSON values, and writing the JSON
// and the heat map. Internal to compare/.
// Does not: compare images or parse options.
#pragma once

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "compare/diff_command.h"
#include "compare/heat_map.h"
#include "compare/image_files.h"

namespace tessera::compare {

using Json = nlohmann::ordered_json;

// --- Summary formatting -----------------------------------------------------

std::string num(double v, int precision = 6);           // "%.*g"; "inf", "-inf"
std::string percent(double share);                      // "12.5%"
std::string position(int x, int y);                     // "(x, y)"
std::string pad(std::string s, std::size_t width);      // right-aligned
std::string padRight(std::string s, std::size_t width);  // left-aligned
std::string joined(const std::vector<std::string>& parts, const char* separator = ",");

// --- JSON ---------------------------------------------------------------------

// JSON has no infinity or NaN: those become null.
Json jsonNumber(double v);
Json jsonPosition(int x, int y);  // null when x < 0

// Writes the JSON file and the heat map as `tessera render` writes its
// outputs (cli/output_file.h): both are staged, and renamed into place only
// once both are written, so a failure leaves every existing file as it was.
// JSON for "-" goes to `out`, after the files. Returns kDiffPass or kDiffFail.
int finish(bool passed, const DiffOptions& o, const Json& json, const std::function<Rgb8Image()>& heatMap,
           std::ostream& out);

// The primitive-ID compare (diff_ids.cpp): `a` and `b` are o.a's and o.b's
// IDs; with o.depth, ties are split off by depth (depth_ties.h).
int runIdDiff(const DiffOptions& o, const IdImage& a, const IdImage& b, std::ostream& summary, std::ostream& out);

}  // namespace tessera::compare
