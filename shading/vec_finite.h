// vec_finite.h — allFinite: whether every component of a GLM vector is
// finite (neither NaN nor an infinity). The one such check, for the lighting
// inputs (lighting.cpp) and the mesh importer (scenes/mesh_loader.cpp).
#pragma once

#include <cmath>

#include <glm/vector_relational.hpp>

namespace tessera::shading {

template <glm::length_t L, class T, glm::qualifier Q>
bool allFinite(const glm::vec<L, T, Q>& v) {
  for (glm::length_t i = 0; i < L; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace tessera::shading
