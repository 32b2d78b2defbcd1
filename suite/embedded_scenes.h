// embedded_scenes.h — the scene files of scenes/ and bench/scenes/, built
// into the library at configure time (suite/CMakeLists.txt generates
// embedded_scenes.cpp), so that `tessera suite export` needs no source tree.
#pragma once

#include <cstddef>

namespace tessera::suite {

struct EmbeddedScene {
  const char* path;  // relative to the source tree: "scenes/bunny.json"
  const char* text;  // the file's bytes
};

extern const EmbeddedScene kEmbeddedScenes[];
extern const std::size_t kEmbeddedSceneCount;
// The source tree the relative mesh paths of the scenes are resolved against.
extern const char* const kEmbeddedSourceDir;

}  // namespace tessera::suite
