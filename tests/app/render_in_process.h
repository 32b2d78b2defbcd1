// render_in_process.h — `tessera render` in this process, for the tests of
// render_command_test.cpp and render_outputs_test.cpp: renderCommand's exit
// status and what it printed, the usage error parseRenderArguments throws,
// and a file's path in a test's directory.
#pragma once

#include <string>
#include <vector>

#include "app/render_command.h"
#include "cli/usage_error.h"
#include "tests/support/in_process.h"
#include "tests/support/temp_dir.h"

namespace tessera::app::render_in_process {

struct Result {
  int exitCode;
  std::string out, err;
};

// `tessera render ARGS...` in this process.
inline Result render(const std::vector<std::string>& args) {
  const tessera::testing::CommandResult r = tessera::testing::runInProcess(renderCommand, args);
  return {r.status, r.out, r.err};
}

// The UsageError message parseRenderArguments throws for `args`, or "" when
// it accepts them.
inline std::string usageError(const std::vector<std::string>& args) {
  try {
    parseRenderArguments(args);
  } catch (const cli::UsageError& e) {
    return e.what();
  }
  return "";
}

// The path of `name` in `dir`, as a command-line word.
inline std::string in(const tessera::testing::TempDir& dir, const std::string& name) {
  return (dir.path() / name).string();
}

}  // namespace tessera::app::render_in_process
