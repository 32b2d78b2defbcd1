// info_command.cpp — `tessera info`: the scene loaded, each object's lighting
// features from shading::prepareLighting (the same call the draw makes, so
// the listed features are the instantiation that will run), counts from the
// meshes, memory from scenes/memory_budget.h.
#include "app/info_command.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/command_line.h"
#include "cli/usage_error.h"
#include "raster/isa.h"
#include "raster/parallel.h"
#include "raster/renderer.h"
#include "scenes/cli_args.h"
#include "scenes/memory_budget.h"
#include "scenes/render.h"
#include "scenes/scene_file.h"
#include "shading/lighting.h"

namespace tessera::app {

namespace {

struct InfoWords {
  std::optional<std::string> scene, size, threads, isa;
  bool json = false, help = false;
};

std::unique_ptr<CLI::App> infoApp(InfoWords& w) {
  auto app = cli::makeApp(
      "info",
      "Says what rendering SCENE.json will do, without rendering it: per object the\n"
      "shading path, the lighting features its draw is compiled with (specular model,\n"
      "attenuation, spot cone, light count, one- or two-sided), triangles, vertices and\n"
      "memory; the instruction set that will run; the run's memory estimate; warnings.",
      "Exit status: 0 success, 1 input error, 2 usage error.");
  cli::required(cli::addValue(*app, "scene", w.scene, "SCENE.json", "the scene file"));
  cli::addValue(*app, "--size", w.size, "WxH", "image size (default: the scene's)");
  cli::addValue(*app, "--threads", w.threads, "N", "worker threads for the estimate, 1..1024 (default: all hardware threads)");
  cli::addValue(*app, "--isa", w.isa, "I", "instruction set: scalar, sse4, avx2, avx512 (default: TESSERA_ISA or the best)");
  cli::addFlag(*app, "--json", w.json, "the report as one JSON object");
  cli::addFlag(*app, "-h,--help", w.help, "show this help");
  return app;
}

}  // namespace

std::string infoHelp() {
  InfoWords words;
  return infoApp(words)->help();
}

int infoCommand(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  using json = nlohmann::ordered_json;
  try {
    InfoWords w;
    cli::parse(*infoApp(w), args);
    if (w.help) {
      out << infoHelp();
      return 0;
    }
    const int threads = w.threads ? scenes::parseIntOption("--threads", *w.threads, 1, raster::kMaxThreads)
                                  : int(std::max(1u, std::thread::hardware_concurrency()));
    if (!w.scene) throw cli::UsageError("missing SCENE.json");
    raster::Isa isa = raster::defaultIsa();
    if (w.isa) {
      try {
        isa = raster::resolveIsa(*w.isa, "--isa");
      } catch (const std::invalid_argument& e) {  // an unknown name, or one this CPU lacks
        throw cli::UsageError(e.what());
      }
    }
    const std::pair<int, int> size = w.size ? scenes::parseSizeOption(*w.size) : std::pair{0, 0};

    scenes::Scene scene = scenes::loadSceneFile(*w.scene);
    if (w.size) scenes::setImageSize(scene, size.first, size.second);

    json report;
    report["scene"] = (*w.scene);
    report["width"] = scene.image.width;
    report["height"] = scene.image.height;
    report["isa"] = std::string(raster::isaName(isa));
    report["threads"] = threads;
    report["lights"] = scene.lighting.lights.size();
    report["specular_model"] = shading::specularModelName(scene.lighting.specularModel);
    json objects = json::array();
    const std::vector<scenes::MeshCounts> counts = scenes::meshCounts(scene);
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      const scenes::SceneObject& object = scene.objects[i];
      // The draw's own call: what it finds here is what it instantiates.
      const shading::PreparedLighting lighting = shading::prepareLighting<float>(
          scene.lighting, scene.camera.eyeFromWorld, object.surface.front, object.surface.back);
      objects.push_back({{"index", i},
                         {"name", object.name},
                         {"shading", shading::shadingPathName(object.surface.path)},
                         {"triangles", counts[i].triangles},
                         {"vertices", counts[i].vertices},
                         {"two_sided", object.surface.back.has_value()},
                         {"features",
                          {{"specular", lighting.features.hasSpecular},
                           {"attenuation", lighting.features.hasAttenuation},
                           {"spot", lighting.features.hasSpot}}},
                         {"memory_bytes", scenes::meshBytes(counts[i]) + scenes::preparedBytes(counts[i])}});
    }
    report["objects"] = objects;
    const scenes::MemoryEstimate m =
        scenes::estimateMemory(counts, {scene.image.width, scene.image.height, threads, raster::kDefaultTileSize,
                                        false, false});
    report["memory"] = {{"meshes", m.meshes},     {"prepared", m.prepared}, {"front_end", m.frontEnd},
                        {"framebuffer", m.framebuffer}, {"scratch", m.scratch}, {"output", m.output},
                        {"process", m.process},   {"total", m.total()}};
    report["warnings"] = scene.warnings;

    if (w.json) {
      out << report.dump(2) << "\n";
      return 0;
    }
    out << (*w.scene) << ": " << scene.image.width << "x" << scene.image.height << ", "
        << scene.objects.size() << " object(s), " << scene.lighting.lights.size() << " light(s), "
        << shading::specularModelName(scene.lighting.specularModel) << " specular; runs on " << raster::isaName(isa)
        << ", " << threads << " thread(s)\n";
    for (const json& o : objects) {
      const json& f = o["features"];
      std::string compiled;
      auto add = [&](bool on, const char* name) { compiled += std::string(compiled.empty() ? "" : ", ") + name + (on ? " on" : " off"); };
      add(f["specular"], "specular");
      add(f["attenuation"], "attenuation");
      add(f["spot"], "spot");
      out << "  object " << o["index"].get<std::size_t>() << " (" << o["name"].get<std::string>()
          << "): " << o["shading"].get<std::string>() << ", " << o["triangles"].get<std::uint64_t>()
          << " triangles, " << o["vertices"].get<std::uint64_t>() << " vertices, "
          << (o["two_sided"].get<bool>() ? "two-sided" : "one-sided") << "; compiled in: " << compiled << "; "
          << scenes::formatBytes(o["memory_bytes"].get<std::uint64_t>()) << "\n";
    }
    out << "memory estimate: " << scenes::formatBytes(m.total()) << " (objects " << scenes::formatBytes(m.objects())
        << ", frame " << scenes::formatBytes(m.frame()) << ", process " << scenes::formatBytes(m.process) << ")\n";
    for (const std::string& warning : scene.warnings) out << "warning: " << warning << "\n";
    return 0;
  } catch (const cli::UsageError& e) {
    err << "tessera info: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "tessera info: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tessera::app
