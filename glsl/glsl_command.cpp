// glsl_command.cpp — option parsing and file output of `tessera glsl`.
#include "glsl/glsl_command.h"

#include <filesystem>
#include <optional>
#include <stdexcept>
#include <vector>

#include "cli/command_line.h"
#include "cli/output_file.h"
#include "glsl/emitter.h"
#include "glsl/geometry_export.h"
#include "scenes/cli_args.h"
#include "scenes/render.h"
#include "scenes/scene_file.h"

namespace tessera::glsl {

namespace {

namespace fs = std::filesystem;

using cli::UsageError;

// The words of a `tessera glsl` command line, before their checks.
struct GlslWords {
  std::optional<std::string> scene, output, size;
};

// The glsl command's options; its help is generated from them (cli/help.h).
std::unique_ptr<CLI::App> glslApp(GlslWords& w, GlslOptions& r) {
  auto app = cli::makeApp(
      "glsl",
      "Writes, per object of SCENE.json, a vertex and a fragment shader implementing\n"
      "Tessera's lighting for that object exactly (its shading path, the features the\n"
      "scene uses, one- or two-sided, Phong or Blinn), in two dialects:\n"
      "  DIR/object<i>.330.vert, .330.frag   GLSL #version 330 core (OpenGL)\n"
      "  DIR/object<i>.450.vert, .450.frag   GLSL #version 450 (Vulkan via glslang:\n"
      "                                      explicit locations, std140 block at set 0, binding 0)\n"
      "and DIR/uniforms.json: the uniform values Tessera computes for each draw (matrices,\n"
      "eye-space lights, material products), the 450 block's std140 offsets, the vertex\n"
      "layout (indexed position+normal; flat paths: 3 vertices per triangle with the face\n"
      "normal, and the centroid for flat_constant), raster state and conventions.\n"
      "DIR/object<i>.bin: the exact vertex (and index) data Tessera draws for the object,\n"
      "little-endian, described in uniforms.json (\"geometry\": buffer views and accessors).\n"
      "DIR is created if missing; existing files of these names are replaced.",
      "Exit status: 0 success, 1 input or output error, 2 usage error.");
  cli::required(cli::addValue(*app, "scene", w.scene, "SCENE.json", "the scene file"));
  cli::required(cli::addValue(*app, "-o,--output", w.output, "DIR", "output directory (required)"));
  cli::addValue(*app, "--size", w.size, "WxH", "image size the projection is built for (default: the scene's)");
  cli::addFlag(*app, "-h,--help", r.help, "show this help");
  return app;
}

}  // namespace

std::string glslHelp() {
  GlslWords words;
  GlslOptions unused;
  return glslApp(words, unused)->help();
}

GlslOptions parseGlslArguments(std::span<const std::string> args) {
  GlslWords w;
  GlslOptions r;
  cli::parse(*glslApp(w, r), args);
  const auto& [scene, output, size] = w;
  if (scene) r.scene = fs::path(*scene);
  if (output) {
    r.output = fs::path(*output);
    if (r.output->empty()) throw UsageError("-o: empty directory name");
  }
  if (size) r.size = scenes::parseSizeOption(*size);
  if (r.help) return r;
  if (!r.scene) throw UsageError("missing SCENE.json");
  if (!r.output) throw UsageError("missing -o DIR (the output directory)");
  return r;
}

int runGlslCommand(std::span<const std::string> args, std::ostream& out, std::ostream& err) {
  try {
    const GlslOptions options = parseGlslArguments(args);
    if (options.help) {
      out << glslHelp();
      return 0;
    }
    const fs::path& scene = *options.scene;
    const fs::path& output = *options.output;
    scenes::Scene loaded = scenes::loadSceneFile(scene);
    for (const std::string& warning : loaded.warnings) err << "tessera glsl: warning: " << warning << "\n";
    if (options.size) scenes::setImageSize(loaded, options.size->first, options.size->second);
    std::vector<GlslProgram> programs;
    try {
      programs = emitScene(loaded);
    } catch (const std::invalid_argument& e) {
      throw scenes::InputError(scene.string(), "lights", e.what());
    }

    std::error_code ec;
    fs::create_directories(output, ec);
    if (ec || !fs::is_directory(output)) {
      err << "tessera glsl: " << output.string() << ": cannot create directory" << (ec ? ": " + ec.message() : "") << "\n";
      return 1;
    }
    // All files staged first, renamed only once all are written.
    std::vector<cli::StagedFile> files;
    auto stage = [&](const std::string& name, const std::string& text) {
      files.emplace_back(output / name);
      files.back().write(text);
    };
    for (const GlslProgram& p : programs) {
      const std::string stem = programStem(p);
      stage(stem + ".330.vert", p.vertex330);
      stage(stem + ".330.frag", p.fragment330);
      stage(stem + ".450.vert", p.vertex450);
      stage(stem + ".450.frag", p.fragment450);
      const scenes::SceneObject& object = loaded.objects[p.object];
      stage(geometryLayout(object, p).uri, geometryBytes(buildVertexData(object, p)));
    }
    // The scene as seen from the output folder, so that the bytes do not
    // depend on how (or from where) the command line spelled the path.
    const std::string sceneReference =
        fs::relative(fs::weakly_canonical(scene), fs::weakly_canonical(output)).generic_string();
    stage("uniforms.json", uniformsJson(loaded, programs, sceneReference));
    for (cli::StagedFile& f : files) f.commit();
    err << "tessera glsl: " << output.string() << ": " << programs.size() << " program(s), " << files.size()
        << " files\n";
    return 0;
  } catch (const UsageError& e) {
    err << "tessera glsl: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    err << "tessera glsl: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace tessera::glsl
