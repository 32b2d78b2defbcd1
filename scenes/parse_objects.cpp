// parse_objects.cpp — an object's transform and procedural shape in a
// scene file; see FORMAT.md.
// Inputs: an object's "transform" field -> its world-from-model matrix; its
// "mesh" field holding a shape object -> the shape's parameters and the
// mesh built from them (after a caller's check of its counts), or an
// InputError naming the field.
// Does not: load mesh files, look up materials or check memory
// (scene_file.cpp does).
#include "scenes/scene_parse.h"

#include <stdexcept>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include "scenes/scene_file.h"

namespace tessera::scenes::detail {

glm::mat4 parseTransform(const Field& f) {
  f.expectObject({"translate", "rotate", "scale"});
  glm::vec3 translate(0.0f), scale(1.0f);
  glm::mat4 rotation(1.0f);
  if (auto t = f.find("translate")) translate = t->vec3();
  if (auto r = f.find("rotate")) {
    r->expectObject({"axis", "degrees"});
    const glm::vec3 axis = r->require("axis").nonZeroVec3();
    const float degrees = r->require("degrees").numberFloat();
    // unitScale: an axis of length 1e-45 or 1e38 normalizes in float too
    // (its squared length would underflow or overflow), and others exactly
    // as before.
    rotation = glm::rotate(glm::mat4(1.0f), glm::radians(degrees), glm::normalize(unitScale(axis)));
  }
  if (auto s = f.find("scale")) {
    if (s->value().is_number()) {
      scale = glm::vec3(s->numberFloat());
      if (scale.x == 0.0f) s->fail("scale must be non-zero (the normal matrix needs an inverse)");
    } else if (s->value().is_array()) {
      scale = s->vec3();
      for (int i = 0; i < 3; ++i) {
        if (scale[i] == 0.0f) s->at(std::size_t(i)).fail("scale must be non-zero (the normal matrix needs an inverse)");
      }
    } else {
      s->fail(std::string("expected a number or [x, y, z], got ") + typeName(s->value()));
    }
  }
  // T * R * S: scale in the model frame, then rotate, then translate.
  return glm::translate(glm::mat4(1.0f), translate) * rotation * glm::scale(glm::mat4(1.0f), scale);
}

namespace {

// A shape's parameter checks name the field; the vertex cap is checked by the shape itself.
template <class MakeFn, class Params>
shading::Mesh buildShape(const Field& f, MakeFn make, const Params& params) {
  try {
    return make(params);
  } catch (const std::invalid_argument& e) {
    f.fail(e.what());
  }
}

}  // namespace

shading::Mesh parseShape(const Field& mesh, std::string& shapeName, ShapeDescription& shape,
                         const BeforeBuild& beforeBuild) {
  mesh.expectObject({"sphere", "cube", "plane", "torus"});
  if (mesh.value().size() != 1) mesh.fail("expected exactly one shape key: sphere, cube, plane or torus");
  const std::string key = mesh.value().begin().key();
  const Field f = mesh.require(key);
  shapeName = key;
  const std::string maxSegments = std::to_string(kMaxShapeSegments);
  if (key == "sphere") {
    f.expectObject({"stacks", "slices", "radius"});
    SphereParams p;
    if (auto s = f.find("stacks")) p.stacks = s->integer(2, kMaxShapeSegments);
    if (auto s = f.find("slices")) p.slices = s->integer(3, kMaxShapeSegments);
    if (auto r = f.find("radius")) p.radius = r->numberAbove(0.0);
    shape = p;
    beforeBuild(f, shapeCounts(p));
    return buildShape(f, makeSphere, p);
  }
  if (key == "cube") {
    f.expectObject({"size"});
    CubeParams p;
    if (auto s = f.find("size")) p.size = s->numberAbove(0.0);
    shape = p;
    beforeBuild(f, shapeCounts(p));
    return buildShape(f, makeCube, p);
  }
  if (key == "plane") {
    f.expectObject({"size", "subdivisions"});
    PlaneParams p;
    if (auto s = f.find("size")) p.size = s->numberAbove(0.0);
    if (auto s = f.find("subdivisions")) p.subdivisions = s->integer(1, kMaxShapeSegments);
    shape = p;
    beforeBuild(f, shapeCounts(p));
    return buildShape(f, makePlane, p);
  }
  f.expectObject({"major_radius", "minor_radius", "major_segments", "minor_segments"});
  TorusParams p;
  if (auto r = f.find("major_radius")) p.majorRadius = r->numberAbove(0.0);
  if (auto r = f.find("minor_radius")) p.minorRadius = r->numberAbove(0.0);
  if (!(p.minorRadius < p.majorRadius)) {
    (f.find("minor_radius") ? *f.find("minor_radius") : f).fail("minor_radius must be smaller than major_radius");
  }
  if (auto s = f.find("major_segments")) p.majorSegments = s->integer(3, kMaxShapeSegments);
  if (auto s = f.find("minor_segments")) p.minorSegments = s->integer(3, kMaxShapeSegments);
  shape = p;
  beforeBuild(f, shapeCounts(p));
  return buildShape(f, makeTorus, p);
}

}  // namespace tessera::scenes::detail
