#include "scenes/cli_args.h"

#include <charconv>
#include <string>

#include "raster/framebuffer.h"

namespace tessera::scenes {

int parseIntOption(std::string_view option, std::string_view text, int lo, int hi) {
  long long value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (text.empty() || ec != std::errc() || end != text.data() + text.size()) {
    throw UsageError(std::string(option) + ": '" + std::string(text) + "' is not an integer");
  }
  if (value < lo || value > hi) {
    throw UsageError(std::string(option) + ": " + std::string(text) + " is out of range " + std::to_string(lo) +
                     ".." + std::to_string(hi));
  }
  return int(value);
}

std::pair<int, int> parseSizeOption(std::string_view text) {
  const std::size_t x = text.find('x');
  if (x == std::string_view::npos) {
    throw UsageError("--size: '" + std::string(text) + "' is not WIDTHxHEIGHT (for example 1920x1080)");
  }
  return {parseIntOption("--size width", text.substr(0, x), 1, raster::kMaxFramebufferDimension),
          parseIntOption("--size height", text.substr(x + 1), 1, raster::kMaxFramebufferDimension)};
}

}  // namespace tessera::scenes
