// export.h — a `tessera glsl` export read into memory and checked:
// uniforms.json (image, raster, clear, programs), each program's shader
// sources, uniforms and geometry (object<i>.bin and its buffer views).
//
// Inputs: the export's directory, or a scene that openExport exports first
// (`tessera glsl` as a child process, into a temporary directory).
// Does not: know any graphics API. The values are the export's, named after
// it (glsl/README.md); each runner turns them into its API's enums.
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "runner.h"

namespace runner {

namespace fs = std::filesystem;
using json = nlohmann::json;

struct TempDir;  // tessera_glsl.h

// A value of uniforms.json with the path that names it in error messages:
// "DIR/uniforms.json: programs[2].geometry.draw.count: expected ...".
struct Node {
  const json& v;
  std::string file;  // uniforms.json's path
  std::string path;  // "" at the top level

  std::string where() const;                                 // "FILE: PATH"
  [[noreturn]] void bad(const std::string& what) const;      // fail("FILE: PATH: what")
  Node operator[](const char* key) const;                    // "no \"key\"" if missing
  Node operator[](std::size_t i) const;
  std::size_t size() const;                                  // of an array
  bool has(const char* key) const;
  std::string str() const;
  bool boolean() const;
  double number() const;
  std::uint64_t unsignedInt() const;
  std::uint32_t u32() const;
};

// A GLSL type as the uniforms give it: `columns` vectors of `rows` 4-byte
// scalars (a scalar or a vector is one column; a matN has N columns of N).
struct GlslType {
  char scalar = 'f';  // f float, i int, u uint, b bool
  int columns = 1, rows = 1;
};
std::optional<GlslType> parseGlslType(const std::string& name);

// One entry of a program's `uniforms`.
struct Uniform {
  std::string name, typeName;  // "clipFromModel", "mat4"
  GlslType type;
  std::uint32_t array = 0;     // the array length; 0: not an array
  // One 32-bit word per scalar, elements in order, matrices column-major:
  // a float's bits, an int32, a uint32 or a bool (0 / 1).
  std::vector<std::uint32_t> words;
  std::string where;           // "FILE: programs[i].uniforms.NAME", for messages
  std::vector<float> floats() const;  // the words as floats (float types)
};

struct Attribute {
  std::string name;
  std::uint32_t location = 0;
  std::uint32_t offset = 0;      // in the vertex, bytes
  std::uint32_t components = 0;  // float32 x 1..4: float, vec2, vec3, vec4
};

// object<i>.bin and its views, checked so that no draw reads outside its
// buffer: views inside the file, attributes inside the stride, every index
// below the vertex count (an out-of-range index is undefined in Vulkan).
struct Geometry {
  std::vector<unsigned char> bytes;  // the whole .bin
  std::uint64_t vertexOffset = 0, vertexBytes = 0;
  std::uint32_t stride = 0;
  std::vector<Attribute> attributes;
  bool indexed = false;              // draw.call "elements" (uint32 indices) or "arrays"
  std::uint64_t indexOffset = 0, indexBytes = 0;
  std::uint32_t count = 0;           // draw.count: indices or vertices; triangles
};

struct Shader {
  fs::path file;
  std::string source;
};

// One program of the export: one object, drawn with one draw call.
struct Program {
  std::string name;
  std::string where;  // "FILE: programs[i]"
  Shader vertex, fragment;  // of Runner::glsl
  Geometry geometry;
  std::vector<Uniform> uniforms;  // in uniforms.json's order (by name)
  const Uniform& uniform(const std::string& name) const;  // fails if missing
};

// The names are uniforms.json's; CompareOp's order is also VkCompareOp's.
enum class Cull { none, back, front };
enum class FrontFace { ccw, cw };
enum class CompareOp { never, less, equal, lequal, greater, notequal, gequal, always };
enum class ClipDepth { negative_one_to_one, zero_to_one };

struct Export {
  std::shared_ptr<TempDir> temp;        // the scene's export, removed with the last copy
  fs::path dir;
  std::string file;                      // DIR/uniforms.json
  std::shared_ptr<const json> root;      // uniforms.json, for what only one runner reads
  std::uint32_t width = 0, height = 0;
  struct {
    Cull cull = Cull::none;
    FrontFace frontFace = FrontFace::ccw;
    bool depthTest = true, depthWrite = true;
    CompareOp depthFunc = CompareOp::less;
    ClipDepth clipDepth = ClipDepth::negative_one_to_one;
    bool reversedZ = false;  // already in the matrices, depth.func and clear.depth
  } raster;
  struct {
    float color[4] = {0, 0, 0, 0};
    float depth = 1;
    std::uint32_t primitiveId = UINT32_MAX;
  } clear;
  std::vector<Program> programs;  // in draw order: the order decides depth ties

  Node node() const { return {*root, file, ""}; }
  Node programNode(std::size_t i) const;
};

// The export of Options::input: a directory as it is (--size must then be
// its size), a scene file exported first by `tessera glsl` (runner.glsl's
// shaders are read either way).
Export openExport(const Options& options, const Runner& runner);
Export readExport(const fs::path& dir, const std::string& glsl);

// The clipFromModel uniform, to premultiply for another depth range: it must
// be a mat4, not an array (16 floats, column-major).
const Uniform& clipFromModel(const Program& p);

}  // namespace runner
