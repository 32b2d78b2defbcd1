// scene_parse.h — the parsers of a scene file's sections, shared by
// scene_file.cpp (the top level) and the files that parse each section;
// internal to scenes/.
// Inputs: a Field (json_fields.h) -> the section's settings, or an
// InputError naming the file and the field.
// Does not: read files or load meshes (scene_file.cpp does).
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include "raster/raster_state.h"
#include "scenes/json_fields.h"
#include "scenes/scene.h"
#include "scenes/shapes.h"
#include "shading/light.h"

namespace tessera::scenes::detail {

// v scaled by the power of two that brings its largest component into
// [1, 2). Exact, unless a component drops below the normal range (then it
// is below 2^-126 of the largest and normalize would flush it anyway), so
// normalize(unitScale(v)) equals normalize(v) wherever the latter is
// finite (identical for every v already in [1, 2), such as (0, 1, 0)), and
// is finite also for a v whose squared length underflows (a denormal axis,
// 1e-45) or overflows (1e20) a float. v must be non-zero.
inline glm::vec3 unitScale(const glm::vec3& v) {
  const float largest = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  const int e = std::ilogb(largest);
  return {std::ldexp(v.x, -e), std::ldexp(v.y, -e), std::ldexp(v.z, -e)};
}

// parse_camera.cpp: the image, the camera and the depth test.
ImageSettings parseImage(const Field& f);
CameraSettings parseCamera(const Field& f);
// `nearer` is the default func: "less", or "greater" for reversed depth.
raster::DepthState parseDepth(const Field& f, raster::DepthFunc nearer);

// parse_lights_materials.cpp: shading paths, specular models, lights, materials.
shading::ShadingPath parseShadingPath(const Field& f);
shading::SpecularModel parseSpecularModel(const Field& f);
shading::Light parseLight(const Field& f);
shading::Material parseMaterial(const Field& f);

// parse_objects.cpp: an object's transform and procedural shape.
glm::mat4 parseTransform(const Field& f);
// Called with a shape's field and counts before the shape is built.
using BeforeBuild = std::function<void(const Field&, const ShapeCounts&)>;
// The shape `mesh` names (its only key), built after its counts pass
// beforeBuild; its key goes to shapeName, its parameters to shape.
shading::Mesh parseShape(const Field& mesh, std::string& shapeName, ShapeDescription& shape,
                         const BeforeBuild& beforeBuild);

}  // namespace tessera::scenes::detail
