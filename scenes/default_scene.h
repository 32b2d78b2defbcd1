// default_scene.h — the built-in scene `tessera render` draws without a
// scene file: the lecture's lit sphere (parametric sphere, analytic normals,
// one point light, the lecture's material and light values).
// Nothing -> Scene (same as scenes/default.json).
// Does not: read files.
#pragma once

#include "scenes/scene.h"

namespace tessera::scenes {

Scene defaultScene();

}  // namespace tessera::scenes
