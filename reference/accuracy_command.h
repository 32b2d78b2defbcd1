// accuracy_command.h — `tessera accuracy`: error against run time. Sweeps
// shading path x specular model x sphere tessellation x precision over a
// scene of procedural spheres, renders each case with the rasterizer
// (median frame time over repeated frames) and compares it with the
// analytic ground truth (truth_renderer.h) over the pixels covered in both.
// Arguments (after "accuracy") -> exit status; rows are added to a CSV as
// they are measured (a rerun skips the rows already present), a markdown
// table is written from the whole CSV at the end, the progress bar goes to
// `err`. Every file is staged (cli/output_file.h): the CSV is replaced whole
// after each row, the table and the heat map at the end.
// Does not: plot (tools/plot_accuracy.py does), or re-tessellate shapes other
// than spheres (cubes, planes, tori are drawn as the scene gives them).
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace tessera::reference {

struct Tessellation {
  int stacks = 0, slices = 0;
};

// What `tessera accuracy` was asked for: the sweep's axes (defaults: all of
// each) and the files. Unset optionals were not given.
struct AccuracyOptions {
  std::optional<std::filesystem::path> scene;  // required unless help
  std::optional<std::filesystem::path> csv;    // required unless help
  std::optional<std::filesystem::path> markdown;
  std::optional<std::pair<int, int>> size;
  int threads = 0;  // 0: all hardware threads
  int repeat = 5;
  std::vector<std::string> paths{"flat_constant", "flat", "gouraud", "phong"};
  std::vector<std::string> models{"phong", "blinn"};
  std::vector<Tessellation> tessellations{{8, 16},    {16, 32},    {32, 64},    {64, 128},
                                          {128, 256}, {256, 512}, {512, 1024}, {1024, 2048}};
  std::vector<std::string> precisions{"float", "double"};
  std::optional<std::string> heatCase;  // --heat-map CASE=FILE
  std::optional<std::filesystem::path> heatFile;
  bool help = false;
};

// Parses the words after "accuracy"; throws cli::UsageError naming the option.
AccuracyOptions parseAccuracyArguments(std::span<const std::string> args);

// `tessera accuracy --help`, generated from the declared options (cli/help.h).
std::string accuracyHelp();

// `args` are the words after "accuracy". Returns 0, 1 (input or output
// error) or 2 (usage error); messages as "tessera: ..." on `err`.
int runAccuracyCommand(std::span<const std::string> args, std::ostream& out, std::ostream& err);

}  // namespace tessera::reference
