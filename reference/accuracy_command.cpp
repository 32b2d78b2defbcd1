// accuracy_command.cpp — `tessera accuracy`; see accuracy_command.h.
#include "reference/accuracy_command.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "cli/command_line.h"
#include "cli/output_file.h"
#include "compare/image_compare.h"
#include "raster/framebuffer.h"
#include "raster/parallel.h"
#include "raster/renderer.h"
#include "reference/truth_renderer.h"
#include "scenes/cli_args.h"
#include "scenes/render.h"
#include "scenes/scene_file.h"
#include "scenes/shapes.h"
#include "shading/lit_draw.h"

namespace tessera::reference {
namespace {

namespace fs = std::filesystem;

using scenes::UsageError;

std::vector<std::string> splitList(std::string_view text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t comma = text.find(',', start);
    const std::size_t end = comma == std::string_view::npos ? text.size() : comma;
    out.emplace_back(text.substr(start, end - start));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

std::vector<std::string> parseChoices(std::string_view option, std::string_view text,
                                      const std::set<std::string>& allowed) {
  std::vector<std::string> out = splitList(text);
  for (const std::string& s : out) {
    if (!allowed.count(s)) throw UsageError(std::string(option) + ": '" + s + "' is not one of the choices");
  }
  return out;
}

Tessellation parseTessellation(std::string_view option, std::string_view text) {
  const std::size_t x = text.find('x');
  if (x == std::string_view::npos) throw UsageError(std::string(option) + ": '" + std::string(text) + "' is not STACKSxSLICES");
  return {scenes::parseIntOption(option, text.substr(0, x), 2, scenes::kMaxShapeSegments),
          scenes::parseIntOption(option, text.substr(x + 1), 3, scenes::kMaxShapeSegments)};
}

// The words of a `tessera accuracy` command line, before their checks.
struct AccuracyWords {
  std::optional<std::string> scene, csv, markdown, size, threads, repeat, paths, models, tessellations, precisions,
      heatMap;
};

// The accuracy command's options; its help is generated from them (cli/help.h).
std::unique_ptr<CLI::App> accuracyApp(AccuracyWords& w, AccuracyOptions& r) {
  auto app = cli::makeApp("accuracy",
                          "For every shading path x specular model x sphere tessellation x precision,\n"
                          "renders SCENE.json with the rasterizer and compares it with `tessera truth`\n"
                          "over the pixels covered in both: RMSE, max abs, PSNR (peak 1) over R,G,B,\n"
                          "the share of pixels off by more than 1/255 and 8/255 in some channel, the\n"
                          "pixels whose coverage differs, and the median frame time.",
                          "Exit status: 0 success, 1 input or output error, 2 usage error.");
  cli::required(cli::addValue(*app, "scene", w.scene, "SCENE.json", "the scene file (procedural shapes only)"));
  cli::required(cli::addValue(*app, "--csv", w.csv, "OUT.csv",
                              "rows are added as they are measured (the whole file is\n"
                              "rewritten to a temporary and renamed over it each time);\n"
                              "rows already in it (same case, size, threads, repeat)\n"
                              "are skipped"));
  cli::addValue(*app, "--markdown", w.markdown, "OUT.md", "the table of every row of the CSV, written at the end");
  cli::addValue(*app, "--size", w.size, "WxH", "image size (default: the scene's)");
  cli::addValue(*app, "--threads", w.threads, "N", "render threads, 1..1024 (default: all hardware threads)");
  cli::addValue(*app, "--repeat", w.repeat, "K", "frames per case, 1..1000 (default 5); the median is reported");
  cli::addValue(*app, "--paths", w.paths, "LIST", "comma list of flat_constant,flat,gouraud,phong (default all)");
  cli::addValue(*app, "--models", w.models, "LIST",
                "comma list of phong,blinn (default both); the scene's\n"
                "shininess is converted for the other model (x4 / /4)");
  cli::addValue(*app, "--tessellations", w.tessellations, "LIST",
                "comma list of STACKSxSLICES (default 8x16,16x32,...,1024x2048)");
  cli::addValue(*app, "--precisions", w.precisions, "LIST",
                "comma list of float,fast,double (default float,double);\n"
                "fast: float with `tessera render --math fast`");
  cli::addValue(*app, "--heat-map", w.heatMap, "CASE=FILE",
                "also write the per-pixel error of CASE\n"
                "(PATH,MODEL,STACKSxSLICES,PRECISION) to FILE: a text line\n"
                "'width height' and then width*height little-endian float32,\n"
                "row 0 at the top: max abs error over R,G,B where both cover,\n"
                "-1 where the coverage differs, -2 where neither covers");
  cli::addFlag(*app, "-h,--help", r.help, "show this help");
  return app;
}

}  // namespace

AccuracyOptions parseAccuracyArguments(std::span<const std::string> args) {
  AccuracyWords w;
  AccuracyOptions r;
  cli::parse(*accuracyApp(w, r), args);
  const auto& [scene, csv, markdown, size, threads, repeat, paths, models, tessellations, precisions, heatMap] = w;

  if (scene) r.scene = fs::path(*scene);
  if (csv) r.csv = fs::path(*csv);
  if (markdown) r.markdown = fs::path(*markdown);
  if (size) r.size = scenes::parseSizeOption(*size);
  if (threads) r.threads = scenes::parseIntOption("--threads", *threads, 1, raster::kMaxThreads);
  if (repeat) r.repeat = scenes::parseIntOption("--repeat", *repeat, 1, 1000);
  if (paths) r.paths = parseChoices("--paths", *paths, {"flat_constant", "flat", "gouraud", "phong"});
  if (models) r.models = parseChoices("--models", *models, {"phong", "blinn"});
  if (precisions) r.precisions = parseChoices("--precisions", *precisions, {"float", "fast", "double"});
  if (tessellations) {
    r.tessellations.clear();
    for (const std::string& t : splitList(*tessellations)) r.tessellations.push_back(parseTessellation("--tessellations", t));
  }
  if (heatMap) {
    const std::string& text = *heatMap;
    const std::size_t eq = text.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == text.size()) {
      throw UsageError("--heat-map: '" + text + "' is not PATH,MODEL,STACKSxSLICES,PRECISION=FILE");
    }
    r.heatCase = text.substr(0, eq);
    r.heatFile = fs::path(text.substr(eq + 1));
  }
  if (r.help) return r;
  if (!r.scene) throw UsageError("missing SCENE.json");
  if (!r.csv) throw UsageError("missing --csv OUT.csv");
  // No output may overwrite the scene file or another output.
  std::vector<cli::PathRole> outputs{{"--csv", *r.csv}};
  if (r.markdown) outputs.push_back({"--markdown", *r.markdown});
  if (r.heatFile) outputs.push_back({"--heat-map", *r.heatFile});
  const cli::PathRole inputs[] = {{"the scene file", *r.scene}};
  if (auto conflict = cli::findPathConflict(outputs, inputs)) throw UsageError(*conflict);
  return r;
}

namespace {

// Names parseChoices has checked against the lists above.
shading::ShadingPath pathOf(const std::string& name) { return shading::shadingPathNamed(name).value(); }

shading::SpecularModel modelOf(const std::string& name) { return shading::specularModelNamed(name).value(); }

// The scene lit with `model`; a shininess tuned for the scene's own model is
// converted for the other one (so the highlight keeps about its size).
scenes::Scene withModel(scenes::Scene scene, shading::SpecularModel model) {
  const shading::SpecularModel from = scene.lighting.specularModel;
  scene.lighting.specularModel = model;
  for (scenes::SceneObject& o : scene.objects) {
    o.surface.front.shininess = shading::convertShininess(o.surface.front.shininess, from, model);
    if (o.surface.back) o.surface.back->shininess = shading::convertShininess(o.surface.back->shininess, from, model);
  }
  return scene;
}

const char* kCsvHeader =
    "scene,width,height,threads,repeat,path,model,stacks,slices,triangles,precision,ms_median,ms_min,"
    "compared_pixels,rmse,max_abs,psnr_db,share_over_1_255,share_over_8_255,coverage_diff,nonfinite";

// The key a row is resumed by: everything before the measurements.
std::string rowKey(const std::string& scene, int w, int h, int threads, int repeat, const std::string& path,
                   const std::string& model, Tessellation t, const std::string& precision) {
  std::ostringstream s;
  s << scene << ',' << w << ',' << h << ',' << threads << ',' << repeat << ',' << path << ',' << model << ','
    << t.stacks << ',' << t.slices << ',' << precision;
  return s.str();
}

std::vector<std::string> splitCsv(const std::string& line) { return splitList(line); }

std::string keyOfCsvRow(const std::vector<std::string>& f) {
  // scene,width,height,threads,repeat,path,model,stacks,slices,(triangles),precision
  return f[0] + ',' + f[1] + ',' + f[2] + ',' + f[3] + ',' + f[4] + ',' + f[5] + ',' + f[6] + ',' + f[7] + ',' +
         f[8] + ',' + f[10];
}

compare::Image rgbImage(const raster::Framebuffer& fb) {
  compare::Image img;
  img.width = fb.width();
  img.height = fb.height();
  img.channels = 3;
  img.channelNames = {"R", "G", "B"};
  img.pixels.reserve(img.pixelCount() * 3);
  for (const glm::vec4& c : fb.colors()) {
    img.pixels.push_back(c.r);
    img.pixels.push_back(c.g);
    img.pixels.push_back(c.b);
  }
  return img;
}

struct Measurement {
  double msMedian = 0, msMin = 0;
  std::size_t compared = 0;
  double rmse = 0, maxAbs = 0, psnr = 0, over1 = 0, over8 = 0;
  std::size_t coverageDiff = 0, nonFinite = 0;
};

std::string formatDouble(double v, int digits) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

// The markdown table of every row of `csvText` (a whole CSV, header first).
std::string markdownTable(const std::string& csvText) {
  std::istringstream in(csvText);
  std::string line;
  std::getline(in, line);
  std::ostringstream out;
  out << "| scene | size | threads | path | model | tessellation | triangles | precision | ms (median) | RMSE | "
         "max abs | PSNR dB | > 1/255 | > 8/255 | coverage diff |\n";
  out << "|---|---|---|---|---|---|---:|---|---:|---:|---:|---:|---:|---:|---:|\n";
  while (std::getline(in, line)) {
    const std::vector<std::string> f = splitCsv(line);
    if (f.size() < 21) continue;
    auto pct = [](const std::string& s) { return formatDouble(100.0 * std::stod(s), 3) + "%"; };
    out << "| " << f[0] << " | " << f[1] << "x" << f[2] << " | " << f[3] << " | " << f[5] << " | " << f[6] << " | "
        << f[7] << "x" << f[8] << " | " << f[9] << " | " << f[10] << " | " << formatDouble(std::stod(f[11]), 4)
        << " | " << formatDouble(std::stod(f[14]), 3) << " | " << formatDouble(std::stod(f[15]), 3) << " | "
        << (f[16] == "inf" ? std::string("inf") : formatDouble(std::stod(f[16]), 4)) << " | " << pct(f[17]) << " | "
        << pct(f[18]) << " | " << f[19] << " |\n";
  }
  return out.str();
}

void progress(std::ostream& err, std::size_t done, std::size_t total, double elapsedS, const std::string& what) {
  constexpr int kWidth = 30;
  const int filled = total ? int(double(done) / double(total) * kWidth) : kWidth;
  std::string bar(std::size_t(filled), '#');
  bar.resize(kWidth, '.');
  char line[256];
  std::snprintf(line, sizeof line, "\r[%s] %zu/%zu %6.0fs  %-44s", bar.c_str(), done, total, elapsedS, what.c_str());
  err << line << std::flush;
}

int run(const AccuracyOptions& args, std::ostream& err) {
  scenes::Scene base = scenes::loadSceneFile(*args.scene);
  for (const std::string& warning : base.warnings) err << "tessera accuracy: warning: " << warning << "\n";
  if (args.size) scenes::setImageSize(base, args.size->first, args.size->second);
  const int w = base.image.width, h = base.image.height;
  const std::string sceneName = args.scene->stem().string();

  raster::Renderer renderer(raster::RenderOptions{args.threads, raster::kDefaultTileSize});
  const int threads = renderer.threads();

  // Every file is staged (cli/output_file.h), as `tessera render` writes
  // its outputs. The CSV is the sweep's log: after each measured row the
  // whole file (the rows before and the new one, csvText) is written to a
  // temporary and renamed over it, so it is never half-written and an
  // interrupted sweep keeps every row it measured. The heat map and the
  // markdown table are renamed into place at the end, once both are written.
  // Constructing a StagedFile checks its directory: now, before the sweep.
  std::string csvText = std::string(kCsvHeader) + "\n";
  std::set<std::string> present;  // the rows already measured
  std::error_code ec;
  if (fs::exists(*args.csv, ec) && fs::file_size(*args.csv, ec) > 0) {
    std::ifstream in(*args.csv, std::ios::binary);
    std::ostringstream whole;
    whole << in.rdbuf();
    if (!in || ec) throw cli::FileError(*args.csv, "cannot read");
    csvText = whole.str();
    if (!csvText.ends_with('\n')) csvText += '\n';
    std::istringstream lines(csvText);
    std::string line;
    std::getline(lines, line);
    if (line != kCsvHeader) throw cli::FileError(*args.csv, "not a tessera accuracy CSV (header differs)");
    while (std::getline(lines, line)) {
      const std::vector<std::string> f = splitCsv(line);
      if (f.size() >= 21) present.insert(keyOfCsvRow(f));
    }
  }
  (void)cli::StagedFile(*args.csv);
  std::optional<cli::StagedFile> heatFile, markdownFile;
  if (args.heatFile) heatFile.emplace(*args.heatFile);
  if (args.markdown) markdownFile.emplace(*args.markdown);

  struct Case {
    Tessellation t;
    std::string model, path, precision;
  };
  std::vector<Case> todo;
  bool heatPending = false;
  for (const Tessellation& t : args.tessellations) {
    for (const std::string& model : args.models) {
      for (const std::string& path : args.paths) {
        for (const std::string& precision : args.precisions) {
          const std::string name = path + "," + model + "," + std::to_string(t.stacks) + "x" +
                                   std::to_string(t.slices) + "," + precision;
          const bool heat = args.heatCase && *args.heatCase == name;
          heatPending = heatPending || heat;
          if (heat || !present.count(rowKey(sceneName, w, h, threads, args.repeat, path, model, t, precision))) {
            todo.push_back({t, model, path, precision});
          }
        }
      }
    }
  }
  if (args.heatCase && !heatPending) throw UsageError("--heat-map: '" + *args.heatCase + "' is not one of the swept cases");

  // The truth per specular model (independent of tessellation and path).
  std::map<std::string, raster::Framebuffer> truths;
  for (const std::string& model : args.models) {
    const scenes::Scene scene = withModel(base, modelOf(model));
    const TruthRenderer truth(scene);
    raster::Framebuffer fb(w, h, raster::PrimitiveIdPlane::No);
    truth.render(fb, args.threads);
    truths.emplace(model, std::move(fb));
  }

  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  std::optional<Tessellation> meshOf;
  scenes::Scene tessellated = base;
  for (std::size_t k = 0; k < todo.size(); ++k) {
    const Case& c = todo[k];
    const std::string label = c.path + " " + c.model + " " + std::to_string(c.t.stacks) + "x" +
                              std::to_string(c.t.slices) + " " + c.precision;
    progress(err, k, todo.size(), elapsed(), label);
    if (!meshOf || meshOf->stacks != c.t.stacks || meshOf->slices != c.t.slices) {
      tessellated = base;
      for (scenes::SceneObject& o : tessellated.objects) {
        if (auto* sphere = std::get_if<scenes::SphereParams>(&o.shape)) {
          sphere->stacks = c.t.stacks;
          sphere->slices = c.t.slices;
          o.mesh = scenes::makeSphere(*sphere);
        }
      }
      meshOf = c.t;
    }
    scenes::Scene scene = withModel(tessellated, modelOf(c.model));
    for (scenes::SceneObject& o : scene.objects) {
      o.surface.path = pathOf(c.path);
      o.surface.precision = c.precision == "double" ? shading::Precision::Double : shading::Precision::Float;
      o.surface.math = c.precision == "fast" ? shading::MathTier::Fast : shading::MathTier::Exact;
    }

    // Timing: as `tessera render --repeat K` without primitive IDs.
    raster::Framebuffer timed(w, h, raster::PrimitiveIdPlane::No);
    std::vector<scenes::RenderResult> frames;
    for (int r = 0; r < args.repeat; ++r) frames.push_back(scenes::renderScene(scene, renderer, timed));
    const scenes::FrameSummary summary = scenes::summarizeFrames(frames);

    // Error: one more frame with primitive IDs for the coverage.
    raster::Framebuffer fb(w, h, raster::PrimitiveIdPlane::Yes);
    scenes::renderScene(scene, renderer, fb);
    const raster::Framebuffer& truth = truths.at(c.model);
    compare::Mask both{w, h, std::vector<std::uint8_t>(std::size_t(w) * std::size_t(h), 0)};
    Measurement m;
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const bool r = fb.primitiveId(x, y) != raster::kNoPrimitive;
        const bool t = truthCovers(truth, x, y);
        if (r != t) ++m.coverageDiff;
        both.covered[std::size_t(y) * std::size_t(w) + std::size_t(x)] = r && t ? 1 : 0;
      }
    }
    const compare::Image a = rgbImage(truth), b = rgbImage(fb);
    const compare::NonFinite nonFinite = compare::findNonFiniteMismatches(a, b, both);
    const double thresholds[] = {1.0 / 255.0, 8.0 / 255.0};
    const compare::ImageStats stats = compare::computeStats(a, b, both, nonFinite, thresholds);
    m.msMedian = summary.msMedian;
    m.msMin = summary.msMin;
    m.compared = stats.comparedPixels;
    m.rmse = stats.overall.rmse;
    m.maxAbs = stats.overall.maxAbs;
    m.psnr = stats.overall.psnr;
    m.over1 = stats.overThreshold[0].share;
    m.over8 = stats.overThreshold[1].share;
    m.nonFinite = nonFinite.count;

    const std::string name = c.path + "," + c.model + "," + std::to_string(c.t.stacks) + "x" +
                             std::to_string(c.t.slices) + "," + c.precision;
    if (heatFile && *args.heatCase == name) {
      std::string heat = std::to_string(w) + " " + std::to_string(h) + "\n";
      heat.reserve(heat.size() + std::size_t(w) * std::size_t(h) * sizeof(float));
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          const bool r = fb.primitiveId(x, y) != raster::kNoPrimitive;
          const bool t = truthCovers(truth, x, y);
          float e = -2.0f;
          if (r != t) {
            e = -1.0f;
          } else if (r) {
            const glm::vec4 d = glm::abs(fb.color(x, y) - truth.color(x, y));
            e = std::max(d.r, std::max(d.g, d.b));
          }
          char bytes[sizeof e];  // the host's order: little-endian on every target Tessera builds for
          std::memcpy(bytes, &e, sizeof e);
          heat.append(bytes, sizeof e);
        }
      }
      heatFile->write(heat);
    }
    const std::string key = rowKey(sceneName, w, h, threads, args.repeat, c.path, c.model, c.t, c.precision);
    if (present.count(key)) continue;  // measured before; only the heat map was wanted
    std::ostringstream row;
    row << sceneName << ',' << w << ',' << h << ',' << threads << ',' << args.repeat << ',' << c.path << ','
        << c.model << ',' << c.t.stacks << ',' << c.t.slices << ',' << scenes::triangleCount(scene) << ','
        << c.precision << ',' << formatDouble(m.msMedian, 6) << ',' << formatDouble(m.msMin, 6) << ',' << m.compared
        << ',' << formatDouble(m.rmse, 6) << ',' << formatDouble(m.maxAbs, 6) << ',' << formatDouble(m.psnr, 6)
        << ',' << formatDouble(m.over1, 6) << ',' << formatDouble(m.over8, 6) << ',' << m.coverageDiff << ','
        << m.nonFinite;
    csvText += row.str() + "\n";
    cli::StagedFile csv(*args.csv);
    csv.write(csvText);
    csv.commit();
    present.insert(key);
  }
  progress(err, todo.size(), todo.size(), elapsed(), "done");
  err << "\n";
  if (markdownFile) markdownFile->write(markdownTable(csvText));
  if (heatFile) heatFile->commit();
  if (markdownFile) markdownFile->commit();
  char line[256];
  std::snprintf(line, sizeof line, "tessera: %s: %zu case(s) measured at %dx%d, %d thread(s), %d frame(s) each\n",
                args.csv->string().c_str(), todo.size(), w, h, threads, args.repeat);
  err << line;
  return 0;
}

}  // namespace

std::string accuracyHelp() {
  AccuracyWords words;
  AccuracyOptions unused;
  return accuracyApp(words, unused)->help();
}

int runAccuracyCommand(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  try {
    const AccuracyOptions parsed = parseAccuracyArguments(args);
    if (parsed.help) {
      out << accuracyHelp();
      return 0;
    }
    return run(parsed, err);
  } catch (const UsageError& e) {
    err << "tessera: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "tessera: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tessera::reference
