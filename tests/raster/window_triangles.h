// window_triangles.h — what the setup and fill-rule tests (setup_test.cpp,
// fill_rule_test.cpp) share: one triangle given in window coordinates drawn
// alone, and its reference coverage; masks from a hand-written predicate;
// and sub-pixel fractions that keep positions off rounding ties.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <vector>

#include <glm/vec2.hpp>

#include "raster/renderer.h"
#include "tests/support/raster_harness.h"
#include "tests/support/reference_raster.h"
#include "tests/support/test_shaders.h"

namespace tessera::testing {

// Draws one window-space triangle alone and returns its coverage mask.
inline std::vector<std::uint8_t> renderAlone(raster::Renderer& renderer, int width, int height,
                                             const glm::dvec2 (&win)[3]) {
  raster::Framebuffer fb(width, height);
  const std::vector<AttrVertex<1>> vertices = {{clipFromWindow(win[0], width, height), {}},
                                               {clipFromWindow(win[1], width, height), {}},
                                               {clipFromWindow(win[2], width, height), {}}};
  drawList<1>(renderer, fb, coverageState(), vertices, IdColourFS<1>{});
  return maskOfId(fb, 0);
}

// Reference coverage of the same triangle, from the same float clip positions.
inline std::vector<std::uint8_t> referenceAlone(int width, int height, const glm::dvec2 (&win)[3]) {
  FixedPoint p[3];
  for (int k = 0; k < 3; ++k) p[k] = fixedFromClip(clipFromWindow(win[k], width, height), width, height);
  return referenceCoverage(p[0], p[1], p[2], width, height);
}

// Mask of the pixels (px, py) satisfying a hand-written predicate.
inline std::vector<std::uint8_t> maskWhere(int width, int height, const std::function<bool(int, int)>& inside) {
  std::vector<std::uint8_t> mask(std::size_t(width) * std::size_t(height), 0);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) mask[std::size_t(y) * std::size_t(width) + std::size_t(x)] = inside(x, y) ? 1 : 0;
  return mask;
}

// Fractions of a 1/256 unit that keep positions off rounding ties.
inline constexpr double kOffGrid[4] = {-0.75, -0.25, 0.25, 0.75};

}  // namespace tessera::testing
