// accuracy_command.h — `tessera accuracy`: error against run time. Sweeps
// shading path x specular model x sphere tessellation x precision over a
// scene of procedural spheres, renders each case with the rasterizer
// (median frame time over repeated frames) and compares it with the
// analytic ground truth (truth_renderer.h) over the pixels covered in both.
// Arguments (after "accuracy") -> exit status; rows are appended to a CSV as
// they are measured (a rerun skips the rows already present), a markdown
// table is written from the whole CSV at the end, the progress bar goes to
// `err`.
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

inline constexpr std::string_view kAccuracyHelp =
    "usage: tessera accuracy SCENE.json --csv OUT.csv [options]\n"
    "\n"
    "For every shading path x specular model x sphere tessellation x precision,\n"
    "renders SCENE.json with the rasterizer and compares it with `tessera truth`\n"
    "over the pixels covered in both: RMSE, max abs, PSNR (peak 1) over R,G,B,\n"
    "the share of pixels off by more than 1/255 and 8/255 in some channel, the\n"
    "pixels whose coverage differs, and the median frame time.\n"
    "\n"
    "  --csv OUT.csv          rows are appended as they are measured; rows already\n"
    "                         in the file (same case, size, threads, repeat) are skipped\n"
    "  --markdown OUT.md      the table of every row of the CSV, written at the end\n"
    "  --size WxH             image size (default: the scene's)\n"
    "  --threads N            render threads, 1..1024 (default: all hardware threads)\n"
    "  --repeat K             frames per case, 1..1000 (default 5); the median is reported\n"
    "  --paths LIST           comma list of flat_constant,flat,gouraud,phong (default all)\n"
    "  --models LIST          comma list of phong,blinn (default both); the scene's\n"
    "                         shininess is converted for the other model (x4 / /4)\n"
    "  --tessellations LIST   comma list of STACKSxSLICES (default 8x16,16x32,...,1024x2048)\n"
    "  --precisions LIST      comma list of float,double (default both)\n"
    "  --heat-map CASE=FILE   also write the per-pixel error of CASE\n"
    "                         (PATH,MODEL,STACKSxSLICES,PRECISION) to FILE: a text line\n"
    "                         'width height' and then width*height little-endian float32,\n"
    "                         row 0 at the top: max abs error over R,G,B where both cover,\n"
    "                         -1 where the coverage differs, -2 where neither covers\n"
    "  -h, --help             show this help\n"
    "\n"
    "Exit status: 0 success, 1 input or output error, 2 usage error.\n";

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

// `args` are the words after "accuracy". Returns 0, 1 (input or output
// error) or 2 (usage error); messages as "tessera: ..." on `err`.
int runAccuracyCommand(std::span<const std::string> args, std::ostream& out, std::ostream& err);

}  // namespace tessera::reference
