// truth_command.h — the `tessera truth` command: loads a scene (or the
// built-in default), renders its analytic ground truth (truth_renderer.h)
// and writes it as an image through scenes/image_io.
// Arguments (after "truth") as strings -> exit status; messages go to the
// given streams, so tests can run it in-process.
// Does not: rasterize, or parse scene files itself.
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <utility>

namespace tessera::reference {

inline constexpr std::string_view kTruthHelp =
    "usage: tessera truth [SCENE.json] -o OUT [--size WxH] [--threads N]\n"
    "\n"
    "Renders the analytic ground truth of SCENE.json (without one: the built-in\n"
    "default scene): per pixel centre a ray through the scene's camera, the exact\n"
    "nearest sphere, cube, plane or torus, and the lecture's lighting equation in\n"
    "double precision. Scenes with mesh files are rejected.\n"
    "\n"
    "  -o, --output OUT   .exr or .tif/.tiff (32-bit float RGBA, linear) or .png\n"
    "                     (8-bit, linear); colour clamped to [0, 1]; alpha 1 where\n"
    "                     the exact surface covers the pixel centre, 0 elsewhere\n"
    "                     (with the background colour)\n"
    "  --size WxH         image size in pixels, 1..16384 each; overrides the scene's\n"
    "                     (the vertical field of view is kept, as for render)\n"
    "  --threads N        worker threads, 1..1024 (default: all hardware threads)\n"
    "  -h, --help         show this help\n"
    "\n"
    "Exit status: 0 success, 1 input or output error, 2 usage error.\n";

// What `tessera truth` was asked for; unset optionals were not given.
struct TruthOptions {
  std::optional<std::filesystem::path> scene;   // unset: the built-in default scene
  std::optional<std::filesystem::path> output;  // -o; required unless help
  std::optional<std::pair<int, int>> size;
  int threads = 0;  // 0: all hardware threads
  bool help = false;
};

// Parses the words after "truth"; throws cli::UsageError naming the option
// (a bad or repeated option, a missing -o, an unsupported extension).
TruthOptions parseTruthArguments(std::span<const std::string> args);

// `args` are the words after "truth". Prints "tessera: ..." lines on `err`,
// the help on `out`. Returns 0, 1 (input or output error) or 2 (usage error).
int runTruthCommand(std::span<const std::string> args, std::ostream& out, std::ostream& err);

}  // namespace tessera::reference
