// llvmpipe-accuracy — llvmpipe's curve for the accuracy report (issue 8,
// docs/accuracy/): the sweep of `tessera accuracy` (shading path x specular
// model x sphere tessellation) rendered by Mesa's llvmpipe through OSMesa
// with the GLSL shaders `tessera glsl` emits (the same lighting equation),
// and compared with the same ground truth (reference/truth_renderer.h) over
// the pixels covered in both. Rows are appended to the same CSV format as
// `tessera accuracy`, with precision "llvmpipe", so tools/plot_accuracy.py
// draws them as one more curve per path. Timing: K frames after 2 warm-up
// frames into an RGBA8 + 24-bit depth target (what an application would
// use; tessera-vs-llvmpipe does the same), median and minimum, each frame
// the clear, every draw and glFinish; the error from one more frame into
// RGBA32F with primitive IDs. Rows already in the CSV are skipped.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "compare/image_compare.h"
#include "glsl/osmesa_renderer.h"
#include "raster/framebuffer.h"
#include "reference/truth_renderer.h"
#include "scenes/render.h"
#include "scenes/scene_file.h"
#include "scenes/shapes.h"

namespace {

using namespace tessera;
namespace fs = std::filesystem;

constexpr const char* kHelp =
    "usage: llvmpipe-accuracy SCENE.json --csv OUT.csv [--size WxH] [--threads N] [--repeat K]\n"
    "                         [--paths LIST] [--models LIST] [--tessellations LIST]\n"
    "\n"
    "As `tessera accuracy` (same options, same CSV columns), rendering with Mesa llvmpipe\n"
    "(OSMesa, the emitted GLSL 330 shaders, LP_NUM_THREADS = N) instead of Tessera; the\n"
    "rows' precision column is \"llvmpipe\".\n";

// The header of `tessera accuracy`'s CSV (reference/accuracy_command.cpp).
constexpr const char* kCsvHeader =
    "scene,width,height,threads,repeat,path,model,stacks,slices,triangles,precision,ms_median,ms_min,"
    "compared_pixels,rmse,max_abs,psnr_db,share_over_1_255,share_over_8_255,coverage_diff,nonfinite";

int parsePositive(std::string_view option, std::string_view text) {
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size() || value < 1) {
    throw std::invalid_argument(std::string(option) + ": '" + std::string(text) + "' is not a positive integer");
  }
  return value;
}

std::vector<std::string> split(std::string_view text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    out.emplace_back(text.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start));
    if (comma == std::string_view::npos) return out;
    start = comma + 1;
  }
}

shading::ShadingPath pathOf(const std::string& name) {
  if (const auto path = shading::shadingPathNamed(name)) return *path;
  throw std::invalid_argument("--paths: unknown path '" + name + "'");
}

shading::SpecularModel modelOf(const std::string& name) {
  if (const auto model = shading::specularModelNamed(name)) return *model;
  throw std::invalid_argument("--models: unknown model '" + name + "'");
}

// As `tessera accuracy`: the scene lit with `model`, shininess converted.
scenes::Scene withModel(scenes::Scene scene, shading::SpecularModel model) {
  const shading::SpecularModel from = scene.lighting.specularModel;
  scene.lighting.specularModel = model;
  for (scenes::SceneObject& o : scene.objects) {
    o.surface.front.shininess = shading::convertShininess(o.surface.front.shininess, from, model);
    if (o.surface.back) o.surface.back->shininess = shading::convertShininess(o.surface.back->shininess, from, model);
  }
  return scene;
}

compare::Image rgb(const std::vector<float>& rgba, int w, int h) {
  compare::Image img;
  img.width = w;
  img.height = h;
  img.channels = 3;
  img.channelNames = {"R", "G", "B"};
  img.pixels.reserve(img.pixelCount() * 3);
  for (std::size_t i = 0; i < img.pixelCount(); ++i) {
    for (int c = 0; c < 3; ++c) img.pixels.push_back(rgba[i * 4 + std::size_t(c)]);
  }
  return img;
}

std::string formatDouble(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

int run(int argc, char** argv) {
  std::optional<std::string> sceneFile, csvFile;
  int threads = 2, repeat = 5;
  std::optional<std::pair<int, int>> size;
  std::vector<std::string> paths = {"flat_constant", "flat", "gouraud", "phong"}, models = {"phong", "blinn"};
  std::vector<std::pair<int, int>> tessellations = {{8, 16},    {16, 32},   {32, 64},    {64, 128},
                                                    {128, 256}, {256, 512}, {512, 1024}, {1024, 2048}};
  for (int i = 1; i < argc; ++i) {
    const std::string_view arg = argv[i];
    auto value = [&]() -> std::string_view {
      if (i + 1 >= argc) throw std::invalid_argument(std::string(arg) + " needs a value");
      return argv[++i];
    };
    auto pair = [&](std::string_view option, std::string_view text) {
      const std::size_t x = text.find('x');
      if (x == std::string_view::npos) throw std::invalid_argument(std::string(option) + ": not AxB");
      return std::pair<int, int>{parsePositive(option, text.substr(0, x)), parsePositive(option, text.substr(x + 1))};
    };
    if (arg == "-h" || arg == "--help") {
      std::fputs(kHelp, stdout);
      return 0;
    } else if (arg == "--csv") {
      csvFile = std::string(value());
    } else if (arg == "--threads") {
      threads = parsePositive(arg, value());
    } else if (arg == "--repeat") {
      repeat = parsePositive(arg, value());
    } else if (arg == "--size") {
      size = pair(arg, value());
    } else if (arg == "--paths") {
      paths = split(value());
      for (const std::string& p : paths) pathOf(p);
    } else if (arg == "--models") {
      models = split(value());
      for (const std::string& m : models) modelOf(m);
    } else if (arg == "--tessellations") {
      tessellations.clear();
      for (const std::string& t : split(value())) tessellations.push_back(pair(arg, t));
    } else if (!arg.starts_with("-") && !sceneFile) {
      sceneFile = std::string(arg);
    } else {
      throw std::invalid_argument("unexpected argument '" + std::string(arg) + "' (see --help)");
    }
  }
  if (!sceneFile || !csvFile) throw std::invalid_argument("needs SCENE.json and --csv OUT.csv (see --help)");

  // The llvmpipe context first: LP_NUM_THREADS is read when Mesa creates its screen.
  std::string why;
  std::unique_ptr<glsl::OsmesaRenderer> gl = glsl::OsmesaRenderer::create(threads, why);
  if (!gl) {
    std::fprintf(stderr, "llvmpipe-accuracy: %s\n", why.c_str());
    return 1;
  }
  scenes::Scene base = scenes::loadSceneFile(*sceneFile);
  if (size) scenes::setImageSize(base, size->first, size->second);
  const int w = base.image.width, h = base.image.height;
  const std::string sceneName = fs::path(*sceneFile).stem().string();

  std::set<std::string> present;  // keys of rows already in the CSV (everything before triangles, and precision)
  const bool exists = fs::exists(*csvFile) && fs::file_size(*csvFile) > 0;
  if (exists) {
    std::ifstream in(*csvFile);
    std::string line;
    std::getline(in, line);
    if (line != kCsvHeader) throw std::runtime_error(*csvFile + ": not a tessera accuracy CSV (header differs)");
    while (std::getline(in, line)) {
      const std::vector<std::string> f = split(line);
      if (f.size() < 21) continue;
      present.insert(f[0] + ',' + f[1] + ',' + f[2] + ',' + f[3] + ',' + f[4] + ',' + f[5] + ',' + f[6] + ',' + f[7] +
                     ',' + f[8] + ',' + f[10]);
    }
  }
  std::ofstream csv(*csvFile, std::ios::app);
  if (!csv) throw std::runtime_error(*csvFile + ": cannot open for appending");
  if (!exists) csv << kCsvHeader << "\n" << std::flush;

  for (const std::string& model : models) {
    const scenes::Scene lit = withModel(base, modelOf(model));
    raster::Framebuffer truth(w, h, raster::PrimitiveIdPlane::No);
    reference::TruthRenderer(lit).render(truth, threads);
    for (const auto& [stacks, slices] : tessellations) {
      scenes::Scene tessellated = lit;
      for (scenes::SceneObject& o : tessellated.objects) {
        if (auto* sphere = std::get_if<scenes::SphereParams>(&o.shape)) {
          sphere->stacks = stacks;
          sphere->slices = slices;
          o.mesh = scenes::makeSphere(*sphere);
        }
      }
      for (const std::string& path : paths) {
        std::ostringstream key;
        key << sceneName << ',' << w << ',' << h << ',' << threads << ',' << repeat << ',' << path << ',' << model << ','
            << stacks << ',' << slices << ",llvmpipe";
        if (present.count(key.str())) continue;
        scenes::Scene scene = tessellated;
        for (scenes::SceneObject& o : scene.objects) o.surface.path = pathOf(path);
        std::fprintf(stderr, "llvmpipe-accuracy: %s %s %s %dx%d\n", sceneName.c_str(), path.c_str(), model.c_str(),
                     stacks, slices);

        gl->prepare(scene, glsl::OsmesaTarget{.floatColor = false, .depthBits = 24, .primitiveIds = false});
        for (int k = 0; k < 2; ++k) gl->renderFrame();
        std::vector<double> ms;
        for (int k = 0; k < repeat; ++k) {
          const auto start = std::chrono::steady_clock::now();
          gl->renderFrame();  // ends with glFinish
          ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
        }
        gl->setTarget(glsl::OsmesaTarget{.floatColor = true, .depthBits = 32, .primitiveIds = true});
        gl->renderFrame();
        const std::vector<float> color = gl->readColor();
        const std::vector<std::uint32_t> ids = gl->readPrimitiveIds();

        compare::Mask both{w, h, std::vector<std::uint8_t>(std::size_t(w) * std::size_t(h), 0)};
        std::size_t coverageDiff = 0;
        for (int y = 0; y < h; ++y) {
          for (int x = 0; x < w; ++x) {
            const std::size_t i = std::size_t(y) * std::size_t(w) + std::size_t(x);
            const bool r = ids[i] != compare::kNoId, t = reference::truthCovers(truth, x, y);
            coverageDiff += r != t ? 1 : 0;
            both.covered[i] = r && t ? 1 : 0;
          }
        }
        std::vector<float> truthRgba;
        truthRgba.reserve(std::size_t(w) * std::size_t(h) * 4);
        for (const glm::vec4& c : truth.colors()) truthRgba.insert(truthRgba.end(), {c.r, c.g, c.b, c.a});
        const compare::Image a = rgb(truthRgba, w, h), b = rgb(color, w, h);
        const compare::NonFinite nonFinite = compare::findNonFiniteMismatches(a, b, both);
        const double thresholds[] = {1.0 / 255.0, 8.0 / 255.0};
        const compare::ImageStats stats = compare::computeStats(a, b, both, nonFinite, thresholds);
        csv << sceneName << ',' << w << ',' << h << ',' << threads << ',' << repeat << ',' << path << ',' << model << ','
            << stacks << ',' << slices << ',' << scenes::triangleCount(scene) << ",llvmpipe,"
            << formatDouble(scenes::median(ms)) << ',' << formatDouble(*std::min_element(ms.begin(), ms.end())) << ','
            << stats.comparedPixels << ',' << formatDouble(stats.overall.rmse) << ','
            << formatDouble(stats.overall.maxAbs) << ',' << formatDouble(stats.overall.psnr) << ','
            << formatDouble(stats.overThreshold[0].share) << ',' << formatDouble(stats.overThreshold[1].share) << ','
            << coverageDiff << ',' << nonFinite.count << "\n"
            << std::flush;
        if (!csv) throw std::runtime_error(*csvFile + ": write failed");
      }
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "llvmpipe-accuracy: %s\n", e.what());
    return 1;
  }
}
