// random_scene.h — randomScene: the random triangles (perspective, varyings,
// some across the near plane or the screen edge) that the pipeline, clear and
// framebuffer tests of tests/raster/ draw.
#pragma once

#include <cstddef>
#include <random>
#include <vector>

#include <glm/vec4.hpp>

#include "tests/support/test_shaders.h"

namespace tessera::testing {

// Random overlapping triangles with perspective (w varies), varyings, some
// crossing the near plane or the screen edge; more than one front-end chunk.
inline std::vector<AttrVertex<2>> randomScene(std::size_t triangles, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> centre(-1.2f, 1.2f), offset(-0.25f, 0.25f), wDist(0.5f, 3.0f),
      zDist(-1.1f, 1.0f), attr(0.0f, 1.0f);
  std::vector<AttrVertex<2>> vertices;
  for (std::size_t t = 0; t < triangles; ++t) {
    const float cx = centre(rng), cy = centre(rng);
    const float scale = t % 50 == 0 ? 6.0f : 1.0f;  // a few large ones
    for (int k = 0; k < 3; ++k) {
      const float w = wDist(rng);
      const glm::vec4 ndc{cx + scale * offset(rng), cy + scale * offset(rng), zDist(rng), 1.0f};
      vertices.push_back({glm::vec4(ndc.x * w, ndc.y * w, ndc.z * w, w), {attr(rng), attr(rng)}});
    }
  }
  return vertices;
}

}  // namespace tessera::testing
