// main.cpp — the `tessera` command: picks the subcommand by its first word and
// hands it the rest (render: scenes/render_command.h; truth, accuracy:
// reference/; diff: compare/; glsl: glsl/), each of which parses its own
// options (through CLI11, cli/command_line.h); answers --help and --version.
// Exit status: 0 success; 1 an input or output error (scene file, mesh,
// image file); 2 a usage error (bad option or value, a repeated option, an
// output naming an input or another output). Every error prints one
// line "tessera: <message>" on stderr.
// `tessera diff` is compare/diff_command.h's, with its own exit statuses.
// Does not: parse any option of a subcommand, or render.
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>
#include <string_view>
#include <vector>

#include "compare/diff_command.h"
#include "glsl/glsl_command.h"
#include "reference/accuracy_command.h"
#include "reference/truth_command.h"
#include "scenes/render_command.h"

namespace {

using namespace tessera;

constexpr std::string_view kUsage =
    "usage: tessera render [SCENE.json] -o OUT [options]\n"
    "       tessera truth [SCENE.json] -o OUT [options]\n"
    "       tessera accuracy SCENE.json --csv OUT.csv [options]\n"
    "       tessera diff A B [options]\n"
    "       tessera glsl SCENE.json -o DIR [--size WxH]\n"
    "       tessera --help | --version\n";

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
  if (command == "diff") {  // compare/diff_command.h
    const std::vector<std::string> diffArgs(args.begin() + 1, args.end());
    return compare::runDiff(diffArgs, std::cout, std::cerr);
  }
  if (command == "glsl") {  // glsl/glsl_command.h
    const std::vector<std::string> glslArgs(args.begin() + 1, args.end());
    return glsl::runGlslCommand(glslArgs, std::cout, std::cerr);
  }
  if (command != "render") {
    std::fprintf(stderr, "tessera: unknown command '%.*s'\n%.*s", int(command.size()), command.data(),
                 int(kUsage.size()), kUsage.data());
    return 2;
  }
  const std::vector<std::string> renderArgs(args.begin() + 1, args.end());
  return scenes::renderCommand(renderArgs, std::cout, std::cerr);  // scenes/render_command.h
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {  // the commands report their own errors; this is a last resort
    std::fprintf(stderr, "tessera: %s\n", e.what());
    return 1;
  } catch (...) {
    std::fprintf(stderr, "tessera: unknown error\n");
    return 1;
  }
}
