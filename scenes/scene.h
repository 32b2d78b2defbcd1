// scene.h — a parsed scene: everything a scene file says, validated, with
// meshes loaded. scene_file.cpp builds it from JSON; render.cpp draws it.
// See scenes/FORMAT.md for the file format.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "raster/depth_convention.h"
#include "raster/raster_state.h"
#include "scenes/shapes.h"
#include "shading/light.h"
#include "shading/lit_draw.h"
#include "shading/prepared_mesh.h"

namespace tessera::scenes {

// Every user-facing input error: which file, which field (a JSON path such
// as "lights[2].attenuation"; empty when the error is not about one field),
// and what is wrong. main() prints "file: field: message" and exits non-zero.
struct InputError : std::runtime_error {
  InputError(std::string file, std::string field, const std::string& message)
      : std::runtime_error(file + ": " + (field.empty() ? "" : field + ": ") + message),
        file(std::move(file)), field(std::move(field)) {}
  std::string file;
  std::string field;
};

struct ImageSettings {
  int width = 800;
  int height = 600;
  glm::vec4 background{0.0f, 0.0f, 0.0f, 1.0f};
};

// The camera as the scene file states it, kept beside the matrices so that a
// caller that changes the image size (tessera render --size) can rebuild
// them with scenes::cameraMatrices (scene_file.h) at the new aspect ratio.
enum class ProjectionType { Perspective, Orthographic };

struct CameraSettings {
  ProjectionType type = ProjectionType::Perspective;
  glm::vec3 eye{0.0f, 0.0f, 0.0f};
  glm::vec3 target{0.0f, 0.0f, -1.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fovyDegrees = 60.0f;  // perspective only; aspect = image width / height
  float zNear = 0.1f;         // distances along -z_eye, as in glFrustum/glOrtho
  float zFar = 100.0f;
  float left = -1.0f, right = 1.0f, bottom = -1.0f, top = 1.0f;  // orthographic only
  // Clip-space depth range and reversed-Z ("clip_depth", "reversed_z"): the
  // projection's depth row, Scene::raster.clipDepth, the clear depth and the
  // default depth test follow it (raster/depth_convention.h).
  raster::DepthConvention depth;
};

// The procedural shape (and its parameters) an object's mesh was built from,
// for renderers of the exact surface (reference/); std::monostate for a mesh file.
using ShapeDescription = std::variant<std::monostate, SphereParams, CubeParams, PlaneParams, TorusParams>;

struct SceneObject {
  std::string name;              // for messages and stats: the mesh path or the shape name
  std::filesystem::path meshFile;  // the mesh file as resolved against the scene's folder; empty for a shape
  shading::Mesh mesh;            // in the model frame
  ShapeDescription shape;        // the shape `mesh` tessellates, or std::monostate
  glm::mat4 worldFromModel{1.0f};
  shading::Surface surface;
  // `mesh` prepared for drawing (scenes::prepareObjects, at scene load);
  // null, or not matching `mesh` (a copied object), and renderScene prepares
  // it per frame instead.
  std::shared_ptr<const shading::PreparedMesh> prepared;
};

struct Scene {
  std::filesystem::path file;   // empty for the built-in default scene
  ImageSettings image;
  shading::Camera camera;        // = cameraMatrices(cameraSettings, image.width, image.height)
  CameraSettings cameraSettings;
  raster::RasterState raster;
  shading::LightingEnvironment lighting;
  std::vector<SceneObject> objects;
  // What renders but not as well as the user may expect ("FILE: field:
  // why", e.g. scenes/depth_precision.h); the commands print each on stderr.
  std::vector<std::string> warnings;
};

}  // namespace tessera::scenes
