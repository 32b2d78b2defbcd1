// tessera-vk: draws a `tessera glsl` export with Vulkan, offscreen, and writes
// the colour, depth and primitive-ID images that `tessera render` writes, so
// the two can be compared with `tessera diff`.
//
// An example for GPU-backend authors. It depends on the export format only
// (uniforms.json, object<i>.450.vert/.frag, object<i>.bin: glsl/README.md),
// never on Tessera's headers or libraries. Read it top to bottom:
//   1. errors and the command line
//   2. the export: run `tessera glsl`, read uniforms.json, fill the std140 block
//   3. Vulkan: instance, device, images, render pass, pipelines, draw, copy back
//   4. the image files (OpenImageIO), all or nothing
// "Spec" below is the Vulkan 1.3 specification (registry.khronos.org/vulkan),
// cited by section title.

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <fcntl.h>
#include <glslang/Include/glslang_c_interface.h>
#include <glslang/Public/resource_limits_c.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <vulkan/vulkan.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// ---------------------------------------------------------------------------
// 1. Errors and the command line
// ---------------------------------------------------------------------------

// Every failure throws one of these; main prints it and exits 1.
struct Failure : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct UsageError : std::runtime_error {  // exit 2
  using std::runtime_error::runtime_error;
};
[[noreturn]] void fail(const std::string& message) { throw Failure(message); }

const char* resultName(VkResult r) {
  switch (r) {
#define NAME(x) \
  case x: return #x
    NAME(VK_SUCCESS); NAME(VK_NOT_READY); NAME(VK_TIMEOUT); NAME(VK_INCOMPLETE);
    NAME(VK_ERROR_OUT_OF_HOST_MEMORY); NAME(VK_ERROR_OUT_OF_DEVICE_MEMORY);
    NAME(VK_ERROR_INITIALIZATION_FAILED); NAME(VK_ERROR_DEVICE_LOST); NAME(VK_ERROR_MEMORY_MAP_FAILED);
    NAME(VK_ERROR_LAYER_NOT_PRESENT); NAME(VK_ERROR_EXTENSION_NOT_PRESENT); NAME(VK_ERROR_FEATURE_NOT_PRESENT);
    NAME(VK_ERROR_INCOMPATIBLE_DRIVER); NAME(VK_ERROR_TOO_MANY_OBJECTS); NAME(VK_ERROR_FORMAT_NOT_SUPPORTED);
    NAME(VK_ERROR_FRAGMENTED_POOL); NAME(VK_ERROR_UNKNOWN); NAME(VK_ERROR_OUT_OF_POOL_MEMORY);
    NAME(VK_ERROR_INVALID_EXTERNAL_HANDLE); NAME(VK_ERROR_FRAGMENTATION);
#undef NAME
    default: return "an unnamed VkResult";
  }
}

// Calls that return a VkResult: anything but VK_SUCCESS is an error here.
void check(VkResult r, const char* call) {
  if (r != VK_SUCCESS) fail(std::string(call) + " failed: " + resultName(r) + " (" + std::to_string(int(r)) + ")");
}
#define VK_CHECK(call) check((call), #call)

struct Options {
  std::string input;                 // a scene .json, or a directory written by `tessera glsl`
  std::string color, depth, ids;     // -o, --depth, --primitive-ids ("" = not written)
  std::string size;                  // --size WxH, passed on to `tessera glsl`
  std::uint32_t device = 0;          // --device N
  bool listDevices = false;
};

const char* kUsage =
    "usage: tessera-vk SCENE.json|EXPORT_DIR -o OUT [--depth F] [--primitive-ids F]\n"
    "                  [--device N] [--list-devices] [--size WxH]\n"
    "\n"
    "Draws a scene with Vulkan, offscreen, from the export `tessera glsl` writes\n"
    "(a SCENE.json is exported first, into a temporary directory, by the `tessera`\n"
    "next to this executable or $TESSERA), and writes what `tessera render` writes:\n"
    "  -o OUT               colour: .png (RGBA 8-bit linear, round(clamp(c)*255)),\n"
    "                       .exr/.tif (RGBA float, clamped to [0, 1])\n"
    "  --depth F            window depth: .exr (one FLOAT channel Z) or .tif\n"
    "  --primitive-ids F    primitive IDs: .exr (one UINT channel id, 4294967295 = none)\n"
    "                       or .tif; needs the device's geometryShader feature\n"
    "  --device N           the physical device to use (default 0; see --list-devices)\n"
    "  --list-devices       print the Vulkan devices and exit\n"
    "  --size WxH           image size, passed on to `tessera glsl` (a scene only)\n";

Options parseArguments(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw UsageError(a + " needs a value");
      return argv[++i];
    };
    if (a == "-h" || a == "--help") {
      std::cout << kUsage;
      std::exit(0);
    } else if (a == "-o" || a == "--output") {
      o.color = value();
    } else if (a == "--depth") {
      o.depth = value();
    } else if (a == "--primitive-ids") {
      o.ids = value();
    } else if (a == "--size") {
      o.size = value();
      unsigned w = 0, h = 0;
      char x = 0, extra = 0;
      if (std::sscanf(o.size.c_str(), "%u%c%u%c", &w, &x, &h, &extra) != 3 || x != 'x' || w == 0 || h == 0) {
        throw UsageError("--size: expected WxH with positive integers, got '" + o.size + "'");
      }
    } else if (a == "--device") {
      const std::string v = value();
      char* end = nullptr;
      const unsigned long n = std::strtoul(v.c_str(), &end, 10);
      if (v.empty() || *end || v[0] == '-' || n > UINT32_MAX) throw UsageError("--device: expected an index, got '" + v + "'");
      o.device = std::uint32_t(n);
    } else if (a == "--list-devices") {
      o.listDevices = true;
    } else if (!a.empty() && a[0] == '-') {
      throw UsageError("unknown option " + a);
    } else if (o.input.empty()) {
      o.input = a;
    } else {
      throw UsageError("more than one input: '" + o.input + "' and '" + a + "'");
    }
  }
  if (o.listDevices) return o;
  if (o.input.empty()) throw UsageError("no input (a scene .json or an export directory)");
  if (o.color.empty()) throw UsageError("no output: -o OUT is required");
  return o;
}

std::string lowerExtension(const std::string& file) {
  std::string e = fs::path(file).extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// Refused before anything is drawn, with the formats that can hold the data.
void checkOutputExtensions(const Options& o) {
  const std::string c = lowerExtension(o.color);
  if (c != ".png" && c != ".exr" && c != ".tif" && c != ".tiff") {
    throw UsageError(o.color + ": unsupported colour extension (use .png, .exr, .tif or .tiff)");
  }
  if (o.color == o.depth || o.color == o.ids || (!o.depth.empty() && o.depth == o.ids)) {
    throw UsageError("the same file named for two outputs");
  }
  for (const std::string* f : {&o.depth, &o.ids}) {
    const std::string e = lowerExtension(*f);
    if (!f->empty() && e != ".exr" && e != ".tif" && e != ".tiff") {
      throw UsageError(*f + ": unsupported extension (use .exr, .tif or .tiff: 32-bit channels)");
    }
  }
}

// ---------------------------------------------------------------------------
// 2. The export
// ---------------------------------------------------------------------------

// A temporary directory, removed with everything in it when this goes away.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "tessera-vk-XXXXXX").string();
    if (!mkdtemp(pattern.data())) fail("cannot create a temporary directory: " + std::string(std::strerror(errno)));
    path = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};

// The `tessera` executable: $TESSERA, else the one next to this executable.
fs::path tesseraExecutable() {
  if (const char* env = std::getenv("TESSERA"); env && *env) return env;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) fail("cannot read /proc/self/exe: " + ec.message() + " (set TESSERA to the tessera executable)");
  return self.parent_path() / "tessera";
}

// Runs `tessera glsl SCENE -o DIR [--size WxH]` with an argument vector (no
// shell, so no quoting problems); its stdout goes to our stderr.
void exportScene(const std::string& scene, const fs::path& dir, const std::string& size) {
  const std::string exe = tesseraExecutable().string();
  std::vector<std::string> args = {exe, "glsl", scene, "-o", dir.string()};
  if (!size.empty()) args.insert(args.end(), {"--size", size});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, STDERR_FILENO, STDOUT_FILENO);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) fail("cannot run " + exe + ": " + std::strerror(rc) + " (set TESSERA to the tessera executable)");
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) fail("waitpid: " + std::string(std::strerror(errno)));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    fail(exe + " glsl " + scene + " failed (" +
         (WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                            : "signal " + std::to_string(WTERMSIG(status))) + ")");
  }
}

std::string readText(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file.string() + ": cannot open: " + std::strerror(errno));
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) fail(file.string() + ": read error");
  return s.str();
}

// A value in uniforms.json with the path that names it in error messages,
// e.g. "DIR/uniforms.json: programs[2].geometry.draw.count: expected ...".
struct Node {
  const json& v;
  const std::string& file;
  std::string path;

  [[noreturn]] void bad(const std::string& what) const {
    fail(file + ": " + (path.empty() ? "top level" : path) + ": " + what);
  }
  Node operator[](const char* key) const {
    if (!v.is_object()) bad("expected an object");
    const auto it = v.find(key);
    if (it == v.end()) bad(std::string("no \"") + key + "\"");
    return {*it, file, path.empty() ? key : path + "." + key};
  }
  Node operator[](std::size_t i) const {
    if (i >= size()) bad("no element " + std::to_string(i));
    return {v[i], file, path + "[" + std::to_string(i) + "]"};
  }
  std::size_t size() const {
    if (!v.is_array()) bad("expected an array");
    return v.size();
  }
  std::string str() const {
    if (!v.is_string()) bad("expected a string");
    return v.get<std::string>();
  }
  bool boolean() const {
    if (!v.is_boolean()) bad("expected true or false");
    return v.get<bool>();
  }
  double number() const {
    if (!v.is_number()) bad("expected a number");
    return v.get<double>();
  }
  std::uint64_t unsignedInt() const {
    if (!v.is_number_unsigned()) bad("expected a non-negative integer");
    return v.get<std::uint64_t>();
  }
  std::uint32_t u32() const {
    const std::uint64_t n = unsignedInt();
    if (n > UINT32_MAX) bad("larger than 2^32 - 1");
    return std::uint32_t(n);
  }
};

struct Attribute {
  std::uint32_t location = 0, offset = 0;
  VkFormat format = VK_FORMAT_UNDEFINED;
};

// One program of the export: one object, one pipeline, one draw.
struct Program {
  std::string name;
  fs::path vertexShader, fragmentShader;
  std::vector<unsigned char> geometry;        // the whole object<i>.bin
  VkDeviceSize vertexOffset = 0, indexOffset = 0;
  std::uint32_t stride = 0;
  bool indexed = false;                       // draw.call "elements" (uint32 indices) or "arrays"
  std::uint32_t drawCount = 0;                // indices or vertices
  std::vector<Attribute> attributes;
  std::vector<unsigned char> uniformBlock;    // the std140 bytes of TesseraDraw
};

struct Export {
  std::uint32_t width = 0, height = 0;
  VkCullModeFlags cull = VK_CULL_MODE_NONE;
  VkFrontFace frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  bool depthTest = true, depthWrite = true;
  VkCompareOp depthCompare = VK_COMPARE_OP_LESS;
  bool openGlDepthRange = true;               // raster.clip_depth "negative_one_to_one"
  float clearColor[4] = {0, 0, 0, 0};
  float clearDepth = 1;
  std::uint32_t clearId = UINT32_MAX;
  std::vector<Program> programs;
};

// A GLSL type as std140 stores it: `columns` vectors of `rows` 4-byte scalars
// (a scalar or vector is one column; a matrix column is vec4-aligned: 16 bytes).
struct GlslType {
  char scalar = 'f';  // f float, i int, u uint, b bool
  int columns = 1, rows = 1;
};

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

// Vulkan's clip volume is 0 <= z <= w (Spec, "Primitive Clipping"; window
// depth z_ndc with the default minDepth 0, maxDepth 1), OpenGL's -w <= z <= w
// with window depth z_ndc / 2 + 1/2. For an OpenGL-range export we premultiply
// clipFromModel by
//     | 1 0  0   0  |
//     | 0 1  0   0  |     z' = (z + w) / 2, so z'/w = z_ndc / 2 + 1/2:
//     | 0 0 1/2 1/2 |     the same window depth and the same clip volume.
//     | 0 0  0   1  |
// (Column-major: element 4c + 2 of column c.) The product is rounded to float
// here, and the GPU then divides and interpolates z' instead of OpenGL's
// z/2 + 1/2 after the divide, so depth differs from Tessera's (and OpenGL's) by
// rounding (a few ulps), enough to flip some exact depth ties; to avoid it,
// render the scene with the camera's "clip_depth": "zero_to_one".
void openGlToVulkanDepth(std::vector<float>& clipFromModel) {
  for (int c = 0; c < 4; ++c) {
    clipFromModel[4 * c + 2] = 0.5f * clipFromModel[4 * c + 2] + 0.5f * clipFromModel[4 * c + 3];
  }
}

// Fills the uniform block from `uniforms` (values) at the offsets of
// `uniform_block_450.members` (std140, GLSL 4.50 / OpenGL 4.5 section 7.6.2.2):
// element e of an array at offset + e * array_stride; column c of a matrix a
// further 16 * c bytes in; values column-major.
std::vector<unsigned char> uniformBlock(const Node& program, bool openGlDepthRange) {
  const Node block = program["uniform_block_450"];
  if (block["layout"].str() != "std140") block["layout"].bad("expected \"std140\"");
  if (block["set"].u32() != 0 || block["binding"].u32() != 0) block.bad("expected set 0, binding 0");
  std::vector<unsigned char> bytes(block["size"].u32(), 0);
  const Node uniforms = program["uniforms"];
  const Node members = block["members"];
  bool adjusted = false;  // clipFromModel premultiplied for Vulkan's depth range
  for (std::size_t m = 0; m < members.size(); ++m) {
    const Node member = members[m];
    const std::string name = member["name"].str();
    const Node uniform = uniforms[name.c_str()];
    const std::optional<GlslType> type = parseGlslType(uniform["type"].str());
    if (!type) uniform["type"].bad("unsupported type");
    const std::uint32_t arrayLength = uniform["array"].u32();  // 0: not an array
    const std::uint32_t elements = std::max<std::uint32_t>(arrayLength, 1);
    const std::uint32_t offset = member["offset"].u32(), stride = member["array_stride"].u32();
    if (arrayLength > 0 && stride == 0) member["array_stride"].bad("0 for an array");
    const Node values = uniform["value"];
    if (values.size() != std::size_t(elements) * type->columns * type->rows) {
      values.bad("expected " + std::to_string(elements * type->columns * type->rows) + " values");
    }
    std::vector<float> floats;
    if (type->scalar == 'f') {
      for (std::size_t i = 0; i < values.size(); ++i) floats.push_back(float(values[i].number()));
      if (name == "clipFromModel" && openGlDepthRange) {
        if (type->columns != 4 || arrayLength != 0) uniform["type"].bad("expected mat4");
        openGlToVulkanDepth(floats);
        adjusted = true;
      }
    }
    const std::uint64_t extent = std::uint64_t(elements - 1) * stride + (type->columns - 1) * 16u + type->rows * 4u;
    if (extent > member["size"].u32() || offset + extent > bytes.size()) {
      member.bad("does not fit its size or the block's");
    }
    std::size_t next = 0;  // index into values
    for (std::uint32_t e = 0; e < elements; ++e) {
      for (int c = 0; c < type->columns; ++c) {
        for (int r = 0; r < type->rows; ++r, ++next) {
          unsigned char* at = bytes.data() + offset + std::size_t(e) * stride + c * 16u + r * 4u;
          std::uint32_t word = 0;  // the 4 bytes: a float, an int, a uint or a bool (0 / 1)
          switch (type->scalar) {
            case 'f': std::memcpy(&word, &floats[next], 4); break;
            case 'u': word = values[next].u32(); break;
            case 'b': word = values[next].v.is_boolean() ? values[next].boolean() : values[next].number() != 0; break;
            default: {
              const std::int32_t i = std::int32_t(values[next].number());
              std::memcpy(&word, &i, 4);
            }
          }
          std::memcpy(at, &word, 4);  // little-endian host assumed, as the .bin files are
        }
      }
    }
  }
  if (openGlDepthRange && !adjusted) members.bad("no clipFromModel to adjust for Vulkan's depth range");
  return bytes;
}

VkFormat attributeFormat(const Node& attribute) {
  if (attribute["component_type"].str() != "float32") attribute["component_type"].bad("only float32 is handled");
  const std::string t = attribute["type"].str();
  if (t == "float") return VK_FORMAT_R32_SFLOAT;
  if (t == "vec2") return VK_FORMAT_R32G32_SFLOAT;
  if (t == "vec3") return VK_FORMAT_R32G32B32_SFLOAT;
  if (t == "vec4") return VK_FORMAT_R32G32B32A32_SFLOAT;
  attribute["type"].bad("unsupported type");
}

std::uint32_t formatBytes(VkFormat f) {
  return f == VK_FORMAT_R32_SFLOAT ? 4 : f == VK_FORMAT_R32G32_SFLOAT ? 8 : f == VK_FORMAT_R32G32B32_SFLOAT ? 12 : 16;
}

// The geometry of one program: the .bin file and its views, checked so that no
// draw reads outside its buffer (an out-of-range index is undefined in Vulkan).
void readGeometry(const Node& g, const fs::path& dir, Program& p) {
  const fs::path bin = dir / g["uri"].str();
  const std::string data = readText(bin);
  p.geometry.assign(data.begin(), data.end());
  if (g["byte_length"].unsignedInt() != p.geometry.size()) g["byte_length"].bad(bin.string() + " has " + std::to_string(p.geometry.size()) + " bytes");
  if (g.v.contains("byte_order") && g["byte_order"].str() != "little_endian") g["byte_order"].bad("expected little_endian");
  const Node vbv = g["vertex_buffer_view"];
  p.vertexOffset = vbv["byte_offset"].unsignedInt();
  const std::uint64_t vertexBytes = vbv["byte_length"].unsignedInt();
  p.stride = vbv["byte_stride"].u32();
  if (p.stride == 0 || p.vertexOffset + vertexBytes > p.geometry.size()) vbv.bad("outside the file, or stride 0");
  const std::uint64_t vertices = vertexBytes / p.stride;

  const Node attributes = g["attributes"];
  if (!attributes.v.is_object()) attributes.bad("expected an object");
  for (auto it = attributes.v.begin(); it != attributes.v.end(); ++it) {
    const Node a = attributes[it.key().c_str()];
    Attribute attribute{a["location"].u32(), a["byte_offset"].u32(), attributeFormat(a)};
    if (attribute.offset + formatBytes(attribute.format) > p.stride) a.bad("does not fit in byte_stride");
    if (a["count"].unsignedInt() > vertices) a["count"].bad("more vertices than the vertex buffer view holds");
    p.attributes.push_back(attribute);
  }

  const Node draw = g["draw"];
  const std::string call = draw["call"].str();
  p.drawCount = draw["count"].u32();
  if (g.v.contains("mode") && g["mode"].str() != "triangles") g["mode"].bad("only triangles are handled");
  if (call == "arrays") {
    if (p.drawCount > vertices) draw["count"].bad("more vertices than the buffer holds");
  } else if (call == "elements") {
    p.indexed = true;
    const Node ibv = g["index_buffer_view"];
    if (g["indices"]["component_type"].str() != "uint32") g["indices"]["component_type"].bad("only uint32 is handled");
    p.indexOffset = ibv["byte_offset"].unsignedInt();
    const std::uint64_t indexBytes = ibv["byte_length"].unsignedInt();
    // vkCmdBindIndexBuffer: the offset must be a multiple of the index size (4).
    if (p.indexOffset % 4 || p.indexOffset + indexBytes > p.geometry.size() || std::uint64_t(p.drawCount) * 4 > indexBytes) {
      ibv.bad("outside the file, not 4-byte aligned, or shorter than draw.count indices");
    }
    for (std::uint32_t i = 0; i < p.drawCount; ++i) {
      std::uint32_t index;
      std::memcpy(&index, p.geometry.data() + p.indexOffset + 4 * std::size_t(i), 4);
      if (index >= vertices) ibv.bad("index " + std::to_string(i) + " is " + std::to_string(index) + ", past the vertices");
    }
  } else {
    draw["call"].bad("expected \"elements\" or \"arrays\"");
  }
}

Export readExport(const fs::path& dir) {
  const std::string file = (dir / "uniforms.json").string();
  json root;
  try {
    root = json::parse(readText(file));
  } catch (const json::exception& e) {
    fail(file + ": not valid JSON: " + e.what());
  }
  const Node top{root, file, ""};
  Export x;
  x.width = top["image"]["width"].u32();
  x.height = top["image"]["height"].u32();
  if (x.width == 0 || x.height == 0) top["image"].bad("empty image");

  const Node raster = top["raster"];
  const std::string cull = raster["cull"].str(), front = raster["front_face"].str();
  if (cull == "none") x.cull = VK_CULL_MODE_NONE;
  else if (cull == "back") x.cull = VK_CULL_MODE_BACK_BIT;
  else if (cull == "front") x.cull = VK_CULL_MODE_FRONT_BIT;
  else raster["cull"].bad("expected none, back or front");
  if (front == "ccw") x.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  else if (front == "cw") x.frontFace = VK_FRONT_FACE_CLOCKWISE;
  else raster["front_face"].bad("expected ccw or cw");
  x.depthTest = raster["depth"]["test"].boolean();
  x.depthWrite = raster["depth"]["write"].boolean();
  const std::string func = raster["depth"]["func"].str();
  const char* names[] = {"never", "less", "equal", "lequal", "greater", "notequal", "gequal", "always"};
  const auto it = std::find(std::begin(names), std::end(names), func);
  if (it == std::end(names)) raster["depth"]["func"].bad("unknown depth function");
  x.depthCompare = VkCompareOp(it - std::begin(names));  // VK_COMPARE_OP_NEVER .. ALWAYS, in this order
  const std::string clipDepth = raster["clip_depth"].str();
  if (clipDepth != "negative_one_to_one" && clipDepth != "zero_to_one") raster["clip_depth"].bad("unknown range");
  x.openGlDepthRange = clipDepth == "negative_one_to_one";
  // reversed_z needs nothing here: it is in the matrix, the depth function and
  // the clear value, all given.

  const Node clear = top["clear"];
  if (clear["color"].size() != 4) clear["color"].bad("expected 4 numbers");
  for (std::size_t i = 0; i < 4; ++i) x.clearColor[i] = float(clear["color"][i].number());
  x.clearDepth = float(clear["depth"].number());
  x.clearId = clear["primitive_id"].u32();

  const Node programs = top["programs"];
  for (std::size_t i = 0; i < programs.size(); ++i) {
    const Node p = programs[i];
    Program program;
    program.name = p["name"].str();
    program.vertexShader = dir / p["files"]["450"]["vertex"].str();
    program.fragmentShader = dir / p["files"]["450"]["fragment"].str();
    readGeometry(p["geometry"], dir, program);
    program.uniformBlock = uniformBlock(p, x.openGlDepthRange);
    x.programs.push_back(std::move(program));
  }
  return x;
}

// GLSL 450 to SPIR-V, in-process, with glslang's C interface (the reference
// compiler; Debian 12's libshaderc.so leaves glslang's symbols undefined).
// Without the geometryShader feature the fragment shader's ID output is cut
// out: gl_PrimitiveID in a fragment shader needs the Geometry SPIR-V
// capability (Spec, appendix "SPIR-V Environment"), i.e. that feature.
std::vector<std::uint32_t> compileGlsl(const fs::path& file, glslang_stage_t stage, bool dropPrimitiveId) {
  std::string source = readText(file);
  if (dropPrimitiveId) {
    // The export's form: "layout(location = 1) out uint primitiveId;" and one
    // statement using gl_PrimitiveID. Drop both lines.
    std::istringstream in(source);
    std::string line, kept;
    while (std::getline(in, line)) {
      if (line.find("gl_PrimitiveID") == std::string::npos && line.find("out uint primitiveId") == std::string::npos) {
        kept += line + "\n";
      }
    }
    source = kept;
  }
  const auto messages = glslang_messages_t(GLSLANG_MSG_SPV_RULES_BIT | GLSLANG_MSG_VULKAN_RULES_BIT);
  glslang_input_t input{};
  input.language = GLSLANG_SOURCE_GLSL;
  input.stage = stage;
  input.client = GLSLANG_CLIENT_VULKAN;
  input.client_version = GLSLANG_TARGET_VULKAN_1_1;
  input.target_language = GLSLANG_TARGET_SPV;
  input.target_language_version = GLSLANG_TARGET_SPV_1_3;  // the SPIR-V of Vulkan 1.1
  input.code = source.c_str();
  input.default_version = 450;
  input.default_profile = GLSLANG_NO_PROFILE;
  input.messages = messages;
  input.resource = glslang_default_resource();
  glslang_shader_t* shader = glslang_shader_create(&input);
  glslang_program_t* program = glslang_program_create();
  std::string log;
  bool ok = glslang_shader_preprocess(shader, &input) && glslang_shader_parse(shader, &input);
  if (!ok) log = glslang_shader_get_info_log(shader);
  if (ok) {
    glslang_program_add_shader(program, shader);
    ok = glslang_program_link(program, messages);
    if (!ok) log = glslang_program_get_info_log(program);
  }
  std::vector<std::uint32_t> spirv;
  if (ok) {
    glslang_program_SPIRV_generate(program, stage);
    spirv.resize(glslang_program_SPIRV_get_size(program));  // in 32-bit words
    glslang_program_SPIRV_get(program, spirv.data());
    if (const char* m = glslang_program_SPIRV_get_messages(program); m && *m) std::cerr << file.string() << ": " << m;
  }
  glslang_program_delete(program);
  glslang_shader_delete(shader);
  if (!ok || spirv.empty()) fail(file.string() + ": GLSL to SPIR-V failed:\n" + log);
  return spirv;
}

// ---------------------------------------------------------------------------
// 3. Vulkan
// ---------------------------------------------------------------------------

// Each object's destroy call is pushed here as it is created; they run in the
// reverse order when the Cleanup goes away, on success and on an error alike.
class Cleanup {
 public:
  void add(std::function<void()> step) { steps_.push_back(std::move(step)); }
  ~Cleanup() {
    for (auto it = steps_.rbegin(); it != steps_.rend(); ++it) (*it)();
  }

 private:
  std::vector<std::function<void()>> steps_;
};

VkInstance createInstance(Cleanup& cleanup) {
  std::uint32_t version = VK_API_VERSION_1_0;
  VK_CHECK(vkEnumerateInstanceVersion(&version));  // a 1.1 loader has it
  if (version < VK_API_VERSION_1_1) fail("the Vulkan loader supports 1.0 only; 1.1 is needed");
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "tessera-vk";
  app.apiVersion = VK_API_VERSION_1_1;  // the highest version this program uses
  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pApplicationInfo = &app;  // no layers, no extensions: offscreen needs no surface
  VkInstance instance = VK_NULL_HANDLE;
  const VkResult r = vkCreateInstance(&info, nullptr, &instance);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER) fail("vkCreateInstance: no Vulkan driver found (VK_ERROR_INCOMPATIBLE_DRIVER)");
  check(r, "vkCreateInstance");
  cleanup.add([=] { vkDestroyInstance(instance, nullptr); });
  return instance;
}

std::vector<VkPhysicalDevice> physicalDevices(VkInstance instance) {
  std::uint32_t count = 0;
  VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, nullptr));
  std::vector<VkPhysicalDevice> devices(count);
  VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, devices.data()));
  devices.resize(count);
  return devices;
}

std::string versionText(std::uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) + "." +
         std::to_string(VK_API_VERSION_PATCH(v));
}

const char* typeName(VkPhysicalDeviceType t) {
  switch (t) {
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
  }
}

void listDevices(VkInstance instance) {
  const std::vector<VkPhysicalDevice> devices = physicalDevices(instance);
  if (devices.empty()) std::cout << "no Vulkan devices\n";
  for (std::size_t i = 0; i < devices.size(); ++i) {
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(devices[i], &p);
    VkPhysicalDeviceFeatures f;
    vkGetPhysicalDeviceFeatures(devices[i], &f);
    std::cout << i << ": " << p.deviceName << " (" << typeName(p.deviceType) << ", Vulkan "
              << versionText(p.apiVersion) << (f.geometryShader ? "" : ", no geometryShader: no primitive IDs")
              << ")\n";
  }
}

// Everything the drawing needs about the device.
struct Gpu {
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;
  std::uint32_t queueFamily = 0;
  VkPhysicalDeviceMemoryProperties memory{};
  bool primitiveIds = false;  // the geometryShader feature is there and enabled
  std::string name;
};

Gpu openDevice(VkInstance instance, std::uint32_t index, Cleanup& cleanup) {
  const std::vector<VkPhysicalDevice> devices = physicalDevices(instance);
  if (devices.empty()) fail("no Vulkan physical device");
  if (index >= devices.size()) {
    fail("--device " + std::to_string(index) + ": there are " + std::to_string(devices.size()) + " device(s) (--list-devices)");
  }
  Gpu gpu;
  gpu.physical = devices[index];
  VkPhysicalDeviceProperties props;
  vkGetPhysicalDeviceProperties(gpu.physical, &props);
  gpu.name = props.deviceName;
  // A negative viewport height is core in 1.1 (VK_KHR_maintenance1; Spec, "Controlling the Viewport").
  if (props.apiVersion < VK_API_VERSION_1_1) fail(gpu.name + " supports Vulkan " + versionText(props.apiVersion) + "; 1.1 is needed");
  vkGetPhysicalDeviceMemoryProperties(gpu.physical, &gpu.memory);

  std::uint32_t families = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(gpu.physical, &families, nullptr);
  std::vector<VkQueueFamilyProperties> family(families);
  vkGetPhysicalDeviceQueueFamilyProperties(gpu.physical, &families, family.data());
  gpu.queueFamily = families;
  for (std::uint32_t i = 0; i < families; ++i) {
    if (family[i].queueFlags & VK_QUEUE_GRAPHICS_BIT) {
      gpu.queueFamily = i;
      break;
    }
  }
  if (gpu.queueFamily == families) fail(gpu.name + " has no graphics queue");

  VkPhysicalDeviceFeatures supported;
  vkGetPhysicalDeviceFeatures(gpu.physical, &supported);
  VkPhysicalDeviceFeatures enabled{};
  enabled.geometryShader = supported.geometryShader;  // for gl_PrimitiveID in the fragment shader
  gpu.primitiveIds = supported.geometryShader;

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queue{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue.queueFamilyIndex = gpu.queueFamily;
  queue.queueCount = 1;
  queue.pQueuePriorities = &priority;
  VkDeviceCreateInfo info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  info.queueCreateInfoCount = 1;
  info.pQueueCreateInfos = &queue;
  info.pEnabledFeatures = &enabled;
  VK_CHECK(vkCreateDevice(gpu.physical, &info, nullptr, &gpu.device));
  const VkDevice device = gpu.device;
  cleanup.add([=] { vkDestroyDevice(device, nullptr); });
  vkGetDeviceQueue(gpu.device, gpu.queueFamily, 0, &gpu.queue);
  return gpu;
}

// A memory type allowed by `allowed` (VkMemoryRequirements::memoryTypeBits)
// with all of `need`, preferring one that also has `prefer` (Spec, "Device Memory").
std::uint32_t memoryType(const Gpu& gpu, std::uint32_t allowed, VkMemoryPropertyFlags need, VkMemoryPropertyFlags prefer) {
  for (VkMemoryPropertyFlags want : {need | prefer, need}) {
    for (std::uint32_t i = 0; i < gpu.memory.memoryTypeCount; ++i) {
      if ((allowed & (1u << i)) && (gpu.memory.memoryTypes[i].propertyFlags & want) == want) return i;
    }
  }
  fail("no suitable memory type on " + gpu.name);
}

VkDeviceMemory allocate(const Gpu& gpu, const VkMemoryRequirements& req, VkMemoryPropertyFlags need,
                        VkMemoryPropertyFlags prefer, Cleanup& cleanup) {
  VkMemoryAllocateInfo info{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  info.allocationSize = req.size;
  info.memoryTypeIndex = memoryType(gpu, req.memoryTypeBits, need, prefer);
  VkDeviceMemory memory = VK_NULL_HANDLE;
  VK_CHECK(vkAllocateMemory(gpu.device, &info, nullptr, &memory));
  const VkDevice device = gpu.device;
  cleanup.add([=] { vkFreeMemory(device, memory, nullptr); });
  return memory;
}

// A buffer in host-visible, coherent memory, mapped for its whole life
// (simple, and on lavapipe all memory is host memory anyway; a discrete GPU
// would rather copy vertex data into device-local memory).
struct Buffer {
  VkBuffer buffer = VK_NULL_HANDLE;
  void* mapped = nullptr;
};

Buffer createBuffer(const Gpu& gpu, VkDeviceSize size, VkBufferUsageFlags usage, Cleanup& cleanup) {
  Buffer b;
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = std::max<VkDeviceSize>(size, 4);
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VK_CHECK(vkCreateBuffer(gpu.device, &info, nullptr, &b.buffer));
  const VkDevice device = gpu.device;
  const VkBuffer buffer = b.buffer;
  cleanup.add([=] { vkDestroyBuffer(device, buffer, nullptr); });
  VkMemoryRequirements req;
  vkGetBufferMemoryRequirements(gpu.device, b.buffer, &req);
  // HOST_CACHED preferred: the read-back buffers are read by the CPU.
  const VkDeviceMemory memory = allocate(gpu, req, VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT,
                                         VK_MEMORY_PROPERTY_HOST_CACHED_BIT, cleanup);
  VK_CHECK(vkBindBufferMemory(gpu.device, b.buffer, memory, 0));
  VK_CHECK(vkMapMemory(gpu.device, memory, 0, VK_WHOLE_SIZE, 0, &b.mapped));  // unmapped by vkFreeMemory
  return b;
}

struct Attachment {
  VkFormat format;
  VkImage image = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
};

// A 2D render target in device-local memory that can be copied from.
Attachment createAttachment(const Gpu& gpu, VkFormat format, std::uint32_t width, std::uint32_t height, Cleanup& cleanup) {
  const bool depth = format == VK_FORMAT_D32_SFLOAT;
  const VkFormatFeatureFlags need = VK_FORMAT_FEATURE_TRANSFER_SRC_BIT |
      (depth ? VK_FORMAT_FEATURE_DEPTH_STENCIL_ATTACHMENT_BIT : VK_FORMAT_FEATURE_COLOR_ATTACHMENT_BIT);
  VkFormatProperties props;
  vkGetPhysicalDeviceFormatProperties(gpu.physical, format, &props);
  if ((props.optimalTilingFeatures & need) != need) {
    fail(gpu.name + " cannot render to format " + std::to_string(int(format)) + " and copy it (VkFormat)");
  }
  Attachment a{format};
  VkImageCreateInfo info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
  info.imageType = VK_IMAGE_TYPE_2D;
  info.format = format;
  info.extent = {width, height, 1};
  info.mipLevels = 1;
  info.arrayLayers = 1;
  info.samples = VK_SAMPLE_COUNT_1_BIT;
  info.tiling = VK_IMAGE_TILING_OPTIMAL;
  info.usage = VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
               (depth ? VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT : VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT);
  info.initialLayout = VK_IMAGE_LAYOUT_UNDEFINED;
  VK_CHECK(vkCreateImage(gpu.device, &info, nullptr, &a.image));
  const VkDevice device = gpu.device;
  const VkImage image = a.image;
  cleanup.add([=] { vkDestroyImage(device, image, nullptr); });
  VkMemoryRequirements req;
  vkGetImageMemoryRequirements(gpu.device, a.image, &req);
  VK_CHECK(vkBindImageMemory(gpu.device, a.image, allocate(gpu, req, 0, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT, cleanup), 0));
  VkImageViewCreateInfo view{VK_STRUCTURE_TYPE_IMAGE_VIEW_CREATE_INFO};
  view.image = a.image;
  view.viewType = VK_IMAGE_VIEW_TYPE_2D;
  view.format = format;
  view.subresourceRange = {VkImageAspectFlags(depth ? VK_IMAGE_ASPECT_DEPTH_BIT : VK_IMAGE_ASPECT_COLOR_BIT), 0, 1, 0, 1};
  VK_CHECK(vkCreateImageView(gpu.device, &view, nullptr, &a.view));
  const VkImageView v = a.view;
  cleanup.add([=] { vkDestroyImageView(device, v, nullptr); });
  return a;
}

// One subpass writing colour (location 0), IDs (location 1, when the device
// can) and depth; cleared on load, left in TRANSFER_SRC_OPTIMAL for the copy.
VkRenderPass createRenderPass(const Gpu& gpu, const std::vector<Attachment>& color, Cleanup& cleanup) {
  std::vector<VkAttachmentDescription> descriptions;
  std::vector<VkAttachmentReference> colorRefs;
  for (const Attachment& a : color) {
    colorRefs.push_back({std::uint32_t(descriptions.size()), VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL});
    descriptions.push_back({0, a.format, VK_SAMPLE_COUNT_1_BIT, VK_ATTACHMENT_LOAD_OP_CLEAR, VK_ATTACHMENT_STORE_OP_STORE,
                            VK_ATTACHMENT_LOAD_OP_DONT_CARE, VK_ATTACHMENT_STORE_OP_DONT_CARE,
                            VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL});
  }
  const VkAttachmentReference depthRef{std::uint32_t(descriptions.size()), VK_IMAGE_LAYOUT_DEPTH_STENCIL_ATTACHMENT_OPTIMAL};
  descriptions.push_back({0, VK_FORMAT_D32_SFLOAT, VK_SAMPLE_COUNT_1_BIT, VK_ATTACHMENT_LOAD_OP_CLEAR,
                          VK_ATTACHMENT_STORE_OP_STORE, VK_ATTACHMENT_LOAD_OP_DONT_CARE, VK_ATTACHMENT_STORE_OP_DONT_CARE,
                          VK_IMAGE_LAYOUT_UNDEFINED, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL});
  VkSubpassDescription subpass{};
  subpass.pipelineBindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  subpass.colorAttachmentCount = std::uint32_t(colorRefs.size());
  subpass.pColorAttachments = colorRefs.data();
  subpass.pDepthStencilAttachment = &depthRef;
  // The attachment writes (and the final layout transitions) happen before the
  // copies read the images (Spec, "Render Pass Creation", VkSubpassDependency).
  VkSubpassDependency after{};
  after.srcSubpass = 0;
  after.dstSubpass = VK_SUBPASS_EXTERNAL;
  after.srcStageMask = VK_PIPELINE_STAGE_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_LATE_FRAGMENT_TESTS_BIT;
  after.srcAccessMask = VK_ACCESS_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT;
  after.dstStageMask = VK_PIPELINE_STAGE_TRANSFER_BIT;
  after.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
  VkRenderPassCreateInfo info{VK_STRUCTURE_TYPE_RENDER_PASS_CREATE_INFO};
  info.attachmentCount = std::uint32_t(descriptions.size());
  info.pAttachments = descriptions.data();
  info.subpassCount = 1;
  info.pSubpasses = &subpass;
  info.dependencyCount = 1;
  info.pDependencies = &after;
  VkRenderPass pass = VK_NULL_HANDLE;
  VK_CHECK(vkCreateRenderPass(gpu.device, &info, nullptr, &pass));
  const VkDevice device = gpu.device;
  cleanup.add([=] { vkDestroyRenderPass(device, pass, nullptr); });
  return pass;
}

VkShaderModule shaderModule(const Gpu& gpu, const std::vector<std::uint32_t>& spirv, Cleanup& cleanup) {
  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = spirv.size() * 4;
  info.pCode = spirv.data();
  VkShaderModule module = VK_NULL_HANDLE;
  VK_CHECK(vkCreateShaderModule(gpu.device, &info, nullptr, &module));
  const VkDevice device = gpu.device;
  cleanup.add([=] { vkDestroyShaderModule(device, module, nullptr); });
  return module;
}

// The fixed-function state of uniforms.json's `raster` plus the program's
// shaders and vertex layout.
VkPipeline createPipeline(const Gpu& gpu, const Export& x, const Program& p, VkRenderPass pass, VkPipelineLayout layout,
                          std::uint32_t colorAttachments, Cleanup& cleanup) {
  const bool drop = !gpu.primitiveIds;
  const VkShaderModule vs = shaderModule(gpu, compileGlsl(p.vertexShader, GLSLANG_STAGE_VERTEX, false), cleanup);
  const VkShaderModule fs = shaderModule(gpu, compileGlsl(p.fragmentShader, GLSLANG_STAGE_FRAGMENT, drop), cleanup);
  VkPipelineShaderStageCreateInfo stages[2] = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                               {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = vs;
  stages[0].pName = "main";
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = fs;
  stages[1].pName = "main";

  // One interleaved vertex buffer at binding 0; attributes at their locations.
  const VkVertexInputBindingDescription binding{0, p.stride, VK_VERTEX_INPUT_RATE_VERTEX};
  std::vector<VkVertexInputAttributeDescription> attributes;
  for (const Attribute& a : p.attributes) attributes.push_back({a.location, 0, a.format, a.offset});
  VkPipelineVertexInputStateCreateInfo vertexInput{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  vertexInput.vertexBindingDescriptionCount = 1;
  vertexInput.pVertexBindingDescriptions = &binding;
  vertexInput.vertexAttributeDescriptionCount = std::uint32_t(attributes.size());
  vertexInput.pVertexAttributeDescriptions = attributes.data();
  VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;

  // The y flip: a viewport of height -H at y = H maps NDC y = +1 (up) to
  // framebuffer row 0, the top row of the image files (Spec, "Controlling the
  // Viewport": y_f = (p_y / 2) y_d + o_y, here p_y = -H, o_y = H / 2). Rows then
  // come back top to bottom: no flip when reading back. The mirror also flips
  // the sign of the area that decides a triangle's facing (Spec, "Basic
  // Polygon Rasterization"), so the scene's counter-clockwise front faces are
  // VK_FRONT_FACE_COUNTER_CLOCKWISE, as in OpenGL (checked: culling matches).
  const VkViewport viewport{0.0f, float(x.height), float(x.width), -float(x.height), 0.0f, 1.0f};
  const VkRect2D scissor{{0, 0}, {x.width, x.height}};
  VkPipelineViewportStateCreateInfo viewportState{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  viewportState.viewportCount = 1;
  viewportState.pViewports = &viewport;
  viewportState.scissorCount = 1;
  viewportState.pScissors = &scissor;

  VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  raster.polygonMode = VK_POLYGON_MODE_FILL;
  raster.cullMode = x.cull;
  raster.frontFace = x.frontFace;
  raster.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  // Depth writes happen only with the test enabled (Spec, "Depth Test"), as in Tessera.
  VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  depth.depthTestEnable = x.depthTest;
  depth.depthWriteEnable = x.depthWrite;
  depth.depthCompareOp = x.depthCompare;
  // No blending: each fragment replaces the pixel, as in Tessera.
  std::vector<VkPipelineColorBlendAttachmentState> blend(colorAttachments);
  for (auto& b : blend) {
    b.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT | VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
  }
  VkPipelineColorBlendStateCreateInfo blendState{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  blendState.attachmentCount = colorAttachments;
  blendState.pAttachments = blend.data();

  VkGraphicsPipelineCreateInfo info{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO};
  info.stageCount = 2;
  info.pStages = stages;
  info.pVertexInputState = &vertexInput;
  info.pInputAssemblyState = &assembly;
  info.pViewportState = &viewportState;
  info.pRasterizationState = &raster;
  info.pMultisampleState = &multisample;
  info.pDepthStencilState = &depth;
  info.pColorBlendState = &blendState;
  info.layout = layout;
  info.renderPass = pass;
  info.subpass = 0;
  VkPipeline pipeline = VK_NULL_HANDLE;
  const VkResult r = vkCreateGraphicsPipelines(gpu.device, VK_NULL_HANDLE, 1, &info, nullptr, &pipeline);
  check(r, ("vkCreateGraphicsPipelines (program " + p.name + ")").c_str());
  const VkDevice device = gpu.device;
  cleanup.add([=] { vkDestroyPipeline(device, pipeline, nullptr); });
  return pipeline;
}

// What comes back from the GPU: rows top to bottom, tightly packed.
struct Frame {
  std::vector<float> color;       // RGBA, as the shaders wrote it (unclamped)
  std::vector<float> depth;       // window depth
  std::vector<std::uint32_t> ids; // empty without the geometryShader feature
};

Frame render(const Gpu& gpu, const Export& x, Cleanup& cleanup) {
  const VkDevice device = gpu.device;
  const std::uint32_t w = x.width, h = x.height;
  const VkDeviceSize pixels = VkDeviceSize(w) * h;

  // Attachments: colour, IDs (if the device can), depth.
  std::vector<Attachment> color = {createAttachment(gpu, VK_FORMAT_R32G32B32A32_SFLOAT, w, h, cleanup)};
  if (gpu.primitiveIds) color.push_back(createAttachment(gpu, VK_FORMAT_R32_UINT, w, h, cleanup));
  const Attachment depth = createAttachment(gpu, VK_FORMAT_D32_SFLOAT, w, h, cleanup);
  const VkRenderPass pass = createRenderPass(gpu, color, cleanup);
  std::vector<VkImageView> views;
  for (const Attachment& a : color) views.push_back(a.view);
  views.push_back(depth.view);
  VkFramebufferCreateInfo fbInfo{VK_STRUCTURE_TYPE_FRAMEBUFFER_CREATE_INFO};
  fbInfo.renderPass = pass;
  fbInfo.attachmentCount = std::uint32_t(views.size());
  fbInfo.pAttachments = views.data();
  fbInfo.width = w;
  fbInfo.height = h;
  fbInfo.layers = 1;
  VkFramebuffer framebuffer = VK_NULL_HANDLE;
  VK_CHECK(vkCreateFramebuffer(device, &fbInfo, nullptr, &framebuffer));
  cleanup.add([=] { vkDestroyFramebuffer(device, framebuffer, nullptr); });

  // The uniform block at set 0, binding 0, seen by both stages.
  VkDescriptorSetLayoutBinding uboBinding{0, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, 1,
                                          VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT, nullptr};
  VkDescriptorSetLayoutCreateInfo setInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  setInfo.bindingCount = 1;
  setInfo.pBindings = &uboBinding;
  VkDescriptorSetLayout setLayout = VK_NULL_HANDLE;
  VK_CHECK(vkCreateDescriptorSetLayout(device, &setInfo, nullptr, &setLayout));
  cleanup.add([=] { vkDestroyDescriptorSetLayout(device, setLayout, nullptr); });
  VkPipelineLayoutCreateInfo layoutInfo{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  layoutInfo.setLayoutCount = 1;
  layoutInfo.pSetLayouts = &setLayout;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VK_CHECK(vkCreatePipelineLayout(device, &layoutInfo, nullptr, &layout));
  cleanup.add([=] { vkDestroyPipelineLayout(device, layout, nullptr); });
  const std::uint32_t programs = std::uint32_t(std::max<std::size_t>(x.programs.size(), 1));
  VkDescriptorPoolSize poolSize{VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, programs};
  VkDescriptorPoolCreateInfo poolInfo{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  poolInfo.maxSets = programs;
  poolInfo.poolSizeCount = 1;
  poolInfo.pPoolSizes = &poolSize;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VK_CHECK(vkCreateDescriptorPool(device, &poolInfo, nullptr, &pool));
  cleanup.add([=] { vkDestroyDescriptorPool(device, pool, nullptr); });

  // Per program: its pipeline, geometry buffer, uniform buffer and descriptor set.
  struct Draw {
    VkPipeline pipeline;
    VkBuffer geometry;
    VkDescriptorSet set;
  };
  std::vector<Draw> draws;
  for (const Program& p : x.programs) {
    Draw d{};
    d.pipeline = createPipeline(gpu, x, p, pass, layout, std::uint32_t(color.size()), cleanup);
    // The .bin as one buffer: the vertex view and the index view are offsets in it.
    const Buffer geometry = createBuffer(gpu, p.geometry.size(),
                                         VK_BUFFER_USAGE_VERTEX_BUFFER_BIT | VK_BUFFER_USAGE_INDEX_BUFFER_BIT, cleanup);
    std::memcpy(geometry.mapped, p.geometry.data(), p.geometry.size());
    d.geometry = geometry.buffer;
    const Buffer ubo = createBuffer(gpu, p.uniformBlock.size(), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, cleanup);
    std::memcpy(ubo.mapped, p.uniformBlock.data(), p.uniformBlock.size());
    VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    alloc.descriptorPool = pool;
    alloc.descriptorSetCount = 1;
    alloc.pSetLayouts = &setLayout;
    VK_CHECK(vkAllocateDescriptorSets(device, &alloc, &d.set));  // freed with the pool
    const VkDescriptorBufferInfo bufferInfo{ubo.buffer, 0, VK_WHOLE_SIZE};
    VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    write.dstSet = d.set;
    write.dstBinding = 0;
    write.descriptorCount = 1;
    write.descriptorType = VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    write.pBufferInfo = &bufferInfo;
    vkUpdateDescriptorSets(device, 1, &write, 0, nullptr);
    draws.push_back(d);
  }

  // Host buffers for the copies back: RGBA32F, R32UI and D32 are 16, 4, 4 bytes a texel.
  const Buffer colorOut = createBuffer(gpu, pixels * 16, VK_BUFFER_USAGE_TRANSFER_DST_BIT, cleanup);
  const Buffer idsOut = createBuffer(gpu, pixels * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, cleanup);
  const Buffer depthOut = createBuffer(gpu, pixels * 4, VK_BUFFER_USAGE_TRANSFER_DST_BIT, cleanup);

  VkCommandPoolCreateInfo cpInfo{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  cpInfo.queueFamilyIndex = gpu.queueFamily;
  VkCommandPool commandPool = VK_NULL_HANDLE;
  VK_CHECK(vkCreateCommandPool(device, &cpInfo, nullptr, &commandPool));
  cleanup.add([=] { vkDestroyCommandPool(device, commandPool, nullptr); });
  VkCommandBufferAllocateInfo cbInfo{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  cbInfo.commandPool = commandPool;
  cbInfo.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  cbInfo.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VK_CHECK(vkAllocateCommandBuffers(device, &cbInfo, &cmd));
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(cmd, &begin));

  // Clear to uniforms.json's `clear`: colour, "no primitive" ID, depth.
  std::vector<VkClearValue> clears(views.size());
  std::memcpy(clears[0].color.float32, x.clearColor, sizeof x.clearColor);
  if (gpu.primitiveIds) clears[1].color.uint32[0] = x.clearId;
  clears.back().depthStencil = {x.clearDepth, 0};
  VkRenderPassBeginInfo rp{VK_STRUCTURE_TYPE_RENDER_PASS_BEGIN_INFO};
  rp.renderPass = pass;
  rp.framebuffer = framebuffer;
  rp.renderArea = {{0, 0}, {w, h}};
  rp.clearValueCount = std::uint32_t(clears.size());
  rp.pClearValues = clears.data();
  vkCmdBeginRenderPass(cmd, &rp, VK_SUBPASS_CONTENTS_INLINE);
  // The programs in order, as Tessera draws the objects (the order decides depth ties).
  for (std::size_t i = 0; i < draws.size(); ++i) {
    const Program& p = x.programs[i];
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, draws[i].pipeline);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout, 0, 1, &draws[i].set, 0, nullptr);
    vkCmdBindVertexBuffers(cmd, 0, 1, &draws[i].geometry, &p.vertexOffset);
    if (p.indexed) {
      vkCmdBindIndexBuffer(cmd, draws[i].geometry, p.indexOffset, VK_INDEX_TYPE_UINT32);
      vkCmdDrawIndexed(cmd, p.drawCount, 1, 0, 0, 0);
    } else {
      vkCmdDraw(cmd, p.drawCount, 1, 0, 0);
    }
  }
  vkCmdEndRenderPass(cmd);

  // Copy each attachment (now TRANSFER_SRC_OPTIMAL) into its host buffer, row 0 first.
  auto copy = [&](const Attachment& a, const Buffer& to) {
    VkBufferImageCopy region{};
    region.imageSubresource = {VkImageAspectFlags(a.format == VK_FORMAT_D32_SFLOAT ? VK_IMAGE_ASPECT_DEPTH_BIT
                                                                                  : VK_IMAGE_ASPECT_COLOR_BIT), 0, 0, 1};
    region.imageExtent = {w, h, 1};  // bufferRowLength 0: rows tightly packed
    vkCmdCopyImageToBuffer(cmd, a.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, to.buffer, 1, &region);
  };
  copy(color[0], colorOut);
  if (gpu.primitiveIds) copy(color[1], idsOut);
  copy(depth, depthOut);
  // The copies' writes made available to the host (Spec, "Memory Dependencies";
  // the fence wait below then orders our reads after them).
  VkMemoryBarrier toHost{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  toHost.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
  toHost.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &toHost, 0, nullptr, 0,
                       nullptr);
  VK_CHECK(vkEndCommandBuffer(cmd));

  VkFenceCreateInfo fenceInfo{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence fence = VK_NULL_HANDLE;
  VK_CHECK(vkCreateFence(device, &fenceInfo, nullptr, &fence));
  cleanup.add([=] { vkDestroyFence(device, fence, nullptr); });
  cleanup.add([=] { vkDeviceWaitIdle(device); });  // runs first: nothing is destroyed while in use
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  VK_CHECK(vkQueueSubmit(gpu.queue, 1, &submit, fence));
  VK_CHECK(vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX));

  Frame f;
  const auto* c = static_cast<const float*>(colorOut.mapped);
  f.color.assign(c, c + pixels * 4);
  const auto* z = static_cast<const float*>(depthOut.mapped);
  f.depth.assign(z, z + pixels);
  if (gpu.primitiveIds) {
    const auto* id = static_cast<const std::uint32_t*>(idsOut.mapped);
    f.ids.assign(id, id + pixels);
  }
  return f;
}

// ---------------------------------------------------------------------------
// 4. The image files
// ---------------------------------------------------------------------------

// An image encoded in memory by OpenImageIO, then written to a temporary file
// next to its destination (write, fsync and close all checked) and renamed
// over it by commit(): a failure leaves no half-written output. (In memory
// because OpenImageIO 2.4's PNG writer does not report failed writes.)
class PendingFile {
 public:
  PendingFile(const std::string& file, int width, int height, const std::vector<std::string>& channels,
              OIIO::TypeDesc type, const void* pixels)
      : file_(file) {
    OIIO::ImageSpec spec(width, height, int(channels.size()), type);
    spec.channelnames = channels;
    spec.alpha_channel = channels.size() == 4 ? 3 : -1;
    spec.attribute("oiio:ColorSpace", "Linear");
    spec.attribute("DateTime", "");  // no time stamp (EXR capDate, TIFF DateTime): reproducible bytes
    if (lowerExtension(file) == ".exr") spec.attribute("compression", "zip");
    std::vector<unsigned char> bytes;
    OIIO::Filesystem::IOVecOutput memory(bytes);
    void* proxy = &memory;
    spec.attribute("oiio:ioproxy", OIIO::TypeDesc::PTR, &proxy);
    auto out = OIIO::ImageOutput::create(file);  // the extension picks the format
    if (!out) fail(file + ": " + OIIO::geterror());
    if (!out->supports("ioproxy")) fail(file + ": this format's writer cannot write to memory");
    if (!out->open(file, spec) || !out->write_image(type, pixels) || !out->close()) {
      fail(file + ": " + out->geterror());
    }
    temp_ = (fs::path(file).parent_path() /
             ("." + fs::path(file).filename().string() + "." + std::to_string(getpid()) + ".tmp")).string();
    const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) fail(file + ": cannot create " + temp_ + ": " + std::strerror(errno));
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        const int e = errno;
        ::close(fd);
        discard();
        fail(file + ": write failed: " + std::strerror(e));
      }
      done += std::size_t(n);
    }
    if (::fsync(fd) != 0 || ::close(fd) != 0) {
      discard();
      fail(file + ": write failed: " + std::strerror(errno));
    }
  }
  PendingFile(const PendingFile&) = delete;
  PendingFile& operator=(const PendingFile&) = delete;
  ~PendingFile() { discard(); }
  void commit() {
    if (std::rename(temp_.c_str(), file_.c_str()) != 0) fail(file_ + ": rename failed: " + std::strerror(errno));
    temp_.clear();
  }

 private:
  void discard() {
    if (!temp_.empty()) std::remove(temp_.c_str());
    temp_.clear();
  }
  std::string file_, temp_;
};

// The framebuffer's clamp: [0, 1], NaN to 0 (both comparisons false).
float clampUnit(float c) { return c > 0.0f ? (c < 1.0f ? c : 1.0f) : 0.0f; }

void writeOutputs(const Options& o, const Export& x, Frame& f) {
  const int w = int(x.width), h = int(x.height);
  std::vector<std::unique_ptr<PendingFile>> files;
  for (float& c : f.color) c = clampUnit(c);  // a float target does not clamp by itself
  if (lowerExtension(o.color) == ".png") {
    // 8-bit linear: floor(255 c + 1/2) = round(c * 255) for c in [0, 1].
    std::vector<std::uint8_t> bytes(f.color.size());
    for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = std::uint8_t(double(f.color[i]) * 255.0 + 0.5);
    files.push_back(std::make_unique<PendingFile>(o.color, w, h, std::vector<std::string>{"R", "G", "B", "A"},
                                                  OIIO::TypeDesc::UINT8, bytes.data()));
  } else {
    files.push_back(std::make_unique<PendingFile>(o.color, w, h, std::vector<std::string>{"R", "G", "B", "A"},
                                                  OIIO::TypeDesc::FLOAT, f.color.data()));
  }
  if (!o.depth.empty()) {
    files.push_back(std::make_unique<PendingFile>(o.depth, w, h, std::vector<std::string>{"Z"}, OIIO::TypeDesc::FLOAT,
                                                  f.depth.data()));
  }
  if (!o.ids.empty()) {
    files.push_back(std::make_unique<PendingFile>(o.ids, w, h, std::vector<std::string>{"id"}, OIIO::TypeDesc::UINT32,
                                                  f.ids.data()));
  }
  for (auto& file : files) file->commit();  // only once every file is encoded and on disk
}

int run(const Options& o) {
  Cleanup cleanup;  // declared first: destroyed last, after everything below
  const VkInstance instance = createInstance(cleanup);
  if (o.listDevices) {
    listDevices(instance);
    return 0;
  }
  checkOutputExtensions(o);
  const Gpu gpu = openDevice(instance, o.device, cleanup);
  if (!gpu.primitiveIds) {
    if (!o.ids.empty()) {
      fail("--primitive-ids: " + gpu.name + " lacks the geometryShader feature that gl_PrimitiveID in a fragment "
           "shader needs; no primitive IDs on this device (see --list-devices)");
    }
    std::cerr << "tessera-vk: " << gpu.name << " lacks geometryShader: the primitive-ID output is dropped\n";
  }

  // The export: the directory given, or one `tessera glsl` writes now.
  std::optional<TempDir> temp;
  fs::path dir = o.input;
  std::error_code ec;
  if (fs::is_directory(dir, ec)) {
    // The export's matrices are for its own aspect ratio: re-export to resize.
  } else if (fs::is_regular_file(dir, ec)) {
    temp.emplace();
    exportScene(o.input, temp->path, o.size);
    dir = temp->path;
  } else {
    fail(o.input + ": no such scene file or export directory");
  }
  const Export x = readExport(dir);
  if (!o.size.empty() && o.size != std::to_string(x.width) + "x" + std::to_string(x.height)) {
    fail("--size " + o.size + ": the export " + o.input + " is " + std::to_string(x.width) + "x" +
         std::to_string(x.height) + " (export the scene again with --size, or give the scene)");
  }

  glslang_initialize_process();  // once, before compiling (glslang's global tables)
  struct Finalize {
    ~Finalize() { glslang_finalize_process(); }
  } finalize;
  Frame frame = render(gpu, x, cleanup);
  writeOutputs(o, x, frame);
  std::cerr << "tessera-vk: " << o.color << ": " << x.width << "x" << x.height << ", " << x.programs.size()
            << " program(s) on " << gpu.name << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parseArguments(argc, argv));
  } catch (const UsageError& e) {
    std::cerr << "tessera-vk: " << e.what() << " (tessera-vk --help for usage)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "tessera-vk: " << e.what() << "\n";
    return 1;
  }
}
