// scene_file.cpp — JSON scene file -> Scene; see scene_file.h and FORMAT.md.
// The top level: reads the file (bounded), parses its JSON (json_fields.h)
// and builds the Scene key by key, through the section parsers of
// scene_parse.h: image, camera and depth (parse_camera.cpp), lights and
// materials (parse_lights_materials.cpp), transforms and shapes
// (parse_objects.cpp); here the objects' meshes are loaded, their materials
// looked up and their memory checked against the limit.
//
// Every value is read through a Field: the JSON value plus its path, so
// each check can name what it rejects. Keys are checked against each
// object's allowed set first, so a typo is reported as an unknown key rather
// than silently becoming a default.
// Inputs: a scene file path, or scene text and a name; a MeshSource; the memory limit.
// Does not: render, or write anything.
#include "scenes/scene_file.h"

#include "scenes/depth_precision.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <algorithm>
#include <new>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "scenes/input_file.h"
#include "scenes/json_fields.h"
#include "scenes/mesh_loader.h"
#include "scenes/scene_parse.h"
#include "scenes/shapes.h"
#include "shading/normals.h"

namespace tessera::scenes {
namespace {

using detail::Field;
using detail::json;
using detail::parseCamera;
using detail::parseDepth;
using detail::parseImage;
using detail::parseJson;
using detail::parseLight;
using detail::parseMaterial;
using detail::parseShadingPath;
using detail::parseShape;
using detail::parseSpecularModel;
using detail::parseTransform;
using detail::typeName;

// Reads the whole scene file, bounded: the path is stat'ed before it is
// opened, so a FIFO, a device (/dev/zero) or a directory is refused without
// a read that could block or never end, and a file over kMaxSceneFileBytes
// without reading it. O_NONBLOCK: should the path become a FIFO between the
// stat and the open, open() returns at once instead of waiting for a writer
// (the fstat after it then refuses it). The read stops one byte past the
// limit, in case the file grows meanwhile.
std::string readSceneText(const std::filesystem::path& file, const std::string& fileName) {
  auto fail = [&](const std::string& message) { throw InputError(fileName, "", message); };
  if (std::string problem = inputFileProblem(file, kMaxSceneFileBytes); !problem.empty()) {
    fail("cannot read scene file: " + problem);
  }
  const int fd = ::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) fail(std::string("cannot open scene file: ") + std::strerror(errno));
  std::string text;
  try {
    struct stat st {};
    if (::fstat(fd, &st) != 0) fail(std::string("cannot read scene file: ") + std::strerror(errno));
    if (std::string problem = inputFileProblem(st, kMaxSceneFileBytes); !problem.empty()) {
      fail("cannot read scene file: " + problem);
    }
    text.resize(std::size_t(st.st_size) + 1);
    std::size_t done = 0;
    for (;;) {
      if (done == text.size()) {
        if (done > kMaxSceneFileBytes) {
          fail("scene file grew past the limit of " + std::to_string(kMaxSceneFileBytes) + " bytes while being read");
        }
        text.resize(std::min(kMaxSceneFileBytes + 1, 2 * text.size()));
      }
      const ssize_t n = ::read(fd, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) fail(std::string("cannot read scene file: ") + std::strerror(errno));
      if (n == 0) break;
      done += std::size_t(n);
    }
    text.resize(done);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  return text;
}

}  // namespace

Scene loadSceneFile(const std::filesystem::path& file, std::uint64_t maxMemoryBytes) {
  return parseScene(readSceneText(file, file.string()), file, maxMemoryBytes);
}

Scene parseScene(std::string_view text, const std::filesystem::path& file, std::uint64_t maxMemoryBytes) {
  // assimp's child process may allocate up to the same limit (mesh_loader.h).
  MeshImportOptions options;
  options.memoryBytes = maxMemoryBytes;
  const MeshSource meshes = [&options](const std::filesystem::path& meshFile, const std::string& sceneFile,
                                       const std::string& field) {
    return loadMesh(meshFile, sceneFile, field, options);
  };
  return parseScene(text, file, meshes, maxMemoryBytes);
}

Scene parseScene(std::string_view text, const std::filesystem::path& file, const MeshSource& meshes,
                 std::uint64_t maxMemoryBytes) {
  const std::string fileName = file.string();
  const json root = parseJson(text, fileName);
  const Field top(fileName, root, "");
  top.expectObject({"description", "image", "camera", "cull", "depth", "shading", "specular_model",
                    "shininess_model", "global_ambient", "lights", "materials", "objects"});

  Scene scene;
  scene.file = file;
  if (auto d = top.find("description")) d->string();  // documentation only; must be a string
  if (auto i = top.find("image")) scene.image = parseImage(*i);
  scene.cameraSettings = parseCamera(top.require("camera"));
  scene.camera = cameraMatrices(scene.cameraSettings, scene.image.width, scene.image.height);
  if (auto c = top.find("cull")) {
    using raster::CullMode;
    scene.raster.cull = c->choice<CullMode>({{"back", CullMode::Back}, {"front", CullMode::Front}, {"none", CullMode::None}});
  }
  scene.raster.clipDepth = scene.cameraSettings.depth.range;
  scene.raster.depth.func = raster::nearerPasses(scene.cameraSettings.depth);
  if (auto d = top.find("depth")) scene.raster.depth = parseDepth(*d, scene.raster.depth.func);

  shading::ShadingPath scenePath = shading::ShadingPath::Phong;
  if (auto s = top.find("shading")) scenePath = parseShadingPath(*s);
  if (auto s = top.find("specular_model")) scene.lighting.specularModel = parseSpecularModel(*s);
  shading::SpecularModel shininessModel = scene.lighting.specularModel;
  if (auto s = top.find("shininess_model")) shininessModel = parseSpecularModel(*s);
  if (auto g = top.find("global_ambient")) scene.lighting.globalAmbient = g->colour();

  if (auto lights = top.find("lights")) {
    lights->expectArray();
    if (lights->value().size() > std::size_t(kMaxLights)) {
      lights->fail("at most " + std::to_string(kMaxLights) + " lights, got " + std::to_string(lights->value().size()));
    }
    for (std::size_t i = 0; i < lights->value().size(); ++i) scene.lighting.lights.push_back(parseLight(lights->at(i)));
  }

  std::map<std::string, shading::Material> materials;
  if (auto m = top.find("materials")) {
    if (!m->value().is_object()) m->fail(std::string("expected an object of named materials, got ") + typeName(m->value()));
    for (auto it = m->value().begin(); it != m->value().end(); ++it) {
      if (it.key().empty()) m->fail("a material name must not be empty");
      const Field entry = m->require(it.key());
      shading::Material material = parseMaterial(entry);
      if (shininessModel != scene.lighting.specularModel) {
        material.shininess = shading::convertShininess(material.shininess, shininessModel, scene.lighting.specularModel);
      }
      materials.emplace(it.key(), material);
    }
  }
  auto lookUpMaterial = [&](const Field& f) {
    const std::string name = f.string();
    auto it = materials.find(name);
    if (it == materials.end()) {
      std::string known;
      for (const auto& [n, m] : materials) known += (known.empty() ? "" : ", ") + n;
      f.fail("unknown material \"" + name + "\" (defined: " + (known.empty() ? "none" : known) + ")");
    }
    return it->second;
  };

  // What the objects loaded so far hold (mesh and prepared arrays), so that
  // the next shape is refused before it is built when it would not fit.
  std::uint64_t heldBytes = kProcessBaseBytes;
  auto checkObjectMemory = [&](const Field& where, std::uint64_t vertices, std::uint64_t triangles,
                               shading::ShadingPath path, const char* what) {
    const MeshCounts counts{vertices, triangles, path};
    const std::uint64_t bytes = meshBytes(counts) + preparedBytes(counts);
    if (bytes > maxMemoryBytes || heldBytes > maxMemoryBytes - bytes) {
      where.fail(std::string(what) + " of " + std::to_string(vertices) + " vertices and " +
                 std::to_string(triangles) + " triangles needs about " + formatBytes(bytes) +
                 " to load and prepare; with the objects before it (and the process) about " +
                 formatBytes(heldBytes + bytes) + ", more than the memory limit of " + formatBytes(maxMemoryBytes) +
                 " (--max-memory)");
    }
    heldBytes += bytes;
  };

  if (auto objects = top.find("objects")) {
    objects->expectArray();
    for (std::size_t i = 0; i < objects->value().size(); ++i) {
      // A shape or mesh too large for this machine's memory is named, not a bare std::bad_alloc.
      try {
        const Field f = objects->at(i);
        f.expectObject({"name", "mesh", "transform", "material", "back_material", "shading"});
        SceneObject object;
        // The path first: the flat paths' prepared arrays count in the memory check.
        object.surface.path = scenePath;
        if (auto s = f.find("shading")) object.surface.path = parseShadingPath(*s);
        const Field mesh = f.require("mesh");
        if (mesh.value().is_string()) {
          const std::string path = mesh.string();
          if (path.empty()) mesh.fail("mesh path is empty");
          const std::filesystem::path meshPath =
              std::filesystem::path(path).is_absolute() ? std::filesystem::path(path) : file.parent_path() / path;
          object.mesh = meshes(meshPath, fileName, mesh.path());
          object.meshFile = meshPath;
          checkObjectMemory(mesh, object.mesh.positions.size(), object.mesh.indices.size() / 3,
                            object.surface.path, "the mesh");
          // The normals every later use takes (shading::vertexNormals: the
          // draws, the double path, the GLSL export), computed once at load.
          object.mesh.normals = shading::vertexNormals(object.mesh);
          object.name = path;
        } else if (mesh.value().is_object()) {
          object.mesh = parseShape(mesh, object.name, object.shape, [&](const Field& shape, const ShapeCounts& c) {
            checkObjectMemory(shape, c.vertices, c.triangles, object.surface.path, "the shape");
          });
        } else {
          mesh.fail(std::string("expected a mesh file path or a shape object, got ") + typeName(mesh.value()));
        }
        if (auto n = f.find("name")) object.name = n->string();
        if (auto t = f.find("transform")) object.worldFromModel = parseTransform(*t);
        if (auto m = f.find("material")) object.surface.front = lookUpMaterial(*m);
        if (auto b = f.find("back_material")) object.surface.back = lookUpMaterial(*b);
        scene.objects.push_back(std::move(object));
      } catch (const std::bad_alloc&) {
        throw InputError(fileName, objects->at(i).path(), "out of memory building this object");
      }
    }
  }
  scene.warnings = depthPrecisionWarnings(scene);
  return scene;
}

}  // namespace tessera::scenes
