// scene_file.h — reads a JSON scene file (format: scenes/FORMAT.md) into a
// validated Scene, loading its meshes and building its procedural shapes.
// Scene file path -> Scene, or an InputError naming the file and the field
// as a JSON path ("objects[1].transform.rotate.axis").
// Does not: render, or write anything.
#pragma once

#include <filesystem>

#include "scenes/scene.h"
#include "shading/lit_draw.h"

namespace tessera::scenes {

// OpenGL's GL_MAX_LIGHTS minimum, and the "at least 8 per scene".
inline constexpr int kMaxLights = 8;
inline constexpr int kMaxImageSize = 16384;  // pixels per side

// Parses, validates and loads everything the file names. Mesh paths are
// relative to the scene file's folder (absolute paths allowed). Throws
// InputError{file.string(), field, message} for every problem, including
// JSON syntax errors (field empty, message with line and column).
Scene loadSceneFile(const std::filesystem::path& file);

// View and projection from the camera settings (OpenGL conventions through
// GLM: glm::lookAt, glm::perspective with aspect width / height, glm::ortho).
// Expects settings that passed the loader's checks and width, height >= 1.
shading::Camera cameraMatrices(const CameraSettings& settings, int width, int height);

}  // namespace tessera::scenes
