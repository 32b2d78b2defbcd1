// export.cpp — reads and checks a `tessera glsl` export (export.h): every
// field through Node, so that a message names the file and the field.
//
// Does not: lay out uniform blocks (std140 is tessera-vk's) or know an API.
#include "export.h"

#include <algorithm>
#include <cstring>
#include <iterator>

#include "tessera_glsl.h"

namespace runner {

// ---------------------------------------------------------------------------
// Node
std::string Node::where() const { return file + ": " + (path.empty() ? "top level" : path); }

void Node::bad(const std::string& what) const { fail(where() + ": " + what); }

Node Node::operator[](const char* key) const {
  if (!v.is_object()) bad("expected an object");
  const auto it = v.find(key);
  if (it == v.end()) bad(std::string("no \"") + key + "\"");
  return {*it, file, path.empty() ? key : path + "." + key};
}

Node Node::operator[](std::size_t i) const {
  if (i >= size()) bad("no element " + std::to_string(i));
  return {v[i], file, path + "[" + std::to_string(i) + "]"};
}

std::size_t Node::size() const {
  if (!v.is_array()) bad("expected an array");
  return v.size();
}

bool Node::has(const char* key) const { return v.is_object() && v.contains(key); }

std::string Node::str() const {
  if (!v.is_string()) bad("expected a string");
  return v.get<std::string>();
}

bool Node::boolean() const {
  if (!v.is_boolean()) bad("expected true or false");
  return v.get<bool>();
}

double Node::number() const {
  if (!v.is_number()) bad("expected a number");
  return v.get<double>();
}

std::uint64_t Node::unsignedInt() const {
  if (!v.is_number_unsigned()) bad("expected a non-negative integer");
  return v.get<std::uint64_t>();
}

std::uint32_t Node::u32() const {
  const std::uint64_t n = unsignedInt();
  if (n > UINT32_MAX) bad("larger than 2^32 - 1");
  return std::uint32_t(n);
}

// ---------------------------------------------------------------------------
// Uniforms
std::optional<GlslType> parseGlslType(const std::string& t) {
  if (t == "float") return GlslType{'f', 1, 1};
  if (t == "int") return GlslType{'i', 1, 1};
  if (t == "uint") return GlslType{'u', 1, 1};
  if (t == "bool") return GlslType{'b', 1, 1};
  std::string rest = t;
  char scalar = 'f';
  if (rest.size() == 5 && (rest[0] == 'i' || rest[0] == 'u' || rest[0] == 'b')) {
    scalar = rest[0];
    rest = rest.substr(1);
  }
  if (rest.size() == 4 && rest.compare(0, 3, "vec") == 0 && rest[3] >= '2' && rest[3] <= '4') {
    return GlslType{scalar, 1, rest[3] - '0'};
  }
  if (t.size() == 4 && t.compare(0, 3, "mat") == 0 && t[3] >= '2' && t[3] <= '4') {
    return GlslType{'f', t[3] - '0', t[3] - '0'};
  }
  return std::nullopt;
}

std::vector<float> Uniform::floats() const {
  std::vector<float> f(words.size());
  std::memcpy(f.data(), words.data(), words.size() * 4);
  return f;
}

const Uniform& Program::uniform(const std::string& uniformName) const {
  for (const Uniform& u : uniforms) {
    if (u.name == uniformName) return u;
  }
  fail(where + ".uniforms: no \"" + uniformName + "\"");
}

const Uniform& clipFromModel(const Program& p) {
  const Uniform& m = p.uniform("clipFromModel");
  if (m.typeName != "mat4" || m.array != 0) fail(m.where + ": expected a mat4 (not an array) to adjust the depth range");
  return m;
}

namespace {

// {type, array (0: not an array), value: [...]}: the floats Tessera uses,
// printed exactly, turned into the same floats here.
Uniform readUniform(const std::string& name, const Node& u) {
  Uniform out;
  out.name = name;
  out.where = u.where();
  out.typeName = u["type"].str();
  const std::optional<GlslType> type = parseGlslType(out.typeName);
  if (!type) u["type"].bad("unsupported type");
  out.type = *type;
  out.array = u["array"].u32();
  const std::size_t elements = std::max<std::uint32_t>(out.array, 1);
  const Node values = u["value"];
  const std::size_t count = elements * std::size_t(type->columns) * std::size_t(type->rows);
  if (values.size() != count) values.bad("expected " + std::to_string(count) + " values");
  for (std::size_t i = 0; i < count; ++i) {
    const Node value = values[i];
    std::uint32_t word = 0;
    switch (type->scalar) {
      case 'f': {
        const float f = float(value.number());
        std::memcpy(&word, &f, 4);
        break;
      }
      case 'u': word = value.u32(); break;
      case 'b': word = value.v.is_boolean() ? value.boolean() : value.number() != 0; break;
      default: {
        const std::int32_t n = std::int32_t(value.number());
        std::memcpy(&word, &n, 4);
      }
    }
    out.words.push_back(word);
  }
  return out;
}

// ---------------------------------------------------------------------------
// Geometry
Attribute readAttribute(const std::string& name, const Node& a) {
  if (a["component_type"].str() != "float32") a["component_type"].bad("only float32 is handled");
  const std::string t = a["type"].str();
  const std::uint32_t components = t == "float" ? 1 : t == "vec2" ? 2 : t == "vec3" ? 3 : t == "vec4" ? 4 : 0;
  if (components == 0) a["type"].bad("unsupported type");
  return {name, a["location"].u32(), a["byte_offset"].u32(), components};
}

Geometry readGeometry(const Node& g, const fs::path& dir) {
  Geometry out;
  const fs::path bin = dir / g["uri"].str();
  const std::string data = readFile(bin);
  out.bytes.assign(data.begin(), data.end());
  const std::uint64_t fileBytes = out.bytes.size();
  if (g["byte_length"].unsignedInt() != fileBytes) g["byte_length"].bad(bin.string() + " has " + std::to_string(fileBytes) + " bytes");
  if (g.has("byte_order") && g["byte_order"].str() != "little_endian") g["byte_order"].bad("expected little_endian");
  const Node vbv = g["vertex_buffer_view"];
  out.vertexOffset = vbv["byte_offset"].unsignedInt();
  out.vertexBytes = vbv["byte_length"].unsignedInt();
  out.stride = vbv["byte_stride"].u32();
  if (out.stride == 0 || out.vertexOffset > fileBytes || out.vertexBytes > fileBytes - out.vertexOffset) {
    vbv.bad("outside the file, or stride 0");
  }
  const std::uint64_t vertices = out.vertexBytes / out.stride;

  const Node attributes = g["attributes"];
  if (!attributes.v.is_object()) attributes.bad("expected an object");
  for (auto it = attributes.v.begin(); it != attributes.v.end(); ++it) {
    const Node a = attributes[it.key().c_str()];
    const Attribute attribute = readAttribute(it.key(), a);
    if (std::uint64_t(attribute.offset) + 4 * attribute.components > out.stride) a.bad("does not fit in byte_stride");
    if (a["count"].unsignedInt() > vertices) a["count"].bad("more vertices than the vertex buffer view holds");
    out.attributes.push_back(attribute);
  }

  const Node draw = g["draw"];
  const std::string call = draw["call"].str();
  out.count = draw["count"].u32();
  if (g.has("mode") && g["mode"].str() != "triangles") g["mode"].bad("only triangles are handled");
  if (call == "arrays") {
    if (out.count > vertices) draw["count"].bad("more vertices than the buffer holds");
  } else if (call == "elements") {
    out.indexed = true;
    const Node ibv = g["index_buffer_view"];
    if (g["indices"]["component_type"].str() != "uint32") g["indices"]["component_type"].bad("only uint32 is handled");
    out.indexOffset = ibv["byte_offset"].unsignedInt();
    out.indexBytes = ibv["byte_length"].unsignedInt();
    // 4-byte aligned: vkCmdBindIndexBuffer's offset must be a multiple of the index size.
    if (out.indexOffset % 4 || out.indexOffset > fileBytes || out.indexBytes > fileBytes - out.indexOffset ||
        std::uint64_t(out.count) * 4 > out.indexBytes) {
      ibv.bad("outside the file, not 4-byte aligned, or shorter than draw.count indices");
    }
    for (std::uint32_t i = 0; i < out.count; ++i) {
      std::uint32_t index;
      std::memcpy(&index, out.bytes.data() + out.indexOffset + 4 * std::size_t(i), 4);  // little-endian host
      if (index >= vertices) ibv.bad("index " + std::to_string(i) + " is " + std::to_string(index) + ", past the vertices");
    }
  } else {
    draw["call"].bad("expected \"elements\" or \"arrays\"");
  }
  return out;
}

Shader readShader(const fs::path& dir, const Node& name) {
  const fs::path file = dir / name.str();
  return {file, readFile(file)};
}

template <class E, std::size_t N>
E pick(const Node& n, const char* const (&names)[N], const char* what) {
  const std::string s = n.str();
  const auto it = std::find(std::begin(names), std::end(names), s);
  if (it == std::end(names)) n.bad(what);
  return E(it - std::begin(names));
}

}  // namespace

Node Export::programNode(std::size_t i) const { return node()["programs"][i]; }

Export readExport(const fs::path& dir, const std::string& glsl) {
  Export x;
  x.dir = dir;
  x.file = (dir / "uniforms.json").string();
  try {
    x.root = std::make_shared<const json>(json::parse(readFile(x.file)));
  } catch (const json::exception& e) {
    fail(x.file + ": not valid JSON: " + e.what());
  }
  const Node top = x.node();
  x.width = top["image"]["width"].u32();
  x.height = top["image"]["height"].u32();
  if (x.width == 0 || x.height == 0) top["image"].bad("empty image");

  const Node raster = top["raster"];
  const char* const culls[] = {"none", "back", "front"};
  x.raster.cull = pick<Cull>(raster["cull"], culls, "expected none, back or front");
  const char* const fronts[] = {"ccw", "cw"};
  x.raster.frontFace = pick<FrontFace>(raster["front_face"], fronts, "expected ccw or cw");
  x.raster.depthTest = raster["depth"]["test"].boolean();
  x.raster.depthWrite = raster["depth"]["write"].boolean();
  const char* const funcs[] = {"never", "less", "equal", "lequal", "greater", "notequal", "gequal", "always"};
  x.raster.depthFunc = pick<CompareOp>(raster["depth"]["func"], funcs, "unknown depth function");
  const char* const ranges[] = {"negative_one_to_one", "zero_to_one"};
  x.raster.clipDepth = pick<ClipDepth>(raster["clip_depth"], ranges, "unknown range");
  // Only said in a message: reversed_z is already in the matrices, depth.func and clear.depth.
  x.raster.reversedZ = raster.has("reversed_z") && raster["reversed_z"].boolean();

  const Node clear = top["clear"];
  if (clear["color"].size() != 4) clear["color"].bad("expected 4 numbers");
  for (std::size_t i = 0; i < 4; ++i) x.clear.color[i] = float(clear["color"][i].number());
  x.clear.depth = float(clear["depth"].number());
  x.clear.primitiveId = clear["primitive_id"].u32();

  const Node programs = top["programs"];
  for (std::size_t i = 0; i < programs.size(); ++i) {
    const Node p = programs[i];
    Program program;
    program.name = p["name"].str();
    program.where = p.where();
    const Node files = p["files"][glsl.c_str()];
    program.vertex = readShader(dir, files["vertex"]);
    program.fragment = readShader(dir, files["fragment"]);
    program.geometry = readGeometry(p["geometry"], dir);
    const Node uniforms = p["uniforms"];
    if (!uniforms.v.is_object()) uniforms.bad("expected an object");
    for (auto it = uniforms.v.begin(); it != uniforms.v.end(); ++it) {
      program.uniforms.push_back(readUniform(it.key(), uniforms[it.key().c_str()]));
    }
    x.programs.push_back(std::move(program));
  }
  return x;
}

Export openExport(const Options& o, const Runner& runner) {
  std::error_code ec;
  if (fs::is_directory(o.input, ec)) {
    Export x = readExport(o.input, runner.glsl);
    // Its matrices are for its own aspect ratio: export again to resize.
    if (!o.size.empty() && o.size != std::to_string(x.width) + "x" + std::to_string(x.height)) {
      fail("--size " + o.size + ": the export " + o.input + " is " + std::to_string(x.width) + "x" +
           std::to_string(x.height) + " (export the scene again with --size, or give the scene)");
    }
    return x;
  }
  if (!fs::is_regular_file(o.input, ec)) fail(o.input + ": no such scene file or export directory");
  auto temp = std::make_shared<TempDir>(runner.name);
  runTesseraGlsl(o.input, temp->path / "export", o.size, temp->path / "glsl.log");
  Export x = readExport(temp->path / "export", runner.glsl);
  x.temp = std::move(temp);
  return x;
}

}  // namespace runner
