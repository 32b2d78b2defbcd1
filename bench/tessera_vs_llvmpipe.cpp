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
// --math fast times Tessera's fast math tier (docs/fast-math.md) instead of
// exact, --math both times the two tiers in the same rounds (exact, then
// fast, then llvmpipe) and compares them at 8 bits. The image difference
// against llvmpipe is always the exact tier's (the reference arithmetic).
// Output: a summary, or one Markdown table row (--markdown) or CSV row (--csv),
// formatted by vs_llvmpipe_report.cpp.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "bench/vs_llvmpipe_report.h"
#include "glsl/cross_check.h"
#include "glsl/osmesa_renderer.h"
#include "raster/framebuffer.h"
#include "raster/renderer.h"
#include "scenes/render.h"
#include "scenes/scene_file.h"
#include "shading/math_tier.h"

namespace {

using namespace tessera;
using bench::MathChoice;
using bench::Timing;

constexpr const char* kHelp =
    "usage: tessera-vs-llvmpipe SCENE.json [--threads N] [--frames K] [--warmup W] [--rounds R] [--size WxH]\n"
    "                           [--math exact|fast|both] [--no-one-thread] [--markdown [--header]]\n"
    "                           [--csv [--header]] [--label TEXT]\n"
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
    "  --math M      Tessera's math tier (docs/fast-math.md): exact (default), fast, or both:\n"
    "                the two tiers timed in the same rounds, with the fast columns beside\n"
    "                the exact ones and the 8-bit pixels where fast differs from exact (count\n"
    "                and largest difference in levels). The image difference against llvmpipe\n"
    "                is the exact tier's in every case.\n"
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

MathChoice parseMath(std::string_view text) {
  if (text == "exact") return MathChoice::Exact;
  if (text == "fast") return MathChoice::Fast;
  if (text == "both") return MathChoice::Both;
  throw std::invalid_argument("--math: '" + std::string(text) + "' is not exact, fast or both");
}

Timing summarize(std::vector<double> ms) {
  Timing t;
  t.median = scenes::median(ms);
  t.min = *std::min_element(ms.begin(), ms.end());
  return t;
}

// The tier of every object, as `tessera render --math` sets it
// (app/render_command.cpp). The tier is read at draw time only
// (shading::drawLitMesh), not by prepareObjects, so the two tiers share
// one scene and its prepared arrays, set before each frame.
void setMath(scenes::Scene& scene, shading::MathTier math) {
  for (scenes::SceneObject& object : scene.objects) object.surface.math = math;
}

// Tessera at `threads` threads in one math tier, into RGBA8 colour as
// llvmpipe's timed frames are (its GL_RGBA8 target below; `tessera render
// -o x.png` draws into the same plane, whose bytes are the PNG's).
struct TesseraSide {
  shading::MathTier math;
  raster::Renderer renderer;
  raster::Framebuffer fb;
  TesseraSide(const scenes::Scene& scene, int threads, shading::MathTier tier)
      : math(tier),
        renderer({.threads = threads}),
        fb(scene.image.width, scene.image.height, raster::PrimitiveIdPlane::No, raster::ColorPlane::Unorm8) {}
  double frame(scenes::Scene& scene) {
    setMath(scene, math);
    return scenes::renderScene(scene, renderer, fb).msFrame;
  }
};

// One tier's renderers (N threads, and 1 thread unless skipped) and the
// frames they timed.
struct TierRun {
  TesseraSide side;
  std::optional<TesseraSide> oneThreadSide;
  std::vector<double> ms, oneThreadMs;

  // Constructs the N-thread renderer and draws its warm-up frames.
  TierRun(scenes::Scene& scene, int threads, shading::MathTier math, int warmup) : side(scene, threads, math) {
    for (int k = 0; k < warmup; ++k) side.frame(scene);
  }
  void startOneThread(scenes::Scene& scene, int warmup) {
    oneThreadSide.emplace(scene, 1, side.math);
    for (int k = 0; k < warmup; ++k) oneThreadSide->frame(scene);
  }
  // This tier's part of a round: one untimed frame (the other renderers'
  // frames evicted its framebuffer and tables from the caches), then
  // `count` timed ones, at N threads and then at 1.
  void round(scenes::Scene& scene, int count) {
    side.frame(scene);
    for (int k = 0; k < count; ++k) ms.push_back(side.frame(scene));
    if (oneThreadSide) {
      oneThreadSide->frame(scene);
      for (int k = 0; k < count; ++k) oneThreadMs.push_back(oneThreadSide->frame(scene));
    }
  }
  bench::TierTimes times(int threads) const {
    bench::TierTimes t{summarize(ms), std::nullopt};
    if (oneThreadSide) t.oneThread = summarize(oneThreadMs);
    if (threads == 1) t.oneThread = t.frames;  // the N-thread run is the 1-thread run
    return t;
  }
};

// Fast against exact in the 8-bit colour plane the timed frames leave (the
// last timed frame of each; the frames are deterministic, so any frame of a
// tier has the same bytes): exactly the pixels of `tessera render -o x.png
// --math fast` against `--math exact` (tools/fast_vs_exact.sh compares those
// files). Every channel, alpha included, as the PNG holds it.
bench::EightBitDifference eightBitDifference(const raster::Framebuffer& fast, const raster::Framebuffer& exact) {
  const std::vector<std::uint32_t>& a = fast.rgba8Pixels();
  const std::vector<std::uint32_t>& b = exact.rgba8Pixels();
  bench::EightBitDifference d;
  d.pixels = a.size();
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (a[i] == b[i]) continue;
    ++d.differing;
    for (int shift = 0; shift < 32; shift += 8) {
      d.maxLevels = std::max(d.maxLevels, std::abs(int((a[i] >> shift) & 0xFFu) - int((b[i] >> shift) & 0xFFu)));
    }
  }
  return d;
}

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
  MathChoice math = MathChoice::Exact;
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
    } else if (arg == "--math") {
      math = parseMath(value());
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
  if (header && markdown) bench::printMarkdownHeader(math);
  if (header && csv) bench::printCsvHeader(math);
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
  // llvmpipe's (its frames allocate nothing once warm); with both tiers, the
  // peak is taken after the first one's, so that it is one renderer's, as
  // with one tier.
  std::optional<TierRun> exact, fast;
  if (math != MathChoice::Fast) exact.emplace(scene, threads, shading::MathTier::Exact, warmup);
  if (math == MathChoice::Fast) fast.emplace(scene, threads, shading::MathTier::Fast, warmup);
  const double peakMiB = statusMiB("VmHWM");
  if (math == MathChoice::Both) fast.emplace(scene, threads, shading::MathTier::Fast, warmup);
  if (oneThread && threads > 1) {
    if (exact) exact->startOneThread(scene, warmup);
    if (fast) fast->startOneThread(scene, warmup);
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
  std::vector<double> llvmpipeMs;
  const int perRound = (frames + rounds - 1) / rounds;
  for (int r = 0; r < rounds; ++r) {
    const int count = std::min(perRound, frames - r * perRound);
    if (count <= 0) break;
    if (exact) exact->round(scene, count);
    if (fast) fast->round(scene, count);
    llvmpipeFrame();
    for (int k = 0; k < count; ++k) llvmpipeMs.push_back(llvmpipeFrame());
  }

  bench::Report report;
  report.math = math;
  if (exact) report.exact = exact->times(threads);
  if (fast) report.fast = fast->times(threads);
  if (exact && fast) report.fastVsExact = eightBitDifference(fast->side.fb, exact->side.fb);

  // The image difference, from one frame of each with primitive IDs; the
  // exact tier's in every case.
  setMath(scene, shading::MathTier::Exact);
  raster::Renderer renderer({.threads = threads});
  raster::Framebuffer fb(width, height, raster::PrimitiveIdPlane::Yes);
  scenes::renderScene(scene, renderer, fb);
  gl->setTarget(glsl::OsmesaTarget{.floatColor = true, .depthBits = 32, .primitiveIds = true});
  gl->renderFrame();
  report.check = glsl::crossCheck(scene, glsl::interleave(fb.colors()), fb.primitiveIds(), gl->readColor(),
                                  gl->readPrimitiveIds(), 1.0 / 256.0);

  report.name = label.value_or(std::filesystem::path(*sceneFile).stem().string());
  report.width = width;
  report.height = height;
  report.threads = threads;
  report.frames = frames;
  report.warmup = warmup;
  report.triangles = scenes::triangleCount(scene);
  report.llvmpipe = summarize(llvmpipeMs);
  report.llvmpipeRenderer = gl->rendererName();
  report.llvmpipeVersion = gl->glVersion();
  report.peakMiB = peakMiB;
  report.startMiB = startMiB;
  if (markdown) {
    bench::printMarkdownRow(report);
  } else if (csv) {
    bench::printCsvRow(report);
  } else {
    bench::printSummary(report);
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
