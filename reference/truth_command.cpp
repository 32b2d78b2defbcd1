// truth_command.cpp — `tessera truth`; see truth_command.h.
#include "reference/truth_command.h"

#include <charconv>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <utility>

#include "raster/framebuffer.h"
#include "raster/parallel.h"
#include "reference/truth_renderer.h"
#include "scenes/cli_args.h"
#include "scenes/default_scene.h"
#include "scenes/image_io.h"
#include "scenes/render.h"
#include "scenes/scene_file.h"

namespace tessera::reference {
namespace {

namespace fs = std::filesystem;

using scenes::UsageError;

struct TruthArgs {
  std::optional<fs::path> scene;
  std::optional<fs::path> output;
  std::optional<std::pair<int, int>> size;
  int threads = 0;
  bool help = false;
};


TruthArgs parseArgs(std::span<const std::string> args) {
  TruthArgs r;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string_view arg = args[i];
    std::optional<std::string_view> inlineValue;  // "--name=value"
    if (arg.starts_with("--")) {
      if (const std::size_t eq = arg.find('='); eq != std::string_view::npos) {
        inlineValue = arg.substr(eq + 1);
        arg = arg.substr(0, eq);
      }
    }
    auto value = [&]() -> std::string_view {
      if (inlineValue) return *inlineValue;
      if (i + 1 >= args.size()) throw UsageError(std::string(arg) + " needs a value");
      return args[++i];
    };
    if (arg == "-h" || arg == "--help") {
      r.help = true;
    } else if (arg == "-o" || arg == "--output") {
      r.output = fs::path(value());
      if (r.output->empty()) throw UsageError("-o: empty file name");
    } else if (arg == "--size") {
      r.size = scenes::parseSizeOption(value());
    } else if (arg == "--threads") {
      r.threads = scenes::parseIntOption(arg, value(), 1, raster::kMaxThreads);
    } else if (arg.starts_with("-") && arg != "-") {
      throw UsageError("unknown option '" + std::string(arg) + "' (see tessera truth --help)");
    } else if (!r.scene) {
      r.scene = fs::path(arg);
    } else {
      throw UsageError("unexpected argument '" + std::string(arg) + "': only one scene file is rendered");
    }
  }
  if (r.help) return r;
  if (!r.output) throw UsageError("missing -o OUT (the image file to write)");
  try {
    scenes::imageFormatFor(*r.output);  // check the extension before the render
  } catch (const scenes::ImageError& e) {
    throw UsageError(e.what());
  }
  return r;
}

int render(const TruthArgs& args, std::ostream& err) {
  scenes::Scene scene = args.scene ? scenes::loadSceneFile(*args.scene) : scenes::defaultScene();
  if (args.size) scenes::setImageSize(scene, args.size->first, args.size->second);
  const auto start = std::chrono::steady_clock::now();
  const TruthRenderer truth(scene);
  raster::Framebuffer fb(scene.image.width, scene.image.height);
  truth.render(fb, args.threads);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  scenes::writeImage(fb, *args.output);
  std::size_t covered = 0;
  for (const glm::vec4& c : fb.colors()) covered += c.a > 0.5f ? 1 : 0;
  char line[256];
  std::snprintf(line, sizeof line, "tessera: %s: ground truth %dx%d, %zu object(s), %zu pixel(s) covered, %.1f ms\n",
                args.output->string().c_str(), fb.width(), fb.height(), scene.objects.size(), covered, ms);
  err << line;
  return 0;
}

}  // namespace

int runTruthCommand(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  try {
    const TruthArgs parsed = parseArgs(args);
    if (parsed.help) {
      out << kTruthHelp;
      return 0;
    }
    return render(parsed, err);
  } catch (const UsageError& e) {
    err << "tessera: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {  // scenes::InputError ("file: field: message"), ImageError, ...
    err << "tessera: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tessera::reference
