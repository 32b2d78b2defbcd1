// image_files.h — a runner's Frame written as `tessera render` writes it:
// colour (clamped; .png 8-bit or float .exr/.tif), depth (channel "Z") and
// primitive IDs (channel "id"), rows top to bottom.
//
// Does not: leave a half-written output. Every file is encoded in memory,
// written beside its destination under a temporary name and renamed into
// place only once all of them are on disk.
#pragma once

#include <cstdint>
#include <vector>

#include "runner.h"

namespace runner {

// What a runner reads back: rows top to bottom (row 0 is the image's top),
// tightly packed.
struct Frame {
  std::uint32_t width = 0, height = 0;
  std::vector<float> rgba;        // as the shaders wrote it: writeImages clamps
  std::vector<float> depth;       // window depth
  std::vector<std::uint32_t> ids; // primitive IDs (empty: not drawn; --primitive-ids is then refused)
};

// The framebuffer's clamp: [0, 1], NaN to 0 (a UNORM target's; a float
// target, as the runners draw to, does not clamp by itself).
float clampUnit(float c);

// Writes options.color (and .depth, .ids when named). Clamps frame.rgba.
void writeImages(const Options& options, Frame& frame);

}  // namespace runner
