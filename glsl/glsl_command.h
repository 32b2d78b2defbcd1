// glsl_command.h — `tessera glsl SCENE.json -o DIR [--size WxH]`: writes the
// emitted shaders of every object (DIR/object<i>.{330,450}.{vert,frag}) and
// DIR/uniforms.json (glsl/emitter.h). Output is a function of the scene and
// options only: the same scene gives the same bytes.
// Exit status: 0 written, 1 input or output error, 2 usage error.
// Does not: compile or run the shaders.
#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <utility>

namespace tessera::glsl {

// What `tessera glsl` was asked for; unset optionals were not given.
struct GlslOptions {
  std::optional<std::filesystem::path> scene;   // required unless help
  std::optional<std::filesystem::path> output;  // -o DIR; required unless help
  std::optional<std::pair<int, int>> size;
  bool help = false;
};

// Parses the words after "glsl"; throws cli::UsageError naming the option.
GlslOptions parseGlslArguments(std::span<const std::string> args);

// `tessera glsl --help`, generated from the declared options (cli/help.h).
std::string glslHelp();

// `args` are the words after "glsl". Returns 0, 1 (input or output error) or
// 2 (usage error); messages as "tessera glsl: ..." on `err`, the help on `out`.
int runGlslCommand(std::span<const std::string> args, std::ostream& out, std::ostream& err);

}  // namespace tessera::glsl
