// tessera-vs-llvmpipe — the side-by-side benchmark (issue 7): one scene file
// rendered in the same process by Tessera (scenes::renderScene) and by Mesa's
// llvmpipe through OSMesa with the GLSL shaders `tessera glsl` emits (the
// same lighting equation), at the same size and thread count
// (LP_NUM_THREADS = --threads), geometry uploaded once into buffer objects.
// Timed: W warm-up frames each, then K frames each, per frame the clear and
// every draw, and for llvmpipe glFinish; the K frames in R rounds (--rounds,
// default 5) that alternate the renderers (in each round one more warm-up
// frame and K/R timed frames of each, in turn), so that a phase of a shared
// machine slows both sides alike instead of whichever ran in it. Tessera
// also at 1 thread (the scaling 1 -> N; --no-one-thread skips it), and its
// peak resident size: VmHWM of this process after the scene is loaded and
// prepared and Tessera's N-thread warm-up frames are drawn, before the
// 1-thread renderer and llvmpipe start. Tessera renders into its float RGBA
// framebuffer, llvmpipe into an RGBA8 + 24-bit depth framebuffer object (what
// an application would use). Then one more frame of each with primitive IDs
// (llvmpipe: RGBA32F, 32-bit float depth) for the image difference.
// Output: a summary, or one Markdown table row (--markdown) or CSV row (--csv).
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "glsl/cross_check.h"
#include "glsl/osmesa_renderer.h"
#include "raster/framebuffer.h"
#include "raster/renderer.h"
#include "scenes/render.h"
#include "scenes/scene_file.h"

namespace {

using namespace tessera;

constexpr const char* kHelp =
    "usage: tessera-vs-llvmpipe SCENE.json [--threads N] [--frames K] [--warmup W] [--rounds R] [--size WxH]\n"
    "                           [--no-one-thread] [--markdown [--header]] [--csv [--header]] [--label TEXT]\n"
    "\n"
    "Renders SCENE.json with Tessera and with Mesa llvmpipe (OSMesa, the emitted GLSL 330\n"
    "shaders, LP_NUM_THREADS = N) in the same run; prints the median and minimum frame time\n"
    "of each over K frames (default 10) after W warm-up frames (default 2), the K frames in\n"
    "R rounds (default 5) that alternate the renderers (one more untimed frame of each per\n"
    "round), so that both see the same phases of a shared machine; the ratio\n"
    "llvmpipe / Tessera of the medians, and the image difference over pixels covered in\n"
    "both (RMSE, max abs, PSNR) with the coverage-only-in-one counts; Tessera's median at\n"
    "1 thread and the scaling 1 -> N (median at 1 / median at N), and its peak resident\n"
    "size (VmHWM after its N-thread warm-up frames, before llvmpipe starts).\n"
    "  --threads N   Tessera threads and LP_NUM_THREADS (default: hardware threads)\n"
    "  --no-one-thread  skip the 1-thread frames (the slowest part on heavy scenes)\n"
    "  --markdown    one Markdown table row (--header: the header line first)\n"
    "  --csv         one CSV row (--header: the header line first)\n"
    "  --label TEXT  the row's first column (default: the scene file's name)\n";

int parsePositive(std::string_view option, std::string_view text) {
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || value < 1) {
    throw std::invalid_argument(std::string(option) + ": '" + std::string(text) + "' is not a positive integer");
  }
  return value;
}

struct Timing {
  double median = 0, min = 0;
};

Timing summarize(std::vector<double> ms) {
  Timing t;
  t.median = scenes::median(ms);
  t.min = *std::min_element(ms.begin(), ms.end());
  return t;
}

// Tessera at `threads` threads, into RGBA8 colour as llvmpipe's timed
// frames are (its GL_RGBA8 target below; `tessera render -o x.png` draws
// into the same plane).
struct TesseraSide {
  raster::Renderer renderer;
  raster::Framebuffer fb;
  TesseraSide(const scenes::Scene& scene, int threads)
      : renderer({.threads = threads}),
        fb(scene.image.width, scene.image.height, raster::PrimitiveIdPlane::No, raster::ColorPlane::Unorm8) {}
  double frame(const scenes::Scene& scene) { return scenes::renderScene(scene, renderer, fb).msFrame; }
};

// A size field of /proc/self/status in MiB: "VmHWM" (the peak resident
// size so far) or "VmRSS" (now); 0 where it cannot be read (not Linux).
double statusMiB(const char* field) {
  std::FILE* status = std::fopen("/proc/self/status", "r");
  if (!status) return 0;
  char line[256];
  const std::string format = std::string(field) + ": %lf kB";
  double kib = 0;
  while (std::fgets(line, sizeof line, status)) {
    if (std::sscanf(line, format.c_str(), &kib) == 1) break;
  }
  std::fclose(status);
  return kib / 1024.0;
}

int run(int argc, char** argv) {
  std::optional<std::string> sceneFile, label;
  int threads = int(std::max(1u, std::thread::hardware_concurrency()));
  int frames = 10, warmup = 2, rounds = 5;
  std::optional<std::pair<int, int>> size;
  bool markdown = false, csv = false, header = false, oneThread = true;
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    auto value = [&]() -> std::string_view {
      if (i + 1 >= argc) throw std::invalid_argument(std::string(arg) + " needs a value");
      return argv[++i];
    };
    if (arg == "-h" || arg == "--help") {
      std::fputs(kHelp, stdout);
      return 0;
    } else if (arg == "--threads") {
      threads = parsePositive(arg, value());
    } else if (arg == "--frames") {
      frames = parsePositive(arg, value());
    } else if (arg == "--warmup") {
      warmup = parsePositive(arg, value());
    } else if (arg == "--rounds") {
      rounds = parsePositive(arg, value());
    } else if (arg == "--size") {
      const std::string_view text = value();
      const std::size_t x = text.find('x');
      if (x == std::string_view::npos) throw std::invalid_argument("--size: not WIDTHxHEIGHT");
      size = {parsePositive("--size", text.substr(0, x)), parsePositive("--size", text.substr(x + 1))};
    } else if (arg == "--no-one-thread") {
      oneThread = false;
    } else if (arg == "--markdown") {
      markdown = true;
    } else if (arg == "--csv") {
      csv = true;
    } else if (arg == "--header") {
      header = true;
    } else if (arg == "--label") {
      label = std::string(value());
    } else if (!arg.starts_with("-") && !sceneFile) {
      sceneFile = std::string(arg);
    } else {
      throw std::invalid_argument("unexpected argument '" + std::string(arg) + "' (see --help)");
    }
  }
  if (header && markdown) {
    std::puts("| scene | size | triangles | Tessera ms (median / min) | llvmpipe ms (median / min) | llvmpipe / Tessera | "
              "Tessera 1-thread ms | scaling 1 -> N | Tessera peak MiB (at start) | "
              "PSNR dB (covered in both) | RMSE | max abs | only Tessera / only llvmpipe px |");
    std::puts("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
  }
  if (header && csv) {
    std::puts("scene,width,height,threads,triangles,tessera_ms_median,tessera_ms_min,llvmpipe_ms_median,llvmpipe_ms_min,"
              "ratio,tessera_1thread_ms_median,scaling,tessera_peak_mib,start_mib,psnr_db,rmse,max_abs,only_tessera,only_llvmpipe,"
              "different_triangle");
  }
  if (!sceneFile) {
    if (header) return 0;
    throw std::invalid_argument("missing SCENE.json (see --help)");
  }

  // What the process holds before the scene: its libraries (OpenImageIO's
  // closure, Mesa, LLVM), mapped and relocated at start.
  const double startMiB = statusMiB("VmRSS");
  scenes::Scene scene = scenes::loadSceneFile(*sceneFile);
  if (size) scenes::setImageSize(scene, size->first, size->second);
  // Once per scene, as `tessera render` does (and as llvmpipe's buffer
  // objects are uploaded once): the frames time only per-frame work.
  scenes::prepareObjects(scene);
  const int width = scene.image.width, height = scene.image.height;

  // Tessera's warm-up first, so that its peak resident size holds none of
  // llvmpipe's (its frames allocate nothing once warm).
  TesseraSide tessera(scene, threads);
  for (int k = 0; k < warmup; ++k) tessera.frame(scene);
  const double peakMiB = statusMiB("VmHWM");
  std::optional<TesseraSide> tesseraOneThread;
  if (oneThread && threads > 1) {
    tesseraOneThread.emplace(scene, 1);
    for (int k = 0; k < warmup; ++k) tesseraOneThread->frame(scene);
  }

  // llvmpipe: LP_NUM_THREADS is set by create(), before Mesa creates its screen.
  std::string why;
  std::unique_ptr<glsl::OsmesaRenderer> gl = glsl::OsmesaRenderer::create(threads, why);
  if (!gl) {
    std::fprintf(stderr, "tessera-vs-llvmpipe: %s\n", why.c_str());
    return 1;
  }
  gl->prepare(scene, glsl::OsmesaTarget{.floatColor = false, .depthBits = 24, .primitiveIds = false});
  const auto llvmpipeFrame = [&] {
    const auto start = std::chrono::steady_clock::now();
    gl->renderFrame();  // ends with glFinish
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  };
  for (int k = 0; k < warmup; ++k) llvmpipeFrame();

  // The timed frames, in rounds that alternate the renderers; each round
  // starts each with one untimed frame (the other one's frames evicted its
  // framebuffer and tables from the caches).
  std::vector<double> tesseraMs, oneThreadFrameMs, llvmpipeMs;
  const int perRound = (frames + rounds - 1) / rounds;
  for (int r = 0; r < rounds; ++r) {
    const int count = std::min(perRound, frames - r * perRound);
    if (count <= 0) break;
    tessera.frame(scene);
    for (int k = 0; k < count; ++k) tesseraMs.push_back(tessera.frame(scene));
    if (tesseraOneThread) {
      tesseraOneThread->frame(scene);
      for (int k = 0; k < count; ++k) oneThreadFrameMs.push_back(tesseraOneThread->frame(scene));
    }
    llvmpipeFrame();
    for (int k = 0; k < count; ++k) llvmpipeMs.push_back(llvmpipeFrame());
  }
  std::optional<Timing> oneThreadTiming;
  if (tesseraOneThread) oneThreadTiming = summarize(oneThreadFrameMs);

  // The image difference, from one frame of each with primitive IDs.
  raster::Renderer renderer({.threads = threads});
  raster::Framebuffer fb(width, height, raster::PrimitiveIdPlane::Yes);
  scenes::renderScene(scene, renderer, fb);
  gl->setTarget(glsl::OsmesaTarget{.floatColor = true, .depthBits = 32, .primitiveIds = true});
  gl->renderFrame();
  const glsl::CrossCheck check = glsl::crossCheck(scene, glsl::interleave(fb.colors()), fb.primitiveIds(),
                                                  gl->readColor(), gl->readPrimitiveIds(), 1.0 / 256.0);

  const Timing t = summarize(tesseraMs), l = summarize(llvmpipeMs);
  const double ratio = l.median / t.median;
  if (threads == 1) oneThreadTiming = t;  // the N-thread run is the 1-thread run
  const double oneThreadMs = oneThreadTiming ? oneThreadTiming->median : 0.0;
  const double scaling = oneThreadTiming ? oneThreadTiming->median / t.median : 0.0;
  // Markdown cells for the optional 1-thread figures ("-" when skipped).
  char oneThreadCell[32] = "-", scalingCell[32] = "-";
  if (oneThreadTiming) {
    std::snprintf(oneThreadCell, sizeof oneThreadCell, "%.1f", oneThreadMs);
    std::snprintf(scalingCell, sizeof scalingCell, "%.2fx", scaling);
  }
  const std::string name = label.value_or(std::filesystem::path(*sceneFile).stem().string());
  const unsigned long long triangles = scenes::triangleCount(scene);
  const compare::ErrorStats& e = check.color.overall;
  if (markdown) {
    std::printf("| %s | %dx%d | %llu | %.1f / %.1f | %.1f / %.1f | %.1fx | %s | %s | %.0f (%.0f) | %.1f | %.2g | %.3g | %zu / %zu |\n",
                name.c_str(), width, height, triangles, t.median, t.min, l.median, l.min, ratio, oneThreadCell,
                scalingCell, peakMiB, startMiB, e.psnr, e.rmse, e.maxAbs, check.ids.onlyA.count, check.ids.onlyB.count);
  } else if (csv) {
    std::printf("%s,%d,%d,%d,%llu,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,%.1f,%.1f,%.2f,%.6g,%.6g,%zu,%zu,%zu\n", name.c_str(), width,
                height, threads, triangles, t.median, t.min, l.median, l.min, ratio, oneThreadMs, scaling, peakMiB, startMiB,
                e.psnr,
                e.rmse, e.maxAbs, check.ids.onlyA.count, check.ids.onlyB.count, check.ids.different.count);
  } else {
    std::printf("%s: %dx%d, %llu triangles, %d thread(s), %d frames after %d warm-up\n", name.c_str(), width, height,
                triangles, threads, frames, warmup);
    std::printf("  Tessera   median %8.2f ms  min %8.2f ms\n", t.median, t.min);
    std::printf("  llvmpipe  median %8.2f ms  min %8.2f ms  (%s, %s)\n", l.median, l.min, gl->rendererName().c_str(),
                gl->glVersion().c_str());
    std::printf("  ratio llvmpipe / Tessera (medians) %.2fx\n", ratio);
    if (oneThreadTiming) {
      std::printf("  Tessera 1 thread median %8.2f ms  scaling 1 -> %d threads %.2fx\n", oneThreadMs, threads, scaling);
    }
    std::printf("  Tessera peak resident size %.0f MiB (VmHWM, before llvmpipe starts; %.0f MiB at start)\n", peakMiB,
                startMiB);
    std::printf("  image difference over %zu pixels covered in both: RMSE %.3g, max abs %.3g, PSNR %.2f dB\n",
                check.color.comparedPixels, e.rmse, e.maxAbs, e.psnr);
    std::printf("  coverage: only Tessera %zu, only llvmpipe %zu (farthest %.4f px from an edge; %zu beyond 1/256 px), "
                "different triangle %zu\n",
                check.ids.onlyA.count, check.ids.onlyB.count, check.maxCoverageEdgeDistance, check.coverageFar,
                check.ids.different.count);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tessera-vs-llvmpipe: %s\n", e.what());
    return 1;
  }
}
