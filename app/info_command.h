// info_command.h — `tessera info SCENE.json [--size WxH] [--threads N]
// [--isa I] [--json]`: what rendering the scene will do, without rendering
// it. Per object its shading path, the lighting features its draw is
// compiled with (specular and its model, attenuation, spot cone; lights;
// one- or two-sided), its triangles and vertices and the memory it holds;
// the instruction set that will run; the whole run's memory estimate; and
// the scene's warnings. "Leave out what a scene does not need" made visible:
// a feature listed as off is not in the code the draw runs.
// Exit status: 0, 1 input error, 2 usage error.
// Does not: render, or prepare the meshes (counts and features only).
#pragma once

#include <ostream>
#include <span>
#include <string>

namespace tessera::app {

// `tessera info --help`, generated from the declared options (cli/help.h).
std::string infoHelp();

// `args` are the words after "info"; the report on `out` (text, or one JSON
// object with --json), messages as "tessera info: ..." on `err`.
int infoCommand(std::span<const std::string> args, std::ostream& out, std::ostream& err);

}  // namespace tessera::app
