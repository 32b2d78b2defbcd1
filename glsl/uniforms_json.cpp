// uniforms_json.cpp — uniforms.json (emitter.h, uniformsJson): the raster
// state, clear values, conventions, and per program its files, layout,
// geometry views, uniform values and the 450 block's std140 offsets.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "glsl/emitter.h"
#include "glsl/geometry_export.h"
#include "raster/depth_convention.h"

namespace tessera::glsl {

namespace {

// std140 (OpenGL 4.5 core spec, 7.6.2.2 "Standard Uniform Block Layout"):
// scalars align to 4; vec3 to 16 (size 12); a matN is N vec4 columns; every
// array element is rounded up to a vec4 (stride 16 for float, uint, vec3).
struct Std140Member {
  std::string name;
  int offset = 0;
  int arrayStride = 0;  // 0: not an array
  int size = 0;
};

std::vector<Std140Member> std140Layout(const std::vector<Uniform>& uniforms, int& blockSize) {
  std::vector<Std140Member> members;
  int offset = 0;
  auto alignTo = [](int value, int alignment) { return (value + alignment - 1) / alignment * alignment; };
  for (const Uniform& u : uniforms) {
    Std140Member m;
    m.name = u.name;
    int alignment = 4, size = 4;
    if (u.type == "vec3") alignment = 16, size = 12;
    if (u.type == "mat3") alignment = 16, size = 48;
    if (u.type == "mat4") alignment = 16, size = 64;
    if (u.arrayLength > 0) {
      alignment = 16;
      m.arrayStride = alignTo(size, 16);
      size = m.arrayStride * u.arrayLength;
    }
    m.offset = alignTo(offset, alignment);
    m.size = size;
    offset = m.offset + size;
    members.push_back(m);
  }
  blockSize = alignTo(offset, 16);
  return members;
}

}  // namespace

namespace {

const char* cullName(raster::CullMode mode) {
  switch (mode) {
    case raster::CullMode::None: return "none";
    case raster::CullMode::Back: return "back";
    case raster::CullMode::Front: return "front";
  }
  return "?";
}

const char* depthFuncName(raster::DepthFunc func) {
  constexpr std::array<const char*, 8> names = {"never", "less", "lequal", "equal", "greater", "gequal", "notequal", "always"};
  return names[std::size_t(func)];
}

}  // namespace

std::string uniformsJson(const scenes::Scene& scene, const std::vector<GlslProgram>& programs,
                         const std::optional<std::string>& sceneReference) {
  using json = nlohmann::ordered_json;
  json j;
  j["generator"] = "tessera glsl";
  j["scene"] = sceneReference ? json(*sceneReference) : json(nullptr);
  j["image"] = {{"width", scene.image.width},
                {"height", scene.image.height},
                {"background", {scene.image.background.r, scene.image.background.g, scene.image.background.b,
                                scene.image.background.a}}};
  const bool zeroToOne = scene.raster.clipDepth == raster::ClipDepthRange::ZeroToOne;
  j["raster"] = {{"front_face", "ccw"},
                 {"cull", cullName(scene.raster.cull)},
                 {"depth", {{"test", scene.raster.depth.test},
                            {"func", depthFuncName(scene.raster.depth.func)},
                            {"write", scene.raster.depth.write}}},
                 {"clip_depth", zeroToOne ? "zero_to_one" : "negative_one_to_one"},
                 {"reversed_z", scene.cameraSettings.depth.reversed},
                 {"clear_depth", raster::clearDepth(scene.cameraSettings.depth)}};
  // What `tessera render` clears to before the first object: the colour
  // plane to the background, depth to clear_depth, IDs to "no triangle".
  j["clear"] = {{"color", {scene.image.background.r, scene.image.background.g, scene.image.background.b,
                           scene.image.background.a}},
                {"depth", raster::clearDepth(scene.cameraSettings.depth)},
                {"primitive_id", raster::kNoPrimitive}};
  j["conventions"] = {
      {"clip_space",
       zeroToOne ? "z in [0, w] (the camera's clip_depth zero_to_one: Vulkan's and Direct3D's; in OpenGL "
                   "glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE)), depth range [0, 1]; y up in NDC. Vulkan (the "
                   "450 shaders use the same clipFromModel): draw with a negative viewport height "
                   "(VK_KHR_maintenance1, core in 1.1) so that y and the CCW front faces match"
                 : "OpenGL: z in [-w, w], depth range [0, 1]; y up in NDC. Vulkan (the 450 shaders use the "
                   "same clipFromModel): draw with a negative viewport height (VK_KHR_maintenance1, core in 1.1) "
                   "so that y and the CCW front faces match, and premultiply clipFromModel by z' = (z + w) / 2 "
                   "for Vulkan's [0, w] depth (or set the camera's clip_depth to zero_to_one)"},
      {"lighting_space", "eye space: positions by eyeFromModel, normals by normalMatrix (the cofactor "
                         "matrix of mat3(eyeFromModel) times sign(det), = inverse transpose * |det|; "
                         "normalized in the shader); viewer at the eye-space origin"},
      {"light_table", "lightPosition: eye-space position (positional lights) or unit eye-space direction "
                      "towards the light (directional), as shading::prepareLighting computes them"},
      {"material_products", "<side>Constant = emission + globalAmbient*k_a + sum_i k_a*L_ia; "
                            "<side>DiffuseProduct[i] = k_d*L_id; <side>SpecularProduct[i] = k_s*L_is"},
      {"matrices", "column-major, 16 (mat4) or 9 (mat3) floats"},
      {"color", "linear RGBA, unclamped in the shader; clamp to [0, 1] at the framebuffer write "
                "(UNORM targets do; float targets must clamp)"},
      {"flat_paths", "the mesh is expanded to 3 vertices per triangle (vertex 3t+k = corner k of "
                     "triangle t, drawn as arrays) carrying the face's model-space normal "
                     "(faceNormal, (p1-p0)x(p2-p0) normalized, 0 when degenerate) and, for "
                     "flat_constant, its centroid (p0+p1+p2)/3; flat lights each vertex and "
                     "interpolates, flat_constant lights the centroid into a flat varying"},
      {"primitive_id", "fragment output 1 (uint): firstPrimitiveId + gl_PrimitiveID (Vulkan: needs the "
                       "geometry-shader capability; drop the output if unsupported)"},
      {"numbers", "every value is the float Tessera uses, printed exactly"}};
  json list = json::array();
  for (const GlslProgram& p : programs) {
    json program;
    program["object"] = p.object;
    program["name"] = p.objectName;
    program["shading"] = shading::shadingPathName(p.path);
    program["two_sided"] = p.twoSided;
    program["specular_model"] =
        shading::specularModelName(scene.lighting.specularModel);
    program["features"] = {{"specular", p.features.hasSpecular},
                           {"attenuation", p.features.hasAttenuation},
                           {"spot", p.features.hasSpot}};
    const std::string stem = programStem(p);
    program["files"] = {{"330", {{"vertex", stem + ".330.vert"}, {"fragment", stem + ".330.frag"}}},
                        {"450", {{"vertex", stem + ".450.vert"}, {"fragment", stem + ".450.frag"}}}};
    json attributes = json::array();
    for (const VertexAttribute& a : p.layout.attributes) {
      attributes.push_back({{"name", a.name},
                            {"location", a.location},
                            {"type", "vec3"},
                            {"offset_bytes", a.offsetFloats * 4}});
    }
    const scenes::SceneObject& object = scene.objects[p.object];
    const std::size_t triangles = object.mesh.indices.size() / 3;
    program["vertex_layout"] = {
        {"indexed", p.layout.indexed},
        {"primitive", "triangles"},
        {"stride_bytes", p.layout.floatsPerVertex * 4},
        {"vertices", p.layout.indexed ? object.mesh.positions.size() : 3 * triangles},
        {"indices", p.layout.indexed ? object.mesh.indices.size() : 0},
        {"attributes", attributes}};
    const GeometryLayout g = geometryLayout(object, p);
    json accessors = json::object();
    for (const VertexAttribute& a : p.layout.attributes) {
      accessors[a.name] = {{"location", a.location},
                           {"byte_offset", a.offsetFloats * 4},
                           {"component_type", "float32"},
                           {"type", "vec" + std::to_string(a.components)},
                           {"count", g.vertexCount}};
    }
    program["geometry"] = {
        {"uri", g.uri},
        {"byte_length", g.totalBytes()},
        {"byte_order", "little_endian"},
        {"vertex_buffer_view", {{"byte_offset", 0}, {"byte_length", g.vertexBytes()}, {"byte_stride", g.vertexStride}}},
        {"index_buffer_view", g.indexCount ? json{{"byte_offset", g.vertexBytes()}, {"byte_length", g.indexBytes()}}
                                           : json(nullptr)},
        {"attributes", accessors},
        {"indices", g.indexCount ? json{{"component_type", "uint32"}, {"count", g.indexCount}} : json(nullptr)},
        {"mode", "triangles"},
        {"draw", g.indexCount ? json{{"call", "elements"}, {"count", g.indexCount}}
                              : json{{"call", "arrays"}, {"count", g.vertexCount}}}};
    program["first_primitive_id"] = p.firstPrimitiveId;
    json uniforms = json::object();
    for (const Uniform& u : p.uniforms) {
      json values = json::array();
      if (u.type == "uint") {
        values.push_back(std::uint32_t(u.values[0]));
      } else {
        for (float v : u.values) values.push_back(double(v));
      }
      uniforms[u.name] = {{"type", u.type}, {"array", u.arrayLength}, {"value", values}};
    }
    program["uniforms"] = uniforms;
    int blockSize = 0;
    json members = json::array();
    for (const Std140Member& m : std140Layout(p.uniforms, blockSize)) {
      members.push_back({{"name", m.name}, {"offset", m.offset}, {"array_stride", m.arrayStride}, {"size", m.size}});
    }
    program["uniform_block_450"] = {
        {"name", "TesseraDraw"}, {"set", 0}, {"binding", 0}, {"layout", "std140"}, {"size", blockSize}, {"members", members}};
    list.push_back(program);
  }
  j["programs"] = list;
  return j.dump(2) + "\n";
}

}  // namespace tessera::glsl
