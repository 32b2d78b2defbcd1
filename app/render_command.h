// render_command.h — the `tessera render` command: its options
// (RenderCommandOptions, parsed by parseRenderArguments), and the run that
// loads the scene (or the built-in default), renders it one or more times and
// writes the image, the primitive-ID buffer and the statistics.
// Every output is staged (cli/output_file.h) and all are renamed into place only
// once all are written.
// Arguments are the words after "render"; messages go to the given streams,
// so tests run the command in-process.
// Does not: parse scene files or shade anything itself.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <utility>

#include "raster/renderer.h"
#include "scenes/memory_budget.h"
#include "scenes/render.h"
#include "shading/lit_draw.h"

namespace tessera::app {

inline constexpr int kMaxRepeat = 100000;  // a typo guard: a day of frames at ~1 s each is not a benchmark

// What `tessera render` was asked for. Unset optionals were not given. A new
// option is a field here, one line in parseRenderArguments and its checks.
struct RenderCommandOptions {
  std::optional<std::filesystem::path> scene;   // unset: the built-in default scene
  std::optional<std::filesystem::path> output;  // -o; required unless help
  int threads = 0;                               // 0: all hardware threads
  int tileSize = raster::kDefaultTileSize;
  std::optional<std::string> isa;                // unset: TESSERA_ISA or the best target
  int subpixelBits = raster::kSubpixelBits;      // --subpixel-bits: the vertex grid (raster/setup.h)
  std::optional<std::pair<int, int>> size;       // --size WxH
  int repeat = 1;
  std::optional<std::string> stats;              // "-" = stdout
  std::optional<std::filesystem::path> primitiveIds;
  std::optional<std::filesystem::path> depth;      // --depth: window depth, .exr/.tif
  std::optional<std::filesystem::path> exrLayers;  // --exr-layers: R,G,B,A,Z,id in one .exr
  bool halfFloat = false;                          // --half: EXR colour as half float
  bool srgb = false;
  std::optional<int> pngCompression;
  shading::Precision precision = shading::Precision::Float;
  shading::MathTier math = shading::MathTier::Exact;  // --math exact|fast (shading/math_tier.h)
  scenes::DrawOrder drawOrder = scenes::DrawOrder::FrontToBack;   // --draw-order file|depth (scenes/render.h)
  std::uint64_t maxMemory = scenes::defaultMaxMemory();   // --max-memory (scenes/memory_budget.h)
  bool help = false;
};

// Parses the words after "render". Throws cli::UsageError (scenes::UsageError)
// naming the option: a bad or repeated option, a missing -o, an unsupported
// extension, an output naming the scene file or another output.
RenderCommandOptions parseRenderArguments(std::span<const std::string> args);

// Renders and writes what `options` asks for (help must be false). The
// summary line goes to `err`, the statistics to `out` with --stats -.
// Throws UsageError (an output naming a mesh, an --isa the CPU lacks),
// InputError, FileError; returns 0.
int runRender(const RenderCommandOptions& options, std::ostream& out, std::ostream& err);

// `tessera render ARGS...`: parses, prints the help or renders; every error
// as one line "tessera: message" on `err`. Returns 0, 1 (input or output
// error) or 2 (usage error).
int renderCommand(std::span<const std::string> args, std::ostream& out, std::ostream& err);

// `tessera render --help`, generated from the declared options (cli/help.h).
std::string renderHelp();

}  // namespace tessera::app
