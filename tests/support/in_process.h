// in_process.h — runs a command's entry function, (args, out, err) -> exit
// status (reference::runAccuracyCommand, glsl::runGlslCommand, ...), in this
// process: its exit status and what it printed on each stream.
#pragma once

#include <sstream>
#include <string>
#include <vector>

namespace tessera::testing {

struct CommandResult {
  int status;
  std::string out, err;
};

template <class Command>
CommandResult runInProcess(Command command, const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int status = command(args, out, err);
  return {status, out.str(), err.str()};
}

}  // namespace tessera::testing
