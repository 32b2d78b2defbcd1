// command_line.h — the conventions every `tessera` subcommand's parser
// shares, on top of CLI11 (Debian's libcli11-dev, header-only): the
// usage-error type (exit status 2) and one parse call that turns CLI11's
// errors into messages naming the option.
//   - "--name value", "--name=value", "-o value" and "-ovalue" are accepted;
//   - a repeated option is an error ("-o/--output is given more than once"),
//     never "the last one wins" (issue 10): which value was meant is unknown;
//   - a flag takes no value ("--srgb=1" is an error);
//   - an unknown option or a surplus positional argument is an error naming it;
//   - -h/--help is an ordinary flag of each command, which prints its own
//     help text, so CLI11's generated help is not used.
// Each command registers its options on a CLI::App (flags through addFlag,
// which applies the rules above) and checks values and required arguments
// itself after parse(), so its messages stay its own.
// Does not: know any command's options, print anything, or exit.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "cli/usage_error.h"

namespace tessera::cli {

// An App for `tessera COMMAND`, with no CLI11 help flag (the command adds
// its own -h/--help) and unknown arguments collected rather than thrown, so
// parse() can name them.
std::unique_ptr<CLI::App> makeApp(std::string_view command);

// A flag (an option without a value) bound to `value`: set to true when given;
// giving it twice or with "=value" is a usage error.
CLI::Option* addFlag(CLI::App& app, const std::string& names, bool& value);

// An option with one value (or, named without a dash, a positional
// argument), stored in `value` when given.
CLI::Option* addValue(CLI::App& app, const std::string& names, std::optional<std::string>& value);

// Parses `args`, the words after the command's name, into the options
// registered on `app`. Throws UsageError naming the option (or the argument)
// and ending "(see tessera COMMAND --help)" for every mistake CLI11 finds.
void parse(CLI::App& app, std::span<const std::string> args);

}  // namespace tessera::cli
