// export_command.h — `tessera suite COMMAND ...`, of which this slice has
// `export`: `tessera suite export DIR [--size WxH] [--generate N] [--seed S]
// [--include-tests REGEX]... [--threads N] [--isa I]` (suite/export.h).
// Exit status: 0 written; 1 an input or output error; 2 a usage error
// (a bad option or value, no test selected, an existing DIR, an unknown
// suite command).
// Does not: run candidates (the runner slice: suite run/list/verify/merge).
#pragma once

#include <ostream>
#include <span>
#include <string>

#include "suite/export.h"

namespace tessera::suite {

// What `tessera suite export` was asked for.
struct ExportCommandOptions {
  ExportOptions exportOptions;
  bool help = false;
};

// Parses the words after "export"; throws cli::UsageError naming the option.
ExportCommandOptions parseExportArguments(std::span<const std::string> args);

// `tessera suite export --help`, generated from the declared options.
std::string exportHelp();

// `tessera suite --help`: its commands, then export's help.
std::string suiteHelp();

// `args` are the words after "suite": the first is the suite command.
// Messages as "tessera suite: ..." on `err`; help and "manifest sha256 HEX" on `out`.
int runSuiteCommand(std::span<const std::string> args, std::ostream& out, std::ostream& err);

}  // namespace tessera::suite
