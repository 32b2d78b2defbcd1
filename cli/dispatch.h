// dispatch.h — `tessera COMMAND ARGS...`: the top level of the command line,
// through CLI11. The top-level App declares -h/--help and --version and one
// CLI11 subcommand per command, so `tessera --help` is generated (help.h)
// from the commands as registered: each with its summary and its usage line
// (the first line of its own help, itself generated from its options).
// CLI11 parses the words up to and including the first word that is not an
// option (the command's name); every word after it goes to the command
// verbatim, which parses them with its own App (its "--", its -h/--help and
// its usage errors stay its own).
// Exit status: the command's; 0 for --help and --version; 2 for a usage
// error of the top level (no command, an unknown command or option), printed
// as one line "tessera: message (see tessera --help)".
// Does not: know any command (main.cpp lists them), or parse their options.
#pragma once

#include <functional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>

namespace tessera::cli {

// One command of `tessera`.
struct Subcommand {
  std::string name;     // "render"
  std::string summary;  // one line for `tessera --help`
  // Its whole help (`tessera NAME --help`); the first line is its usage line.
  std::function<std::string()> help;
  // Runs it on the words after its name; returns its exit status.
  std::function<int(std::span<const std::string> args, std::ostream& out, std::ostream& err)> run;
};

// Runs `tessera ARGS...` (the words after the program name): help and the
// version ("tessera VERSION") go to `out`, a usage error to `err`; returns
// the exit status. `help` and `version` are also accepted as commands (the
// hand-written dispatch before this one took them).
int dispatch(std::string_view description, std::string_view version, std::span<const Subcommand> commands,
             std::span<const std::string> args, std::ostream& out, std::ostream& err);

}  // namespace tessera::cli
