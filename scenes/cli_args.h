// cli_args.h — option values the scene commands (render, truth, accuracy,
// glsl) share: integers in a range and WIDTHxHEIGHT, checked with messages
// naming the option; and the usage-error type (cli/usage_error.h, exit
// status 2) under its scenes name.
#pragma once

#include <string_view>
#include <utility>

#include "cli/usage_error.h"

namespace tessera::scenes {

// A bad command line: exit status 2.
using UsageError = cli::UsageError;

// The whole of `text` as a decimal integer in [lo, hi], or a UsageError
// naming `option`.
int parseIntOption(std::string_view option, std::string_view text, int lo, int hi);

// "WxH" with each side in 1..kMaxFramebufferDimension, or a UsageError naming --size.
std::pair<int, int> parseSizeOption(std::string_view text);

}  // namespace tessera::scenes
