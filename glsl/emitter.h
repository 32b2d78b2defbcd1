// emitter.h — Tessera's lighting for one scene as GLSL source: per object a
// vertex and a fragment shader in `#version 330 core` (OpenGL) and
// `#version 450` (Vulkan through glslang: explicit locations, one std140
// uniform block at set 0, binding 0), the uniform values Tessera computes
// for the draw (shading::prepareLighting, the per-draw matrices) and the
// vertex layout the shaders read.
// Inputs: a parsed scenes::Scene -> one GlslProgram per object, and the JSON
// description of them all (uniformsJson); the vertex data an object's layout
// asks for is geometry_export.h's.
// Does not: compile, run or validate the shaders (osmesa_renderer.h runs the
// 330 ones; tests/glsl validates the 450 ones with glslangValidator), or
// write files (glsl_command.h).
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scenes/scene.h"
#include "shading/lighting.h"

namespace tessera::glsl {

// One float vertex attribute: `components` floats at `offsetFloats` within
// an interleaved vertex of VertexLayout::floatsPerVertex floats.
struct VertexAttribute {
  std::string name;
  int location = 0;
  int components = 3;
  int offsetFloats = 0;
};

struct VertexLayout {
  // true: one vertex per mesh position, drawn with the mesh's indices
  // (gouraud, phong). false: the mesh expanded to 3 vertices per triangle,
  // vertex 3t+k = corner k of triangle t, drawn as arrays (flat paths: the
  // per-face values the lecture's application computes are attributes).
  bool indexed = true;
  int floatsPerVertex = 6;
  std::vector<VertexAttribute> attributes;
};

// A uniform and the value Tessera uses for the draw. Values are the float
// bits Tessera computes, column-major for matrices; `arrayLength` 0 = not an
// array.
struct Uniform {
  std::string name;
  std::string type;  // "float", "vec3", "mat3", "mat4", "uint"
  int arrayLength = 0;
  std::vector<float> values;  // components * max(arrayLength, 1) floats ("uint": the value as a float, exact below 2^24)
};

struct GlslProgram {
  std::size_t object = 0;
  std::string objectName;
  shading::ShadingPath path = shading::ShadingPath::Phong;
  bool twoSided = false;
  shading::LightingFeatures features;  // from prepareLighting: what the source contains
  std::uint32_t firstPrimitiveId = 0;  // IDs counted across objects, as tessera render does
  VertexLayout layout;
  std::vector<Uniform> uniforms;  // in declaration order (the 450 block's member order)
  std::string vertex330, fragment330, vertex450, fragment450;
};

// The programs of every object, in scene order. Throws std::invalid_argument
// (from prepareLighting) on lights the equation cannot evaluate.
std::vector<GlslProgram> emitScene(const scenes::Scene& scene);
GlslProgram emitProgram(const scenes::Scene& scene, std::size_t objectIndex, std::uint32_t firstPrimitiveId);

// File stem of a program's shaders: "object<i>" (files <stem>.330.vert,
// <stem>.330.frag, <stem>.450.vert, <stem>.450.frag).
std::string programStem(const GlslProgram& program);

// The description of all programs as JSON (uniform values, std140 offsets of
// the 450 block, vertex layouts, raster state, conventions); deterministic.
// `sceneReference` is written as "scene" (null when absent): tessera glsl
// passes the scene file's path relative to the output folder.
std::string uniformsJson(const scenes::Scene& scene, const std::vector<GlslProgram>& programs,
                         const std::optional<std::string>& sceneReference = std::nullopt);

}  // namespace tessera::glsl
