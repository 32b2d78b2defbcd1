// cross_check.h — how far an image rendered elsewhere (OSMesa/llvmpipe with
// the emitted shaders) is from Tessera's, for tests/glsl and
// bench/tessera-vs-llvmpipe.
// Inputs: the scene, both colour images (RGBA floats, rows top-down) and
// both primitive-ID images -> compare/'s statistics over the pixels covered
// in both, the ID comparison, and where coverage differs, how far each such
// pixel's centre lies from an edge of the triangle that covers it.
// Does not: render anything.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "compare/image_compare.h"
#include "scenes/scene.h"

namespace tessera::glsl {

struct CrossCheck {
  compare::ImageStats color;     // over pixels covered in both (any triangle)
  compare::IdCompareResult ids;  // A = Tessera, B = the other
  // Pixels covered in one image only: the distance (pixels) from the pixel
  // centre to the nearest edge of the covering triangle, projected as
  // Tessera projects it (before snapping).
  std::size_t coverageChecked = 0;    // covered-only-in-one pixels with a distance (triangle in front of the eye)
  std::size_t coverageFar = 0;        // ... farther than the tolerance from every edge
  double maxCoverageEdgeDistance = 0;
  // Pixels covered in both by different triangles, nearer than the tolerance
  // to an edge of either (shared edges) and not (a depth tie elsewhere).
  std::size_t differentNearEdge = 0;
  std::size_t differentFar = 0;
};

// `toleranceInPixels`: the distance within which a coverage difference is
// an edge-rule or rounding difference (1/256: one sub-pixel step).
CrossCheck crossCheck(const scenes::Scene& scene, std::span<const float> rgbaA, std::span<const std::uint32_t> idsA,
                      std::span<const float> rgbaB, std::span<const std::uint32_t> idsB, double toleranceInPixels);

// Tessera's framebuffer colours as interleaved RGBA floats.
std::vector<float> interleave(std::span<const glm::vec4> colors);

}  // namespace tessera::glsl
