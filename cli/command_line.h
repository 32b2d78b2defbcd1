// command_line.h — the conventions every `tessera` subcommand's parser
// shares, on top of CLI11 (Debian's libcli11-dev, header-only): the
// usage-error type (exit status 2) and one parse call that turns CLI11's
// errors into messages naming the option.
//   - "--name value", "--name=value", "-o value" and "-ovalue" are accepted;
//   - a repeated option is an error ("-o/--output is given more than once"),
//     never "the last one wins" (issue 10): which value was meant is unknown;
//   - a flag takes no value ("--srgb=1" is an error);
//   - an unknown option or a surplus positional argument is an error naming it;
//   - -h/--help is an ordinary flag of each command (so giving it twice is an
//     error like any other); the command then prints app.help(), the text
//     cli/help.h generates from the declared options and their descriptions.
// Each command registers its options on a CLI::App (through addFlag and
// addValue, each with its description, or CLI11's own calls plus a
// type_name and a description) and checks values and required arguments
// itself after parse(), so its messages stay its own.
// Does not: know any command's options, print anything, or exit.
#pragma once

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <CLI/CLI.hpp>

#include "cli/help.h"
#include "cli/usage_error.h"

namespace tessera::cli {

// An App for `tessera COMMAND`, with no CLI11 help flag (the command adds
// its own -h/--help), unknown arguments collected rather than thrown, so
// parse() can name them, and help.h's formatter. `description` follows the
// usage line of the help, `footer` ends it.
std::unique_ptr<CLI::App> makeApp(std::string_view command, std::string description = {}, std::string footer = {});

// A flag (an option without a value) bound to `value`: set to true when given;
// giving it twice or with "=value" is a usage error.
CLI::Option* addFlag(CLI::App& app, const std::string& names, bool& value, const std::string& description);

// An option with one value called `valueName` in the help ("OUT", "N"), or,
// named without a dash, a positional argument (its help name is
// `valueName`), stored in `value` when given.
CLI::Option* addValue(CLI::App& app, const std::string& names, std::optional<std::string>& value,
                      const std::string& valueName, const std::string& description);

// Parses `args`, the words after the command's name, into the options
// registered on `app`. Throws UsageError naming the option (or the argument)
// and ending "(see tessera COMMAND --help)" for every mistake CLI11 finds.
void parse(CLI::App& app, std::span<const std::string> args);

}  // namespace tessera::cli
