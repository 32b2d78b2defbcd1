// cli_args.h — the pieces of command-line parsing every `tessera`
// subcommand shares: the usage-error type (exit status 2) and the integer
// and WIDTHxHEIGHT option values.
#pragma once

#include <stdexcept>
#include <string_view>
#include <utility>

namespace tessera::scenes {

// A bad command line: exit status 2.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The whole of `text` as a decimal integer in [lo, hi], or a UsageError
// naming `option`.
int parseIntOption(std::string_view option, std::string_view text, int lo, int hi);

// "WxH" with each side in 1..kMaxFramebufferDimension, or a UsageError naming --size.
std::pair<int, int> parseSizeOption(std::string_view text);

}  // namespace tessera::scenes
