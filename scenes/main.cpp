// main.cpp — the `tessera` command: parses the command line, loads a scene
// (or the built-in default), renders it one or more times and writes the
// image, the primitive-ID buffer and the statistics.
// Exit status: 0 success; 1 an input or output error (scene file, mesh,
// image file); 2 a usage error (bad option or value, a repeated option, an
// output naming an input or another output). Every error prints one
// line "tessera: <message>" on stderr.
// `tessera diff` is compare/diff_command.h's, with its own exit statuses.
// Does not: parse scene files or shade anything itself.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <iostream>
#include <new>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "compare/diff_command.h"
#include "glsl/glsl_command.h"
#include "raster/framebuffer.h"
#include "raster/isa.h"
#include "raster/parallel.h"
#include "raster/pipeline.h"
#include "reference/accuracy_command.h"
#include "reference/truth_command.h"
#include "scenes/cli_args.h"
#include "scenes/default_scene.h"
#include "scenes/image_io.h"
#include "scenes/memory_budget.h"
#include "scenes/output_file.h"
#include "scenes/render.h"
#include "scenes/scene.h"
#include "scenes/scene_file.h"

namespace {

namespace fs = std::filesystem;
using namespace tessera;

constexpr int kMaxRepeat = 100000;  // a typo guard: a day of frames at ~1 s each is not a benchmark

constexpr std::string_view kUsage =
    "usage: tessera render [SCENE.json] -o OUT [options]\n"
    "       tessera truth [SCENE.json] -o OUT [options]\n"
    "       tessera accuracy SCENE.json --csv OUT.csv [options]\n"
    "       tessera diff A B [options]\n"
    "       tessera glsl SCENE.json -o DIR [--size WxH]\n"
    "       tessera --help | --version\n";

constexpr std::string_view kRenderHelp =
    "usage: tessera render [SCENE.json] -o OUT [options]\n"
    "\n"
    "Renders SCENE.json (without one: the built-in default scene, a lit sphere)\n"
    "and writes the image to OUT.\n"
    "\n"
    "  -o, --output OUT       image file, format by extension:\n"
    "                           .png          8-bit RGBA, linear (round(clamp(c,0,1)*255))\n"
    "                                         unless --srgb\n"
    "                           .exr          32-bit float RGBA, linear\n"
    "                           .tif, .tiff   32-bit float RGBA, linear\n"
    "  --threads N            worker threads, 1..1024 (default: all hardware threads)\n"
    "  --tile-size T          tile edge in pixels, a multiple of 8 in 8..1024 (default 64)\n"
    "  --isa I                back-end instruction set: auto (default: TESSERA_ISA from the\n"
    "                         environment if set, else the widest this CPU has), scalar,\n"
    "                         sse4, avx2 or avx512; every choice gives identical bytes\n"
    "  --size WxH             image size in pixels, 1..16384 each; overrides the scene's\n"
    "                         (the vertical field of view is kept)\n"
    "  --repeat K             render K frames, 1..100000 (default 1), and report the\n"
    "                         median and minimum frame time\n"
    "  --stats PATH|-         write statistics as JSON to PATH, or to stdout with '-'\n"
    "  --primitive-ids FILE   write each pixel's input triangle index (uint32, counted\n"
    "                         across the scene's objects in order; 4294967295 = none)\n"
    "                         as .tif/.tiff or .exr\n"
    "  --srgb                 encode PNG colour with the sRGB (IEC 61966-2-1) transfer\n"
    "                         function; alpha stays linear\n"
    "  --png-compression N    PNG zlib level, 0 (stored) .. 9 (smallest, slowest);\n"
    "                         default 1 (fastest that compresses), \"up\" row filter\n"
    "  --precision P          float (default) or double: the vertex and fragment\n"
    "                         lighting of every path in double, same coverage;\n"
    "                         varyings are still interpolated in float\n"
    "  --max-memory SIZE      refuse a scene whose estimated memory (meshes, framebuffer,\n"
    "                         bins, scratch, output) exceeds SIZE, e.g. 512M, 2G, 1.5G\n"
    "                         (K, M, G, T: powers of 1024; default 3/4 of physical memory)\n"
    "  -h, --help             show this help\n"
    "\n"
    "Exit status: 0 success, 1 input or output error, 2 usage error.\n";

constexpr std::string_view kTopHelp =
    "tessera — a tiled, deterministic CPU triangle rasterizer\n"
    "\n"
    "usage: tessera render [SCENE.json] -o OUT [options]\n"
    "       tessera render --help     options of the render command\n"
    "       tessera truth [SCENE.json] -o OUT [--size WxH] [--threads N]\n"
    "                                 the analytic ground truth (exact shapes, lighting in double)\n"
    "       tessera truth --help      options of the truth command\n"
    "       tessera accuracy SCENE.json --csv OUT.csv [options]\n"
    "                                 error against the truth and run time, per path,\n"
    "                                 specular model, tessellation and precision\n"
    "       tessera accuracy --help   options of the accuracy command\n"
    "       tessera diff A B [options] compare two images (exit 0 pass, 1 fail, 2 error)\n"
    "       tessera diff --help       options of the diff command\n"
    "       tessera glsl SCENE.json -o DIR  the scene's lighting as GLSL 330/450 shaders + uniforms\n"
    "       tessera glsl --help       options of the glsl command\n"
    "       tessera --help            this help\n"
    "       tessera --version         print the version\n";

using scenes::UsageError;

struct RenderArgs {
  std::optional<fs::path> scene;
  std::optional<fs::path> output;
  int threads = 0;  // 0: all hardware threads
  int tileSize = raster::kDefaultTileSize;
  std::optional<std::string> isa;  // unset: TESSERA_ISA or the best target
  std::optional<std::pair<int, int>> size;
  int repeat = 1;
  std::optional<std::string> stats;  // "-" = stdout
  std::optional<fs::path> primitiveIds;
  bool srgb = false;
  std::optional<int> pngCompression;
  shading::Precision precision = shading::Precision::Float;
  std::uint64_t maxMemory = scenes::defaultMaxMemory();
  bool help = false;
};


// The files `args` asks to write, each with the option that names it.
std::vector<scenes::PathRole> outputPaths(const RenderArgs& args) {
  std::vector<scenes::PathRole> outputs;
  if (args.output) outputs.push_back({"-o", *args.output});
  if (args.primitiveIds) outputs.push_back({"--primitive-ids", *args.primitiveIds});
  if (args.stats && *args.stats != "-") outputs.push_back({"--stats", fs::path(*args.stats)});
  return outputs;
}

RenderArgs parseRenderArgs(const std::vector<std::string_view>& args) {
  RenderArgs r;
  std::set<std::string_view> seen;  // options given so far, by their long name
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string_view arg = args[i];
    // "--name=value" and "--name value" are both accepted.
    std::optional<std::string_view> inlineValue;
    if (arg.starts_with("--")) {
      if (const std::size_t eq = arg.find('='); eq != std::string_view::npos) {
        inlineValue = arg.substr(eq + 1);
        arg = arg.substr(0, eq);
      }
    }
    // A repeated option is a mistake (which value was meant?), never "the last one wins".
    if (arg.starts_with("-") && arg != "-") {
      const std::string_view name = arg == "-o" ? "--output" : arg == "-h" ? "--help" : arg;
      if (!seen.insert(name).second) {
        const std::string both = name == "--output" ? "-o/--output" : name == "--help" ? "-h/--help" : std::string(name);
        throw UsageError(both + " is given more than once");
      }
    }
    auto value = [&]() -> std::string_view {
      if (inlineValue) return *inlineValue;
      if (i + 1 >= args.size()) throw UsageError(std::string(arg) + " needs a value");
      return args[++i];
    };
    auto flag = [&] {
      if (inlineValue) throw UsageError(std::string(arg) + " takes no value");
    };
    if (arg == "-h" || arg == "--help") {
      flag();
      r.help = true;
    } else if (arg == "-o" || arg == "--output") {
      r.output = fs::path(value());
    } else if (arg == "--threads") {
      r.threads = scenes::parseIntOption(arg, value(), 1, raster::kMaxThreads);
    } else if (arg == "--isa") {
      r.isa = std::string(value());
    } else if (arg == "--tile-size") {
      r.tileSize = scenes::parseIntOption(arg, value(), 8, 1024);
      if (r.tileSize % raster::kLanes != 0) {
        throw UsageError("--tile-size: " + std::to_string(r.tileSize) + " is not a multiple of " +
                         std::to_string(raster::kLanes));
      }
    } else if (arg == "--size") {
      r.size = scenes::parseSizeOption(value());
    } else if (arg == "--repeat") {
      r.repeat = scenes::parseIntOption(arg, value(), 1, kMaxRepeat);
    } else if (arg == "--stats") {
      r.stats = std::string(value());
    } else if (arg == "--primitive-ids") {
      r.primitiveIds = fs::path(value());
    } else if (arg == "--srgb") {
      flag();
      r.srgb = true;
    } else if (arg == "--png-compression") {
      r.pngCompression = scenes::parseIntOption(arg, value(), 0, scenes::kMaxPngCompression);
    } else if (arg == "--max-memory") {
      try {
        r.maxMemory = scenes::parseMemorySize(value());
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("--max-memory: ") + e.what());
      }
    } else if (arg == "--precision") {
      const std::string_view p = value();
      if (p == "float") {
        r.precision = shading::Precision::Float;
      } else if (p == "double") {
        r.precision = shading::Precision::Double;
      } else {
        throw UsageError("--precision: '" + std::string(p) + "' is not float or double");
      }
    } else if (arg.starts_with("-") && arg != "-") {
      throw UsageError("unknown option '" + std::string(arg) + "' (see tessera render --help)");
    } else if (!r.scene) {
      r.scene = fs::path(arg);
    } else {
      throw UsageError("unexpected argument '" + std::string(arg) + "': only one scene file is rendered");
    }
    if (r.output && r.output->empty()) throw UsageError("-o: empty file name");
    if (r.stats && r.stats->empty()) throw UsageError("--stats: empty file name");
    if (r.primitiveIds && r.primitiveIds->empty()) throw UsageError("--primitive-ids: empty file name");
  }
  if (r.help) return r;
  if (!r.output) throw UsageError("missing -o OUT (the image file to write)");
  // Check the extensions now, before a long render is wasted on them.
  try {
    const scenes::ImageFormat format = scenes::imageFormatFor(*r.output);
    if (r.srgb && !scenes::isEightBit(format)) {
      throw UsageError("--srgb applies to .png output only (" + r.output->string() +
                       " is 32-bit float, always linear)");
    }
    if (r.primitiveIds) {
      const scenes::ImageFormat idFormat = scenes::imageFormatFor(*r.primitiveIds);
      if (idFormat == scenes::ImageFormat::Png) {
        throw UsageError("--primitive-ids: " + r.primitiveIds->string() +
                         ": use .tif, .tiff or .exr (PNG cannot hold 32-bit IDs)");
      }
    }
  } catch (const scenes::ImageError& e) {
    throw UsageError(e.what());
  }
  // No output may overwrite the scene file or another output (the meshes are
  // checked once the scene names them, still before anything is written).
  std::vector<scenes::PathRole> inputs;
  if (r.scene) inputs.push_back({"the scene file", *r.scene});
  if (auto conflict = scenes::findPathConflict(outputPaths(r), inputs)) throw UsageError(*conflict);
  return r;
}

int runRender(const RenderArgs& args) {
  const auto runStart = std::chrono::steady_clock::now();
  scenes::Scene scene = args.scene ? scenes::loadSceneFile(*args.scene, args.maxMemory) : scenes::defaultScene();
  if (args.size) scenes::setImageSize(scene, args.size->first, args.size->second);
  for (scenes::SceneObject& object : scene.objects) object.surface.precision = args.precision;
  // The whole run's estimate against --max-memory, before the prepared
  // arrays, the framebuffer and the renderer's buffers are allocated.
  scenes::checkRenderMemory(scene,
                            {scene.image.width, scene.image.height,
                             args.threads > 0 ? args.threads : int(std::max(1u, std::thread::hardware_concurrency())), args.tileSize,
                             args.primitiveIds.has_value(),
                             !scenes::isEightBit(scenes::imageFormatFor(*args.output))},
                            args.maxMemory);
  scenes::prepareObjects(scene);  // once per scene, not per frame
  std::vector<scenes::PathRole> meshes;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const fs::path& mesh = scene.objects[i].meshFile;
    if (!mesh.empty()) meshes.push_back({"the mesh of objects[" + std::to_string(i) + "]", mesh});
  }
  if (auto conflict = scenes::findPathConflict(outputPaths(args), meshes)) throw UsageError(*conflict);

  // Every output goes to its temporary file first; all are renamed into
  // place only once all are written, so when one fails no existing file is
  // replaced. Staging checks the directories now, before the render.
  scenes::StagedFile image(*args.output);
  std::optional<scenes::StagedFile> ids;
  if (args.primitiveIds) ids.emplace(*args.primitiveIds);
  std::optional<scenes::StagedFile> statsFile;
  if (args.stats && *args.stats != "-") statsFile.emplace(fs::path(*args.stats));

  raster::RenderOptions options{args.threads, args.tileSize};
  try {
    options.isa = args.isa ? raster::resolveIsa(*args.isa, "--isa") : raster::defaultIsa();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  raster::Renderer renderer(options);
  // Out of memory for the framebuffer or the render is reported with the
  // scene and the image size, not as a bare std::bad_alloc.
  auto outOfMemory = [&] {
    return scenes::InputError(scene.file.empty() ? "(built-in scene)" : scene.file.string(), "image",
                              "out of memory rendering " + std::to_string(scene.image.width) + "x" +
                                  std::to_string(scene.image.height) + " pixels of " +
                                  std::to_string(scenes::triangleCount(scene)) + " triangles");
  };
  std::optional<raster::Framebuffer> framebuffer;
  std::vector<scenes::RenderResult> frames;
  try {
    // The primitive-ID plane only when it is written out: a frame without
    // --primitive-ids does not pay for it.
    framebuffer.emplace(scene.image.width, scene.image.height,
                        args.primitiveIds ? raster::PrimitiveIdPlane::Yes : raster::PrimitiveIdPlane::No);
    frames.reserve(std::size_t(args.repeat));
    for (int k = 0; k < args.repeat; ++k) frames.push_back(scenes::renderScene(scene, renderer, *framebuffer));
  } catch (const std::bad_alloc&) {
    throw outOfMemory();
  }
  const raster::Framebuffer& fb = *framebuffer;

  const auto outputStart = std::chrono::steady_clock::now();
  try {
    scenes::stageImage(fb, image, args.srgb ? scenes::ColorEncoding::Srgb : scenes::ColorEncoding::Linear,
                       args.pngCompression.value_or(scenes::kDefaultPngCompression));
    if (ids) scenes::stagePrimitiveIds(fb, *ids);
  } catch (const std::bad_alloc&) {
    throw scenes::InputError(args.output->string(), "",
                             "out of memory encoding the " + std::to_string(fb.width()) + "x" +
                                 std::to_string(fb.height()) + " image (nothing was written)");
  }
  const double msOutput =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - outputStart).count();

  scenes::StatsReport report;
  report.sceneFile = scene.file;
  report.objects = scene.objects.size();
  report.width = fb.width();
  report.height = fb.height();
  report.threads = renderer.threads();
  report.tileSize = renderer.tileSize();
  report.isa = std::string(raster::isaName(renderer.isa()));
  report.frames = scenes::summarizeFrames(frames);
  report.msOutput = msOutput;
  report.output = *args.output;
  report.primitiveIds = args.primitiveIds.value_or(fs::path());
  report.srgb = args.srgb;
  const std::string json = args.stats ? scenes::statsJson(report) + "\n" : std::string();
  if (statsFile) statsFile->write(json);
  image.commit();
  if (ids) ids->commit();
  if (statsFile) statsFile->commit();
  if (args.stats && *args.stats == "-") {
    std::fwrite(json.data(), 1, json.size(), stdout);
    std::fflush(stdout);
  }

  const raster::FrameStats& s = report.frames.stats;
  std::fprintf(stderr, "tessera: %s: %dx%d, %llu triangles (%llu rasterized), %d thread(s), %s, %.2f ms/frame",
               args.output->string().c_str(), fb.width(), fb.height(), (unsigned long long)s.trianglesIn,
               (unsigned long long)s.trianglesRasterized, renderer.threads(), report.isa.c_str(),
               report.frames.msMedian);
  if (args.repeat > 1) {
    std::fprintf(stderr, " (median of %d, min %.2f ms)", args.repeat, report.frames.msMin);
  }
  const double msTotal = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - runStart).count();
  std::fprintf(stderr, "; %.1f ms in all (load, %d frame(s), output %.1f ms)\n", msTotal, args.repeat, msOutput);
  return 0;
}

int run(int argc, char** argv) {
  std::vector<std::string_view> args(argv + 1, argv + argc);
  if (args.empty()) {
    std::fprintf(stderr, "tessera: no command\n%.*s", int(kUsage.size()), kUsage.data());
    return 2;
  }
  const std::string_view command = args.front();
  if (command == "-h" || command == "--help" || command == "help") {
    std::fwrite(kTopHelp.data(), 1, kTopHelp.size(), stdout);
    return 0;
  }
  if (command == "--version" || command == "version") {
    std::printf("tessera %s\n", TESSERA_VERSION);
    return 0;
  }
  if (command == "accuracy") {  // reference/accuracy_command.h
    const std::vector<std::string> accuracyArgs(args.begin() + 1, args.end());
    return reference::runAccuracyCommand(accuracyArgs, std::cout, std::cerr);
  }
  if (command == "truth") {  // reference/truth_command.h
    const std::vector<std::string> truthArgs(args.begin() + 1, args.end());
    return reference::runTruthCommand(truthArgs, std::cout, std::cerr);
  }
  if (command == "diff") return compare::runDiff({args.begin() + 1, args.end()}, std::cout, std::cerr);
  if (command == "glsl") {  // glsl/glsl_command.h
    const std::vector<std::string> glslArgs(args.begin() + 1, args.end());
    return glsl::runGlslCommand(glslArgs, std::cout, std::cerr);
  }
  if (command != "render") {
    std::fprintf(stderr, "tessera: unknown command '%.*s'\n%.*s", int(command.size()), command.data(),
                 int(kUsage.size()), kUsage.data());
    return 2;
  }
  const RenderArgs renderArgs = parseRenderArgs({args.begin() + 1, args.end()});
  if (renderArgs.help) {
    std::fwrite(kRenderHelp.data(), 1, kRenderHelp.size(), stdout);
    return 0;
  }
  return runRender(renderArgs);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "tessera: %s\n", e.what());
    return 2;
  } catch (const tessera::scenes::InputError& e) {
    std::fprintf(stderr, "tessera: %s\n", e.what());  // "file: field: message"
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tessera: %s\n", e.what());
    return 1;
  } catch (...) {
    std::fprintf(stderr, "tessera: unknown error\n");
    return 1;
  }
}
