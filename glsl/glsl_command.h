// glsl_command.h — `tessera glsl SCENE.json -o DIR [--size WxH]`: writes the
// emitted shaders of every object (DIR/object<i>.{330,450}.{vert,frag}) and
// DIR/uniforms.json (glsl/emitter.h). Output is a function of the scene and
// options only: the same scene gives the same bytes.
// Exit status: 0 written, 1 input or output error, 2 usage error.
// Does not: compile or run the shaders.
#pragma once

#include <ostream>
#include <span>
#include <string>

namespace tessera::glsl {

int runGlslCommand(std::span<const std::string> args, std::ostream& out, std::ostream& err);

}  // namespace tessera::glsl
