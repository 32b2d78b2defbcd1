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
#include "image/image_io.h"
#include "scenes/render.h"
#include "scenes/scene_file.h"

namespace tessera::reference {

namespace fs = std::filesystem;
using scenes::UsageError;

namespace {

// The words of a `tessera truth` command line, before their checks.
struct TruthWords {
  std::optional<std::string> scene, output, size, threads;
};

// The truth command's options; its help is generated from them (cli/help.h).
std::unique_ptr<CLI::App> truthApp(TruthWords& w, TruthOptions& r) {
  auto app = cli::makeApp("truth",
                          "Renders the analytic ground truth of SCENE.json (without one: the built-in\n"
                          "default scene): per pixel centre a ray through the scene's camera, the exact\n"
                          "nearest sphere, cube, plane or torus, and the lecture's lighting equation in\n"
                          "double precision. Scenes with mesh files are rejected.",
                          "Exit status: 0 success, 1 input or output error, 2 usage error.");
  cli::addValue(*app, "scene", w.scene, "SCENE.json", "the scene file (without one: the built-in default scene)");
  cli::required(cli::addValue(*app, "-o,--output", w.output, "OUT",
                              ".exr or .tif/.tiff (32-bit float RGBA, linear) or .png\n"
                              "(8-bit, linear); colour clamped to [0, 1]; alpha 1 where\n"
                              "the exact surface covers the pixel centre, 0 elsewhere\n"
                              "(with the background colour)"));
  cli::addValue(*app, "--size", w.size, "WxH",
                "image size in pixels, 1..16384 each; overrides the scene's\n"
                "(the vertical field of view is kept, as for render)");
  cli::addValue(*app, "--threads", w.threads, "N", "worker threads, 1..1024 (default: all hardware threads)");
  cli::addFlag(*app, "-h,--help", r.help, "show this help");
  return app;
}

}  // namespace

TruthOptions parseTruthArguments(std::span<const std::string> args) {
  TruthWords w;
  TruthOptions r;
  cli::parse(*truthApp(w, r), args);
  const auto& [scene, output, size, threads] = w;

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
    image::imageFormatFor(*r.output);  // check the extension before the render
  } catch (const image::ImageError& e) {
    throw UsageError(e.what());
  }
  return r;
}

namespace {

int render(const TruthOptions& args, std::ostream& err) {
  scenes::Scene scene = args.scene ? scenes::loadSceneFile(*args.scene) : scenes::defaultScene();
  for (const std::string& warning : scene.warnings) err << "tessera truth: warning: " << warning << "\n";
  if (args.size) scenes::setImageSize(scene, args.size->first, args.size->second);
  const auto start = std::chrono::steady_clock::now();
  const TruthRenderer truth(scene);
  raster::Framebuffer fb(scene.image.width, scene.image.height);
  truth.render(fb, args.threads);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  image::writeImage(fb, *args.output);
  std::size_t covered = 0;
  for (const glm::vec4& c : fb.colors()) covered += c.a > 0.5f ? 1 : 0;
  char line[256];
  std::snprintf(line, sizeof line, "tessera: %s: ground truth %dx%d, %zu object(s), %zu pixel(s) covered, %.1f ms\n",
                args.output->string().c_str(), fb.width(), fb.height(), scene.objects.size(), covered, ms);
  err << line;
  return 0;
}

}  // namespace

std::string truthHelp() {
  TruthWords words;
  TruthOptions unused;
  return truthApp(words, unused)->help();
}

int runTruthCommand(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  try {
    const TruthOptions parsed = parseTruthArguments(args);
    if (parsed.help) {
      out << truthHelp();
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
