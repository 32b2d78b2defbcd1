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

// `tessera truth --help`, generated from the declared options (cli/help.h).
std::string truthHelp();

// `args` are the words after "truth". Prints "tessera: ..." lines on `err`,
// the help on `out`. Returns 0, 1 (input or output error) or 2 (usage error).
int runTruthCommand(std::span<const std::string> args, std::ostream& out, std::ostream& err);

}  // namespace tessera::reference
