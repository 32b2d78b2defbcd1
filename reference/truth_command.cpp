// truth_command.cpp — `tessera truth`; see truth_command.h.
#include "reference/truth_command.h"

#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <utility>

#include "cli/command_line.h"
#include "raster/framebuffer.h"
#include "raster/parallel.h"
#include "reference/truth_renderer.h"
#include "scenes/cli_args.h"
#include "scenes/default_scene.h"
#include "scenes/image_io.h"
#include "scenes/render.h"
#include "scenes/scene_file.h"

namespace tessera::reference {

namespace fs = std::filesystem;
using scenes::UsageError;

TruthOptions parseTruthArguments(std::span<const std::string> args) {
  const std::unique_ptr<CLI::App> app = cli::makeApp("truth");
  std::optional<std::string> scene, output, size, threads;
  TruthOptions r;
  cli::addValue(*app, "scene", scene);
  cli::addValue(*app, "-o,--output", output);
  cli::addValue(*app, "--size", size);
  cli::addValue(*app, "--threads", threads);
  cli::addFlag(*app, "-h,--help", r.help);
  cli::parse(*app, args);

  if (scene) r.scene = fs::path(*scene);
  if (output) {
    r.output = fs::path(*output);
    if (r.output->empty()) throw UsageError("-o: empty file name");
  }
  if (size) r.size = scenes::parseSizeOption(*size);
  if (threads) r.threads = scenes::parseIntOption("--threads", *threads, 1, raster::kMaxThreads);
  if (r.help) return r;
  if (!r.output) throw UsageError("missing -o OUT (the image file to write)");
  try {
    scenes::imageFormatFor(*r.output);  // check the extension before the render
  } catch (const scenes::ImageError& e) {
    throw UsageError(e.what());
  }
  return r;
}

namespace {

int render(const TruthOptions& args, std::ostream& err) {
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
    const TruthOptions parsed = parseTruthArguments(args);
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
