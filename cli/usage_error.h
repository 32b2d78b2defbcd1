// usage_error.h — a bad command line, for every `tessera` subcommand: the
// commands report it with exit status 2 (compare's `tessera diff` too).
// Kept apart from command_line.h so that code that only throws or catches it
// does not compile CLI11.
#pragma once

#include <stdexcept>

namespace tessera::cli {

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace tessera::cli
