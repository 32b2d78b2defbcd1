// render_command.cpp — `tessera render`; see render_command.h.
#include "app/render_command.h"

#include <algorithm>
#include <chrono>
#include <cstdarg>
#include <cstdio>
#include <exception>
#include <new>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

#include "cli/command_line.h"
#include "raster/framebuffer.h"
#include "raster/isa.h"
#include "raster/parallel.h"
#include "raster/setup.h"
#include "scenes/cli_args.h"
#include "scenes/default_scene.h"
#include "image/image_io.h"
#include "scenes/memory_budget.h"
#include "scenes/render.h"
#include "scenes/scene.h"
#include "scenes/scene_file.h"

namespace tessera::app {

// The render command wires the scenes room together: its names are used unqualified.
using namespace scenes;
using namespace image;

namespace {

namespace fs = std::filesystem;

// printf into a stream.
[[gnu::format(printf, 2, 3)]] void printTo(std::ostream& stream, const char* format, ...) {
  char line[1024];
  va_list args;
  va_start(args, format);
  std::vsnprintf(line, sizeof line, format, args);
  va_end(args);
  stream << line;
}

// The files `args` asks to write, each with the option that names it.
std::vector<PathRole> outputPaths(const RenderCommandOptions& args) {
  std::vector<PathRole> outputs;
  if (args.output) outputs.push_back({"-o", *args.output});
  if (args.primitiveIds) outputs.push_back({"--primitive-ids", *args.primitiveIds});
  if (args.depth) outputs.push_back({"--depth", *args.depth});
  if (args.exrLayers) outputs.push_back({"--exr-layers", *args.exrLayers});
  if (args.stats && *args.stats != "-") outputs.push_back({"--stats", fs::path(*args.stats)});
  return outputs;
}

// The words of a `tessera render` command line, before their checks.
struct RenderWords {
  std::optional<std::string> scene, output, threads, tileSize, isa, size, repeat, stats, primitiveIds, depth, exrLayers,
      pngCompression, precision, math, drawOrder, maxMemory, subpixelBits;
};

// The render command's options, bound to `w` (values) and `r` (flags); its
// help is generated from these declarations (cli/help.h).
std::unique_ptr<CLI::App> renderApp(RenderWords& w, RenderCommandOptions& r) {
  auto app = cli::makeApp("render",
                          "Renders SCENE.json (without one: the built-in default scene, a lit sphere)\n"
                          "and writes the image to OUT.",
                          "Every file stores the top row of the image first (row 0 at the top, y down).\n"
                          "The same scene and options give byte-identical files (no time stamps).\n"
                          "Exit status: 0 success, 1 input or output error, 2 usage error.");
  cli::addValue(*app, "scene", w.scene, "SCENE.json", "the scene file (without one: the built-in default scene)");
  cli::required(cli::addValue(*app, "-o,--output", w.output, "OUT",
                              "image file, format by extension:\n"
                              "  .png          8-bit RGBA, linear (round(clamp(c,0,1)*255))\n"
                              "                unless --srgb\n"
                              "  .exr          32-bit float RGBA, linear\n"
                              "  .tif, .tiff   32-bit float RGBA, linear"));
  cli::addValue(*app, "--threads", w.threads, "N", "worker threads, 1..1024 (default: all hardware threads)");
  cli::addValue(*app, "--tile-size", w.tileSize, "T", "tile edge in pixels, a multiple of 8 in 8..1024 (default 64)");
  cli::addValue(*app, "--isa", w.isa, "I",
                "back-end instruction set: auto (default: TESSERA_ISA from the\n"
                "environment if set, else the widest this CPU has), scalar,\n"
                "sse4, avx2 or avx512; every choice gives identical bytes");
  cli::addValue(*app, "--subpixel-bits", w.subpixelBits, "B",
                "snap vertices to 1/2^B pixel, B in 4..8 (default 8, Tessera's\n"
                "grid): a GPU's subPixelPrecisionBits (Vulkan) or\n"
                "SUBPIXEL_BITS (GL); changes coverage and IDs at edges");
  cli::addValue(*app, "--size", w.size, "WxH",
                "image size in pixels, 1..16384 each; overrides the scene's\n"
                "(the vertical field of view is kept)");
  cli::addValue(*app, "--repeat", w.repeat, "K",
                "render K frames, 1..100000 (default 1), and report the\n"
                "median and minimum frame time");
  cli::addValue(*app, "--stats", w.stats, "PATH|-", "write statistics as JSON to PATH, or to stdout with '-'");
  cli::addValue(*app, "--primitive-ids", w.primitiveIds, "FILE",
                "write each pixel's input triangle index (uint32, counted\n"
                "across the scene's objects in order; 4294967295 = none)\n"
                "as .tif/.tiff or .exr");
  cli::addValue(*app, "--depth", w.depth, "FILE",
                "write the depth buffer as the framebuffer holds it: window\n"
                "depth z_ndc*0.5+0.5 in [0, 1], 1 where nothing was drawn;\n"
                "one 32-bit float channel Z, .exr or .tif/.tiff");
  cli::addValue(*app, "--exr-layers", w.exrLayers, "FILE",
                "write every plane into one .exr: R, G, B, A (float, or\n"
                "half with --half), Z (float, as --depth) and id (uint32,\n"
                "as --primitive-ids)");
  cli::addFlag(*app, "--half", r.halfFloat,
               "EXR colour (-o .exr, --exr-layers) as 16-bit half floats\n"
               "(rounded to nearest even); Z and id stay 32-bit");
  cli::addFlag(*app, "--srgb", r.srgb,
               "encode PNG colour with the sRGB (IEC 61966-2-1) transfer\n"
               "function; alpha stays linear");
  cli::addValue(*app, "--png-compression", w.pngCompression, "N",
                "PNG zlib level, 0 (stored) .. 9 (smallest, slowest);\n"
                "default 1 (fastest that compresses: zlib's run-length\n"
                "strategy), \"up\" row filter");
  cli::addValue(*app, "--precision", w.precision, "P",
                "float (default) or double: the vertex and fragment\n"
                "lighting of every path in double, same coverage;\n"
                "varyings are still interpolated in float");
  cli::addValue(*app, "--math", w.math, "M",
                "exact (default) or fast: the Phong path's per-fragment\n"
                "pow with whole exponents up to 1024 by squaring in\n"
                "float (error bound in docs/fast-math.md); the same\n"
                "bytes on every --isa, thread count and tile size;\n"
                "float precision only");
  cli::addValue(*app, "--draw-order", w.drawOrder, "O",
                "depth (default): the objects nearest first where that\n"
                "gives the bytes of the file's order for sure (depth\n"
                "intervals apart, nothing clipped), so the ones behind are\n"
                "left out tile by tile; file: always as the scene lists them");
  cli::addValue(*app, "--max-memory", w.maxMemory, "SIZE",
                "refuse a scene whose estimated memory (meshes, framebuffer,\n"
                "bins, scratch, output) exceeds SIZE, e.g. 512M, 2G, 1.5G\n"
                "(K, M, G, T: powers of 1024; default 3/4 of physical memory)");
  cli::addFlag(*app, "-h,--help", r.help, "show this help");
  return app;
}

}  // namespace

RenderCommandOptions parseRenderArguments(std::span<const std::string> args) {
  RenderWords w;
  RenderCommandOptions r;
  cli::parse(*renderApp(w, r), args);
  auto& [scene, output, threads, tileSize, isa, size, repeat, stats, primitiveIds, depth, exrLayers, pngCompression,
         precision, math, drawOrder, maxMemory, subpixelBits] = w;

  if (scene) r.scene = fs::path(*scene);
  if (output) r.output = fs::path(*output);
  if (threads) r.threads = parseIntOption("--threads", *threads, 1, raster::kMaxThreads);
  if (tileSize) {
    r.tileSize = parseIntOption("--tile-size", *tileSize, 8, 1024);
    if (r.tileSize % raster::kLanes != 0) {
      throw UsageError("--tile-size: " + std::to_string(r.tileSize) + " is not a multiple of " +
                       std::to_string(raster::kLanes));
    }
  }
  r.isa = isa;
  if (subpixelBits) {
    r.subpixelBits = parseIntOption("--subpixel-bits", *subpixelBits, raster::kMinSubpixelBits, raster::kSubpixelBits);
  }
  if (size) r.size = parseSizeOption(*size);
  if (repeat) r.repeat = parseIntOption("--repeat", *repeat, 1, kMaxRepeat);
  r.stats = stats;
  if (primitiveIds) r.primitiveIds = fs::path(*primitiveIds);
  if (depth) r.depth = fs::path(*depth);
  if (exrLayers) r.exrLayers = fs::path(*exrLayers);
  if (pngCompression) r.pngCompression = parseIntOption("--png-compression", *pngCompression, 0, kMaxPngCompression);
  if (precision) {
    if (*precision == "float") {
      r.precision = shading::Precision::Float;
    } else if (*precision == "double") {
      r.precision = shading::Precision::Double;
    } else {
      throw UsageError("--precision: '" + *precision + "' is not float or double");
    }
  }
  if (math) {
    if (*math == "exact") {
      r.math = shading::MathTier::Exact;
    } else if (*math == "fast") {
      r.math = shading::MathTier::Fast;
    } else {
      throw UsageError("--math: '" + *math + "' is not exact or fast");
    }
    if (r.math == shading::MathTier::Fast && r.precision == shading::Precision::Double) {
      throw UsageError("--math fast applies to --precision float only (the double path has one tier)");
    }
  }
  if (drawOrder) {
    if (*drawOrder == "depth") {
      r.drawOrder = DrawOrder::FrontToBack;
    } else if (*drawOrder == "file") {
      r.drawOrder = DrawOrder::File;
    } else {
      throw UsageError("--draw-order: '" + *drawOrder + "' is not depth or file");
    }
  }
  if (maxMemory) {
    try {
      r.maxMemory = parseMemorySize(*maxMemory);
    } catch (const std::invalid_argument& e) {
      throw UsageError(std::string("--max-memory: ") + e.what());
    }
  }
  if (r.output && r.output->empty()) throw UsageError("-o: empty file name");
  if (r.stats && r.stats->empty()) throw UsageError("--stats: empty file name");
  if (r.primitiveIds && r.primitiveIds->empty()) throw UsageError("--primitive-ids: empty file name");
  if (r.depth && r.depth->empty()) throw UsageError("--depth: empty file name");
  if (r.exrLayers && r.exrLayers->empty()) throw UsageError("--exr-layers: empty file name");
  if (r.help) return r;
  if (!r.output) throw UsageError("missing -o OUT (the image file to write)");
  // Check the extensions now, before a long render is wasted on them.
  try {
    const ImageFormat format = imageFormatFor(*r.output);
    if (r.srgb && !isEightBit(format)) {
      throw UsageError("--srgb applies to .png output only (" + r.output->string() +
                       " is 32-bit float, always linear)");
    }
    if (r.primitiveIds) {
      const ImageFormat idFormat = imageFormatFor(*r.primitiveIds);
      if (idFormat == ImageFormat::Png) {
        throw UsageError("--primitive-ids: " + r.primitiveIds->string() +
                         ": use .tif, .tiff or .exr (PNG cannot hold 32-bit IDs)");
      }
    }
    if (r.depth && imageFormatFor(*r.depth) == ImageFormat::Png) {
      throw UsageError("--depth: " + r.depth->string() + ": use .exr, .tif or .tiff (PNG cannot hold 32-bit floats)");
    }
    if (r.exrLayers && imageFormatFor(*r.exrLayers) != ImageFormat::Exr) {
      throw UsageError("--exr-layers: " + r.exrLayers->string() + ": use .exr (only EXR holds float and uint32 channels together)");
    }
    if (r.halfFloat && format != ImageFormat::Exr && !r.exrLayers) {
      throw UsageError("--half applies to EXR colour only (-o .exr or --exr-layers; " + r.output->string() +
                       " is not EXR)");
    }
  } catch (const ImageError& e) {
    throw UsageError(e.what());
  }
  // No output may overwrite the scene file or another output (the meshes are
  // checked once the scene names them, still before anything is written).
  std::vector<PathRole> inputs;
  if (r.scene) inputs.push_back({"the scene file", *r.scene});
  if (auto conflict = findPathConflict(outputPaths(r), inputs)) throw UsageError(*conflict);
  return r;
}

namespace {

// Hands the pages of freed heap blocks back to the kernel: glibc keeps
// blocks below its mmap threshold (which grows to 32 MiB once a large block
// is freed) in the heap, resident, until malloc_trim.
void returnFreedMemoryToTheSystem() {
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}

}  // namespace

int runRender(const RenderCommandOptions& args, std::ostream& out, std::ostream& err) {
  const auto runStart = std::chrono::steady_clock::now();
  Scene scene = args.scene ? loadSceneFile(*args.scene, args.maxMemory) : defaultScene();
  for (const std::string& warning : scene.warnings) err << "tessera render: warning: " << warning << "\n";
  if (args.size) setImageSize(scene, args.size->first, args.size->second);
  // The whole run's estimate against --max-memory, before the prepared
  // arrays, the framebuffer and the renderer's buffers are allocated.
  checkRenderMemory(scene,
                    {scene.image.width, scene.image.height,
                     args.threads > 0 ? args.threads : int(std::max(1u, std::thread::hardware_concurrency())),
                     args.tileSize, args.primitiveIds.has_value() || args.exrLayers.has_value(),
                     !isEightBit(imageFormatFor(*args.output))},
                    args.maxMemory);
  for (SceneObject& object : scene.objects) {
    object.surface.precision = args.precision;
    object.surface.math = args.math;
  }
  prepareObjects(scene);  // once per scene, not per frame
  std::vector<PathRole> meshes;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const fs::path& mesh = scene.objects[i].meshFile;
    if (!mesh.empty()) meshes.push_back({"the mesh of objects[" + std::to_string(i) + "]", mesh});
  }
  if (auto conflict = findPathConflict(outputPaths(args), meshes)) throw UsageError(*conflict);

  // Every output goes to its temporary file first; all are renamed into
  // place only once all are written, so when one fails no existing file is
  // replaced. Staging checks the directories now, before the render.
  StagedFile image(*args.output);
  std::optional<StagedFile> ids;
  if (args.primitiveIds) ids.emplace(*args.primitiveIds);
  std::optional<StagedFile> depth;
  if (args.depth) depth.emplace(*args.depth);
  std::optional<StagedFile> layers;
  if (args.exrLayers) layers.emplace(*args.exrLayers);
  std::optional<StagedFile> statsFile;
  if (args.stats && *args.stats != "-") statsFile.emplace(fs::path(*args.stats));
  raster::RenderOptions options{args.threads, args.tileSize};
  options.subpixelBits = args.subpixelBits;
  try {
    options.isa = args.isa ? raster::resolveIsa(*args.isa, "--isa") : raster::defaultIsa();
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  std::optional<raster::Renderer> renderer(std::in_place, options);
  // Out of memory for the framebuffer or the render is reported with the
  // scene and the image size, not as a bare std::bad_alloc.
  auto outOfMemory = [&] {
    return InputError(scene.file.empty() ? "(built-in scene)" : scene.file.string(), "image",
                              "out of memory rendering " + std::to_string(scene.image.width) + "x" +
                                  std::to_string(scene.image.height) + " pixels of " +
                                  std::to_string(triangleCount(scene)) + " triangles");
  };
  std::optional<raster::Framebuffer> framebuffer;
  std::vector<RenderResult> frames;
  try {
    // The primitive-ID plane only when it is written out: a frame without
    // --primitive-ids or --exr-layers does not pay for it.
    // RGBA8 colour when the only colour written is a linear 8-bit file: the
    // kernels store the file's bytes (raster::quantizeUnorm8, the writer's
    // own quantization), a quarter of float RGBA's memory traffic, and the
    // output needs no conversion pass. sRGB and float outputs keep floats.
    const bool eightBitColor = isEightBit(imageFormatFor(*args.output)) && !args.srgb && !args.exrLayers;
    framebuffer.emplace(scene.image.width, scene.image.height,
                        args.primitiveIds || args.exrLayers ? raster::PrimitiveIdPlane::Yes : raster::PrimitiveIdPlane::No,
                        eightBitColor ? raster::ColorPlane::Unorm8 : raster::ColorPlane::Float);
    frames.reserve(std::size_t(args.repeat));
    for (int k = 0; k < args.repeat; ++k) frames.push_back(renderScene(scene, *renderer, *framebuffer, args.drawOrder));
  } catch (const std::bad_alloc&) {
    throw outOfMemory();
  }
  const raster::Framebuffer& fb = *framebuffer;
  const int threads = renderer->threads(), tileSize = renderer->tileSize();
  const std::string isa(raster::isaName(renderer->isa()));
  const std::size_t objectCount = scene.objects.size();
  // Only the framebuffer is needed from here on: the meshes, their prepared
  // arrays and the renderer's buffers are released before OpenImageIO is
  // loaded, so the ~130 MB its ~260 libraries take resident (relocations,
  // docs/robustness.md) are not added to the scene's memory at the peak.
  std::vector<SceneObject>().swap(scene.objects);
  renderer.reset();
  returnFreedMemoryToTheSystem();
  // OpenImageIO (the image module) is loaded here, once the scene and the
  // outputs are known to be valid and the frames are rendered: not for a
  // usage or input error, not inside the timed output stage.
  loadImageModule(*args.output);
  if (args.primitiveIds) loadImageModule(*args.primitiveIds);
  if (args.depth) loadImageModule(*args.depth);
  if (args.exrLayers) loadImageModule(*args.exrLayers);

  const auto outputStart = std::chrono::steady_clock::now();
  const ExrColor exrColor = args.halfFloat ? ExrColor::Half : ExrColor::Float;
  try {
    stageImage(fb, image, args.srgb ? ColorEncoding::Srgb : ColorEncoding::Linear,
               args.pngCompression.value_or(kDefaultPngCompression), exrColor, threads);
    if (ids) stagePrimitiveIds(fb, *ids);
    if (depth) stageDepth(fb, *depth);
    if (layers) stageExrLayers(fb, *layers, exrColor);
  } catch (const std::bad_alloc&) {
    throw InputError(args.output->string(), "",
                     "out of memory encoding the " + std::to_string(fb.width()) + "x" + std::to_string(fb.height()) +
                         " image (nothing was written)");
  }
  const double msOutput =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - outputStart).count();

  StatsReport report;
  report.sceneFile = scene.file;
  report.objects = objectCount;
  report.width = fb.width();
  report.height = fb.height();
  report.threads = threads;
  report.tileSize = tileSize;
  report.isa = isa;
  report.frames = summarizeFrames(frames);
  report.msOutput = msOutput;
  report.output = *args.output;
  report.primitiveIds = args.primitiveIds.value_or(fs::path());
  report.depth = args.depth.value_or(fs::path());
  report.exrLayers = args.exrLayers.value_or(fs::path());
  report.srgb = args.srgb;
  report.halfFloat = args.halfFloat;
  const std::string json = args.stats ? statsJson(report) + "\n" : std::string();
  if (statsFile) statsFile->write(json);
  image.commit();
  if (ids) ids->commit();
  if (depth) depth->commit();
  if (layers) layers->commit();
  if (statsFile) statsFile->commit();
  if (args.stats && *args.stats == "-") out << json << std::flush;

  const raster::FrameStats& s = report.frames.stats;
  printTo(err, "tessera: %s: %dx%d, %llu triangles (%llu rasterized), %d thread(s), %s, %.2f ms/frame",
               args.output->string().c_str(), fb.width(), fb.height(), (unsigned long long)s.trianglesIn,
               (unsigned long long)s.trianglesRasterized, threads, report.isa.c_str(),
               report.frames.msMedian);
  if (args.repeat > 1) {
    printTo(err, " (median of %d, min %.2f ms)", args.repeat, report.frames.msMin);
  }
  const double msTotal = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - runStart).count();
  printTo(err, "; %.1f ms in all (load, %d frame(s), output %.1f ms)\n", msTotal, args.repeat, msOutput);
  return 0;
}

int renderCommand(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  try {
    const RenderCommandOptions options = parseRenderArguments(args);
    if (options.help) {
      out << renderHelp();
      return 0;
    }
    return runRender(options, out, err);
  } catch (const UsageError& e) {
    err << "tessera: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {  // InputError ("file: field: message"), FileError, ...
    err << "tessera: " << e.what() << "\n";
    return 1;
  }
}

std::string renderHelp() {
  RenderWords words;
  RenderCommandOptions unused;
  return renderApp(words, unused)->help();
}

}  // namespace tessera::app
