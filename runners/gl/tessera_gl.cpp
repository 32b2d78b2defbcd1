// tessera_gl.cpp — tessera-gl: draws a `tessera glsl` export with desktop
// OpenGL (core profile) on a headless EGL context and writes the images
// `tessera render` writes, so that the two can be compared pixel by pixel.
//
// An example for GPU-backend authors: it depends on the export format only
// (uniforms.json, object<i>.330.vert/.frag, object<i>.bin; glsl/README.md),
// never on Tessera's headers or libraries. Copy it and change the API calls.
//
//   tessera-gl SCENE.json|EXPORT_DIR -o OUT.png|OUT.exr [--depth F.exr]
//              [--primitive-ids F.exr] [--size WxH] [--device N]
//              [--list-devices] [--no-clip-control]
//
// The steps, in the order of this file:
//   1. GL entry points, loaded with eglGetProcAddress (no loader library).
//   2. The export: `tessera glsl` run as a child process (or a directory).
//   3. A headless EGL context (EGL_EXT_platform_device, EGL_MESA_platform_surfaceless).
//   4. The draw: framebuffer object, raster state, one program per object.
//   5. Read back, clamp, write the images (all staged, then renamed).
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>  // types and enums only: no GL_GLEXT_PROTOTYPES
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

// Every failure: a message naming the file or field; main prints it and exits 1.
struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// No OpenGL 3.3 core context could be made: exit status 3, so that a test
// can tell "no device here" (skip) from a failure.
struct NoContext : Error {
  using Error::Error;
};

// ---------------------------------------------------------------------------
// 1. GL entry points. EGL 1.5 (section 3.10; before it EGL_KHR_get_all_proc_addresses)
// lets eglGetProcAddress return core functions too. Internal linkage: these
// pointers clash with no library's symbols.
#define TESSERA_GL_FUNCTIONS(X)                                                                                     \
  X(PFNGLGETSTRINGPROC, glGetString) X(PFNGLGETSTRINGIPROC, glGetStringi) X(PFNGLGETINTEGERVPROC, glGetIntegerv)    \
  X(PFNGLGETERRORPROC, glGetError) X(PFNGLCREATESHADERPROC, glCreateShader)                                         \
  X(PFNGLSHADERSOURCEPROC, glShaderSource) X(PFNGLCOMPILESHADERPROC, glCompileShader)                               \
  X(PFNGLGETSHADERIVPROC, glGetShaderiv) X(PFNGLGETSHADERINFOLOGPROC, glGetShaderInfoLog)                           \
  X(PFNGLDELETESHADERPROC, glDeleteShader) X(PFNGLCREATEPROGRAMPROC, glCreateProgram)                               \
  X(PFNGLATTACHSHADERPROC, glAttachShader) X(PFNGLBINDATTRIBLOCATIONPROC, glBindAttribLocation)                     \
  X(PFNGLLINKPROGRAMPROC, glLinkProgram) X(PFNGLGETPROGRAMIVPROC, glGetProgramiv)                                   \
  X(PFNGLGETPROGRAMINFOLOGPROC, glGetProgramInfoLog) X(PFNGLUSEPROGRAMPROC, glUseProgram)                           \
  X(PFNGLGETUNIFORMLOCATIONPROC, glGetUniformLocation) X(PFNGLUNIFORM1FVPROC, glUniform1fv)                         \
  X(PFNGLUNIFORM2FVPROC, glUniform2fv) X(PFNGLUNIFORM3FVPROC, glUniform3fv) X(PFNGLUNIFORM4FVPROC, glUniform4fv)    \
  X(PFNGLUNIFORM1IVPROC, glUniform1iv) X(PFNGLUNIFORM1UIVPROC, glUniform1uiv)                                       \
  X(PFNGLUNIFORMMATRIX3FVPROC, glUniformMatrix3fv) X(PFNGLUNIFORMMATRIX4FVPROC, glUniformMatrix4fv)                 \
  X(PFNGLGENVERTEXARRAYSPROC, glGenVertexArrays) X(PFNGLBINDVERTEXARRAYPROC, glBindVertexArray)                     \
  X(PFNGLGENBUFFERSPROC, glGenBuffers) X(PFNGLBINDBUFFERPROC, glBindBuffer) X(PFNGLBUFFERDATAPROC, glBufferData)    \
  X(PFNGLENABLEVERTEXATTRIBARRAYPROC, glEnableVertexAttribArray)                                                    \
  X(PFNGLVERTEXATTRIBPOINTERPROC, glVertexAttribPointer) X(PFNGLGENFRAMEBUFFERSPROC, glGenFramebuffers)             \
  X(PFNGLBINDFRAMEBUFFERPROC, glBindFramebuffer) X(PFNGLGENRENDERBUFFERSPROC, glGenRenderbuffers)                   \
  X(PFNGLBINDRENDERBUFFERPROC, glBindRenderbuffer) X(PFNGLRENDERBUFFERSTORAGEPROC, glRenderbufferStorage)           \
  X(PFNGLFRAMEBUFFERRENDERBUFFERPROC, glFramebufferRenderbuffer)                                                    \
  X(PFNGLCHECKFRAMEBUFFERSTATUSPROC, glCheckFramebufferStatus) X(PFNGLDRAWBUFFERSPROC, glDrawBuffers)               \
  X(PFNGLCLEARBUFFERFVPROC, glClearBufferfv) X(PFNGLCLEARBUFFERUIVPROC, glClearBufferuiv)                           \
  X(PFNGLVIEWPORTPROC, glViewport) X(PFNGLENABLEPROC, glEnable) X(PFNGLDISABLEPROC, glDisable)                      \
  X(PFNGLFRONTFACEPROC, glFrontFace) X(PFNGLCULLFACEPROC, glCullFace) X(PFNGLDEPTHFUNCPROC, glDepthFunc)            \
  X(PFNGLDEPTHMASKPROC, glDepthMask) X(PFNGLDRAWELEMENTSPROC, glDrawElements) X(PFNGLDRAWARRAYSPROC, glDrawArrays)  \
  X(PFNGLREADBUFFERPROC, glReadBuffer) X(PFNGLREADPIXELSPROC, glReadPixels) X(PFNGLPIXELSTOREIPROC, glPixelStorei)  \
  X(PFNGLFINISHPROC, glFinish)
#define TESSERA_DECLARE(type, name) type name = nullptr;
TESSERA_GL_FUNCTIONS(TESSERA_DECLARE)
PFNGLCLIPCONTROLPROC glClipControl = nullptr;  // GL 4.5 or ARB_clip_control only

void loadGl() {
#define TESSERA_LOAD(type, name)                                                        \
  name = reinterpret_cast<type>(eglGetProcAddress(#name));                              \
  if (name == nullptr) throw Error("eglGetProcAddress(\"" #name "\") found no function");
  TESSERA_GL_FUNCTIONS(TESSERA_LOAD)
}

std::string glString(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s != nullptr ? reinterpret_cast<const char*>(s) : "";
}

bool hasWord(const char* list, const std::string& word) {  // a space-separated extension list
  std::string padded = " ", needle = " ";  // (appended: GCC 12 warns falsely on " " + string)
  padded += list != nullptr ? list : "";
  padded += ' ';
  needle += word;
  needle += ' ';
  return padded.find(needle) != std::string::npos;
}

// ---------------------------------------------------------------------------
// 2. The export. JSON access that names the field on failure.
// The member `key` of object `j` (`where` names j: "uniforms.json: raster").
const json& at(const json& j, const std::string& key, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw Error(where + ": missing \"" + key + "\"");
  return j[key];
}

template <class T>
T get(const json& j, const std::string& key, const std::string& where) {
  try {
    return at(j, key, where).get<T>();
  } catch (const json::exception& e) {
    throw Error(where + "." + key + ": " + e.what());
  }
}

std::string readFile(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string() + ": cannot open");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw Error(file.string() + ": read error");
  return bytes;
}

// A temporary directory, removed with everything in it when done.
struct TempDir {
  fs::path path;
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "tessera-gl-XXXXXX").string();
    if (mkdtemp(pattern.data()) == nullptr) throw Error(pattern + ": mkdtemp: " + std::strerror(errno));
    path = pattern;
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};

// The tessera executable: $TESSERA, else `tessera` beside this program.
fs::path tesseraExecutable() {
  if (const char* env = std::getenv("TESSERA"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("/proc/self/exe: " + ec.message() + " (set TESSERA to the tessera executable)");
  return self.parent_path() / "tessera";
}

// `tessera glsl SCENE -o DIR [--size WxH]`: an argument vector, no shell.
// Its output (a summary line) goes to `log`, shown only when it fails.
void runTesseraGlsl(const fs::path& scene, const fs::path& dir, const std::string& size, const fs::path& log) {
  const fs::path tessera = tesseraExecutable();
  if (access(tessera.c_str(), X_OK) != 0) throw Error(tessera.string() + ": not an executable (set TESSERA)");
  std::vector<std::string> args = {tessera.string(), "glsl", scene.string(), "-o", dir.string()};
  if (!size.empty()) args.insert(args.end(), {"--size", size});
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw Error(tessera.string() + ": posix_spawn: " + std::strerror(rc));
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw Error(tessera.string() + ": waitpid: " + std::strerror(errno));
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    throw Error("`tessera glsl " + scene.string() + "` failed (" +
                (WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                   : "signal " + std::to_string(WTERMSIG(status))) + "):\n" + readFile(log));
  }
}

// ---------------------------------------------------------------------------
// 3. A headless EGL context: a display on the Mesa surfaceless platform
// (EGL_MESA_platform_surfaceless) or on a device (EGL_EXT_device_enumeration,
// EGL_EXT_platform_device), desktop OpenGL, 3.3 core asked for
// (EGL_KHR_create_context), current with no surface (EGL_KHR_surfaceless_context).
struct Egl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  ~Egl() {
    if (display == EGL_NO_DISPLAY) return;
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
    eglTerminate(display);
  }
};

std::string eglError(const std::string& call) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04X", unsigned(eglGetError()));
  return call + " failed (EGL error " + code + ")";
}

std::vector<EGLDeviceEXT> eglDevices() {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);  // EGL_EXT_client_extensions
  if (!hasWord(client, "EGL_EXT_device_enumeration") && !hasWord(client, "EGL_EXT_device_base")) return {};
  auto queryDevices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  EGLint count = 0;
  if (queryDevices == nullptr || !queryDevices(0, nullptr, &count)) return {};
  std::vector<EGLDeviceEXT> devices(std::size_t(count > 0 ? count : 0));
  if (count > 0 && !queryDevices(count, devices.data(), &count)) return {};
  devices.resize(std::size_t(count));
  return devices;
}

// device < 0: the surfaceless platform if the client has it, else device 0.
void openEgl(Egl& egl, int device, std::string& chosen) {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto getPlatformDisplay =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (getPlatformDisplay == nullptr) throw Error("EGL has no eglGetPlatformDisplayEXT (EGL_EXT_platform_base)");
  if (device < 0 && hasWord(client, "EGL_MESA_platform_surfaceless")) {
    egl.display = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    chosen = "surfaceless platform";
  } else {
    const std::vector<EGLDeviceEXT> devices = eglDevices();
    const std::size_t index = std::size_t(device < 0 ? 0 : device);
    if (devices.empty()) throw NoContext("EGL has neither the surfaceless platform nor a device");
    if (index >= devices.size()) {
      throw Error("--device " + std::to_string(index) + ": EGL lists " + std::to_string(devices.size()) +
                  " device(s) (see --list-devices)");
    }
    egl.display = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[index], nullptr);
    chosen = "device " + std::to_string(index);
  }
  EGLint major = 0, minor = 0;
  if (egl.display == EGL_NO_DISPLAY) throw NoContext(eglError("eglGetPlatformDisplayEXT (" + chosen + ")"));
  if (!eglInitialize(egl.display, &major, &minor)) {
    egl.display = EGL_NO_DISPLAY;
    throw NoContext(eglError("eglInitialize (" + chosen + ")"));
  }
  if (!eglBindAPI(EGL_OPENGL_API)) throw NoContext(eglError("eglBindAPI(EGL_OPENGL_API)"));
  // No surface is ever drawn: any config that renders desktop GL (or none,
  // with EGL_KHR_no_config_context) will do.
  EGLConfig config = EGL_NO_CONFIG_KHR;
  if (!hasWord(eglQueryString(egl.display, EGL_EXTENSIONS), "EGL_KHR_no_config_context")) {
    const EGLint wanted[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, 0, EGL_NONE};
    EGLint found = 0;
    if (!eglChooseConfig(egl.display, wanted, &config, 1, &found) || found < 1) {
      throw NoContext(eglError("eglChooseConfig(EGL_OPENGL_BIT) (" + chosen + ")"));
    }
  }
  const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  egl.context = eglCreateContext(egl.display, config, EGL_NO_CONTEXT, attributes);
  if (egl.context == EGL_NO_CONTEXT) throw NoContext(eglError("eglCreateContext(OpenGL 3.3 core) (" + chosen + ")"));
  if (!eglMakeCurrent(egl.display, EGL_NO_SURFACE, EGL_NO_SURFACE, egl.context)) {
    throw NoContext(eglError("eglMakeCurrent(no surface) (" + chosen + ")"));
  }
  loadGl();
}

// --list-devices: index, DRM node (EGL_EXT_device_drm), the device's
// extensions, and the GL renderer a context on it reports.
int listDevices() {
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  std::printf("default: %s\n", hasWord(client, "EGL_MESA_platform_surfaceless")
                                   ? "the surfaceless platform (EGL_MESA_platform_surfaceless)"
                                   : "device 0");
  auto queryString = reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
  const std::vector<EGLDeviceEXT> devices = eglDevices();
  if (devices.empty()) std::printf("no EGL devices (EGL_EXT_device_enumeration missing or none found)\n");
  for (std::size_t i = 0; i < devices.size(); ++i) {
    const char* extensions = queryString ? queryString(devices[i], EGL_EXTENSIONS) : nullptr;
    const char* drm = hasWord(extensions, "EGL_EXT_device_drm") ? queryString(devices[i], EGL_DRM_DEVICE_FILE_EXT) : nullptr;
    std::string renderer;
    try {
      Egl egl;
      std::string chosen;
      openEgl(egl, int(i), chosen);
      renderer = glString(GL_RENDERER) + ", OpenGL " + glString(GL_VERSION);
    } catch (const Error& e) {
      renderer = std::string("(no context: ") + e.what() + ")";
    }
    std::printf("%zu: %s\n   renderer: %s\n   extensions: %s\n", i, drm ? drm : "(no DRM device file)",
                renderer.c_str(), extensions ? extensions : "");
  }
  return 0;
}

// ---------------------------------------------------------------------------
// 4. The draw.
GLenum depthFunc(const std::string& name) {
  const std::pair<const char*, GLenum> funcs[] = {{"never", GL_NEVER},     {"less", GL_LESS},     {"lequal", GL_LEQUAL},
                                                  {"equal", GL_EQUAL},     {"greater", GL_GREATER}, {"gequal", GL_GEQUAL},
                                                  {"notequal", GL_NOTEQUAL}, {"always", GL_ALWAYS}};
  for (const auto& [n, f] : funcs)
    if (name == n) return f;
  throw Error("uniforms.json: raster.depth.func: unknown \"" + name + "\"");
}

GLuint compileShader(GLenum stage, const fs::path& file) {
  const std::string source = readFile(file);
  const GLuint shader = glCreateShader(stage);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[4096] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    throw Error(file.string() + ": GLSL compile error:\n" + log);
  }
  return shader;
}

// Sets one uniforms.json entry: {type, array (0: not an array), value: [...]}.
// `zeroToOneByMatrix`: z' = 2z - w on clipFromModel (see draw()).
void setUniform(GLuint program, const std::string& name, const json& u, const std::string& where,
                bool zeroToOneByMatrix) {
  const std::string type = get<std::string>(u, "type", where);
  const int array = get<int>(u, "array", where);
  const GLsizei count = array > 0 ? array : 1;
  const GLint location = glGetUniformLocation(program, name.c_str());
  if (location < 0) return;  // declared but not used by the shaders: optimized out
  const int components = type == "float" || type == "int" || type == "uint" ? 1
                         : type == "vec2" ? 2 : type == "vec3" ? 3 : type == "vec4" ? 4
                         : type == "mat3" ? 9 : type == "mat4" ? 16 : 0;
  if (components == 0) throw Error(where + ".type: unsupported \"" + type + "\"");
  const json& value = at(u, "value", where);
  if (!value.is_array() || value.size() != std::size_t(components * count)) {
    throw Error(where + ".value: expected " + std::to_string(components * count) + " numbers");
  }
  try {
    if (type == "uint") {
      glUniform1uiv(location, count, value.get<std::vector<GLuint>>().data());
    } else if (type == "int") {
      glUniform1iv(location, count, value.get<std::vector<GLint>>().data());
    } else {
      std::vector<float> v = value.get<std::vector<float>>();  // the floats Tessera uses, printed exactly
      if (name == "clipFromModel" && zeroToOneByMatrix) {
        // Column-major: row 2 of each column c becomes 2 z - w. Its rounding
        // (one float product and difference) is why depth then differs slightly.
        for (std::size_t c = 0; c < 4; ++c) v[4 * c + 2] = 2.0f * v[4 * c + 2] - v[4 * c + 3];
      }
      if (type == "float") glUniform1fv(location, count, v.data());
      if (type == "vec2") glUniform2fv(location, count, v.data());
      if (type == "vec3") glUniform3fv(location, count, v.data());
      if (type == "vec4") glUniform4fv(location, count, v.data());
      if (type == "mat3") glUniformMatrix3fv(location, count, GL_FALSE, v.data());
      if (type == "mat4") glUniformMatrix4fv(location, count, GL_FALSE, v.data());
    }
  } catch (const json::exception& e) {
    throw Error(where + ".value: " + e.what());
  }
  if (glGetError() != GL_NO_ERROR) throw Error(where + ": glUniform failed: is \"" + type + "\" the shader's type?");
}

// One program of uniforms.json: compile, link, upload object<i>.bin, set the
// uniforms, draw. GL objects are left for eglTerminate to free.
void drawProgram(const fs::path& dir, const json& p, const std::string& where, bool zeroToOneByMatrix) {
  const json& files = at(at(p, "files", where), "330", where + ".files");
  const GLuint vertex = compileShader(GL_VERTEX_SHADER, dir / get<std::string>(files, "vertex", where + ".files.330"));
  const GLuint fragment = compileShader(GL_FRAGMENT_SHADER, dir / get<std::string>(files, "fragment", where + ".files.330"));
  const GLuint program = glCreateProgram();
  glAttachShader(program, vertex);
  glAttachShader(program, fragment);
  const std::string gw = where + ".geometry";
  const json& g = at(p, "geometry", where);
  const json& attributes = at(g, "attributes", gw);
  for (const auto& [name, a] : attributes.items()) {
    glBindAttribLocation(program, get<GLuint>(a, "location", gw + ".attributes." + name), name.c_str());
  }
  glLinkProgram(program);
  glDeleteShader(vertex);
  glDeleteShader(fragment);
  GLint linked = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &linked);
  if (linked != GL_TRUE) {
    char log[4096] = {};
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    throw Error(where + " (" + get<std::string>(files, "vertex", where) + ", " +
                get<std::string>(files, "fragment", where) + "): GLSL link error:\n" + log);
  }
  glUseProgram(program);
  const json& uniforms = at(p, "uniforms", where);
  if (zeroToOneByMatrix && (get<std::string>(at(uniforms, "clipFromModel", where + ".uniforms"), "type",
                                             where + ".uniforms.clipFromModel") != "mat4" ||
                            get<int>(uniforms["clipFromModel"], "array", where + ".uniforms.clipFromModel") != 0)) {
    throw Error(where + ".uniforms.clipFromModel: a mat4 is needed to draw zero_to_one without glClipControl");
  }
  for (const auto& [name, u] : uniforms.items()) {
    setUniform(program, name, u, where + ".uniforms." + name, zeroToOneByMatrix);
  }

  // The buffers: byte ranges of object<i>.bin (glTF-like buffer views).
  const fs::path bin = dir / get<std::string>(g, "uri", gw);
  const std::string bytes = readFile(bin);
  auto view = [&](const json& v, const std::string& vw) {
    const std::size_t offset = get<std::size_t>(v, "byte_offset", vw), length = get<std::size_t>(v, "byte_length", vw);
    if (offset > bytes.size() || length > bytes.size() - offset) {
      throw Error(vw + ": bytes " + std::to_string(offset) + "+" + std::to_string(length) + " lie outside " +
                  bin.string() + " (" + std::to_string(bytes.size()) + " bytes)");
    }
    return std::pair{bytes.data() + offset, length};
  };
  GLuint vao = 0, vbo = 0, ebo = 0;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  const json& vertexView = at(g, "vertex_buffer_view", gw);
  const auto [vertices, vertexBytes] = view(vertexView, gw + ".vertex_buffer_view");
  const GLsizei stride = get<GLsizei>(vertexView, "byte_stride", gw + ".vertex_buffer_view");
  glGenBuffers(1, &vbo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertexBytes), vertices, GL_STATIC_DRAW);
  for (const auto& [name, a] : attributes.items()) {
    const std::string aw = gw + ".attributes." + name;
    const std::string type = get<std::string>(a, "type", aw);
    if (get<std::string>(a, "component_type", aw) != "float32" || type.size() != 4 || type.compare(0, 3, "vec") != 0 ||
        type[3] < '1' || type[3] > '4') {
      throw Error(aw + ": only float32 vec1..vec4 attributes are supported");
    }
    const GLuint location = get<GLuint>(a, "location", aw);
    glEnableVertexAttribArray(location);
    glVertexAttribPointer(location, type[3] - '0', GL_FLOAT, GL_FALSE, stride,
                          reinterpret_cast<const void*>(get<std::uintptr_t>(a, "byte_offset", aw)));
  }
  const json& drawCall = at(g, "draw", gw);
  const std::string call = get<std::string>(drawCall, "call", gw + ".draw");
  const GLsizei count = get<GLsizei>(drawCall, "count", gw + ".draw");
  if (call == "elements") {
    const auto [indices, indexBytes] = view(at(g, "index_buffer_view", gw), gw + ".index_buffer_view");
    if (get<std::string>(at(g, "indices", gw), "component_type", gw + ".indices") != "uint32" ||
        std::size_t(count) * 4 > indexBytes) {
      throw Error(gw + ".indices: expected " + std::to_string(count) + " uint32 indices");
    }
    glGenBuffers(1, &ebo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);  // part of the VAO's state
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(indexBytes), indices, GL_STATIC_DRAW);
    glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT, nullptr);
  } else if (call == "arrays") {
    if (std::size_t(count) * std::size_t(stride) > vertexBytes) throw Error(gw + ".draw.count: more vertices than the view holds");
    glDrawArrays(GL_TRIANGLES, 0, count);
  } else {
    throw Error(gw + ".draw.call: unknown \"" + call + "\" (elements or arrays)");
  }
  glBindVertexArray(0);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR) throw Error(where + ": OpenGL error " + std::to_string(e));
}

struct Frame {
  int width = 0, height = 0;
  std::vector<float> rgba, depth;  // rows top to bottom, as Tessera's files
  std::vector<std::uint32_t> ids;
};

// Reads attachment `buffer` (or depth) bottom-up, returns rows top-down.
template <class T>
std::vector<T> readRows(int w, int h, int channels, GLenum buffer, GLenum format, GLenum type) {
  if (buffer != GL_NONE) glReadBuffer(buffer);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  std::vector<T> bottomUp(std::size_t(w) * std::size_t(h) * std::size_t(channels)), out(bottomUp.size());
  glReadPixels(0, 0, w, h, format, type, bottomUp.data());
  const std::size_t row = std::size_t(w) * std::size_t(channels);
  for (std::size_t y = 0; y < std::size_t(h); ++y) {
    std::memcpy(&out[y * row], &bottomUp[(std::size_t(h) - 1 - y) * row], row * sizeof(T));
  }
  return out;
}

Frame draw(const fs::path& dir, const json& u, bool allowClipControl) {
  Frame f;
  f.width = get<int>(at(u, "image", "uniforms.json"), "width", "uniforms.json: image");
  f.height = get<int>(at(u, "image", "uniforms.json"), "height", "uniforms.json: image");
  if (f.width <= 0 || f.height <= 0) throw Error("uniforms.json: image: width and height must be positive");
  const json& raster = at(u, "raster", "uniforms.json");
  const json& depth = at(raster, "depth", "uniforms.json: raster");
  const json& clear = at(u, "clear", "uniforms.json");

  // The clip-space depth range. zero_to_one needs glClipControl (GL 4.5,
  // ARB_clip_control; the GL 4.6 core spec, sections 13.7 and 13.8.1). A
  // strict 3.3 host gets the same window depth z/w from [-w, w] by
  // premultiplying clipFromModel with z' = 2z - w, but not the same floats:
  // the product and z'/w round differently (an ulp or so of depth), and
  // z/w near 0 (reversed_z: far away) passes through -1 + 2z/w, which keeps
  // none of the small values' precision: what reversed depth in [0, w] buys is lost.
  GLint major = 0, minor = 0, extensions = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  glGetIntegerv(GL_NUM_EXTENSIONS, &extensions);
  bool clipControl = major > 4 || (major == 4 && minor >= 5);
  for (GLint i = 0; i < extensions && !clipControl; ++i) {
    clipControl = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, GLuint(i))) == std::string("GL_ARB_clip_control");
  }
  if (clipControl) glClipControl = reinterpret_cast<PFNGLCLIPCONTROLPROC>(eglGetProcAddress("glClipControl"));
  const std::string clipDepth = get<std::string>(raster, "clip_depth", "uniforms.json: raster");
  if (clipDepth != "zero_to_one" && clipDepth != "negative_one_to_one") {
    throw Error("uniforms.json: raster.clip_depth: unknown \"" + clipDepth + "\"");
  }
  const bool zeroToOne = clipDepth == "zero_to_one";
  const bool byMatrix = zeroToOne && !(allowClipControl && glClipControl != nullptr);
  if (zeroToOne && !byMatrix) glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);  // origin stays lower left: NDC y up
  if (byMatrix) {
    std::fprintf(stderr, "tessera-gl: without glClipControl: clip_depth zero_to_one drawn with clipFromModel premultiplied by "
                         "z' = 2z - w; depth differs from Tessera's by rounding%s\n",
                 get<bool>(raster, "reversed_z", "uniforms.json: raster")
                     ? ", and reversed_z keeps none of its precision near depth 0 (depth ties far away)" : "");
  }

  // The framebuffer object: RGBA32F colour, 32-bit float depth, R32UI IDs.
  GLuint fbo = 0, rb[3] = {};
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glGenRenderbuffers(3, rb);
  const GLenum formats[3] = {GL_RGBA32F, GL_DEPTH_COMPONENT32F, GL_R32UI};
  const GLenum attachments[3] = {GL_COLOR_ATTACHMENT0, GL_DEPTH_ATTACHMENT, GL_COLOR_ATTACHMENT1};
  for (int i = 0; i < 3; ++i) {
    glBindRenderbuffer(GL_RENDERBUFFER, rb[i]);
    glRenderbufferStorage(GL_RENDERBUFFER, formats[i], f.width, f.height);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachments[i], GL_RENDERBUFFER, rb[i]);
  }
  const GLenum drawBuffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};  // fragment outputs 0 and 1
  glDrawBuffers(2, drawBuffers);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) throw Error("framebuffer object is not complete");
  glViewport(0, 0, f.width, f.height);
  glDisable(GL_DITHER);

  // Clear (the depth mask must be on for the depth clear), then the raster state.
  const std::vector<float> color = get<std::vector<float>>(clear, "color", "uniforms.json: clear");
  const float clearDepth = get<float>(clear, "depth", "uniforms.json: clear");
  const GLuint noId[4] = {get<GLuint>(clear, "primitive_id", "uniforms.json: clear"), 0, 0, 0};
  if (color.size() != 4) throw Error("uniforms.json: clear.color: expected 4 numbers");
  glDepthMask(GL_TRUE);
  glClearBufferfv(GL_COLOR, 0, color.data());
  glClearBufferuiv(GL_COLOR, 1, noId);
  glClearBufferfv(GL_DEPTH, 0, &clearDepth);
  if (get<std::string>(raster, "front_face", "uniforms.json: raster") != "ccw") {
    throw Error("uniforms.json: raster.front_face: only \"ccw\" is known");
  }
  glFrontFace(GL_CCW);
  const std::string cull = get<std::string>(raster, "cull", "uniforms.json: raster");
  if (cull == "none") {
    glDisable(GL_CULL_FACE);
  } else if (cull == "back" || cull == "front") {
    glEnable(GL_CULL_FACE);
    glCullFace(cull == "back" ? GL_BACK : GL_FRONT);
  } else {
    throw Error("uniforms.json: raster.cull: unknown \"" + cull + "\"");
  }
  if (get<bool>(depth, "test", "uniforms.json: raster.depth")) {
    glEnable(GL_DEPTH_TEST);  // (with the test off, GL writes no depth either, as Tessera)
    glDepthFunc(depthFunc(get<std::string>(depth, "func", "uniforms.json: raster.depth")));
  } else {
    glDisable(GL_DEPTH_TEST);
  }
  glDepthMask(get<bool>(depth, "write", "uniforms.json: raster.depth") ? GL_TRUE : GL_FALSE);

  // The objects in program order; primitive IDs continue across them
  // through each program's firstPrimitiveId uniform.
  const json& programs = at(u, "programs", "uniforms.json");
  for (std::size_t i = 0; i < programs.size(); ++i) {
    drawProgram(dir, programs[i], "uniforms.json: programs[" + std::to_string(i) + "]", byMatrix);
  }
  glFinish();

  // 5. Read back. The colour clamp is Tessera's framebuffer write (a UNORM
  // target's): [0, 1], NaN to 0.
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  f.rgba = readRows<float>(f.width, f.height, 4, GL_COLOR_ATTACHMENT0, GL_RGBA, GL_FLOAT);
  for (float& c : f.rgba) c = c > 0.0f ? (c < 1.0f ? c : 1.0f) : 0.0f;
  f.ids = readRows<std::uint32_t>(f.width, f.height, 1, GL_COLOR_ATTACHMENT1, GL_RED_INTEGER, GL_UNSIGNED_INT);
  f.depth = readRows<float>(f.width, f.height, 1, GL_NONE, GL_DEPTH_COMPONENT, GL_FLOAT);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR) throw Error("OpenGL error " + std::to_string(e) + " while drawing");
  return f;
}

// ---------------------------------------------------------------------------
// 5. Files. Each is written to a temporary name in its directory; only when
// all are written are they renamed into place.
struct StagedFiles {
  std::vector<std::pair<fs::path, fs::path>> files;  // temporary, destination
  ~StagedFiles() {
    for (const auto& [temp, destination] : files) std::remove(temp.c_str());
  }
  void write(const fs::path& destination, OIIO::ImageSpec spec, OIIO::TypeDesc type, const void* pixels) {
    const fs::path temp =
        destination.parent_path() / ("." + destination.filename().string() + ".tmp" + std::to_string(getpid()));
    files.emplace_back(temp, destination);
    // The format is the destination's extension; the bytes go to `temp`.
    std::unique_ptr<OIIO::ImageOutput> out = OIIO::ImageOutput::create(destination.string());
    if (!out) throw Error(destination.string() + ": no OpenImageIO writer: " + OIIO::geterror());
    if (!out->open(temp.string(), spec) || !out->write_image(type, pixels) || !out->close()) {
      throw Error(destination.string() + ": write failed: " + out->geterror());
    }
  }
  void commit() {
    for (const auto& [temp, destination] : files) {
      std::error_code ec;
      fs::rename(temp, destination, ec);
      if (ec) throw Error(destination.string() + ": rename: " + ec.message());
    }
    files.clear();
  }
};

void writeOutputs(const Frame& f, const fs::path& out, const fs::path& depthFile, const fs::path& idsFile) {
  StagedFiles staged;
  if (out.extension() == ".png") {
    // 8-bit linear, byte = round(c * 255) of the clamped value, ties up (Tessera's quantizer).
    std::vector<std::uint8_t> bytes(f.rgba.size());
    for (std::size_t i = 0; i < bytes.size(); ++i) bytes[i] = std::uint8_t(int(double(f.rgba[i]) * 255.0 + 0.5));
    OIIO::ImageSpec spec(f.width, f.height, 4, OIIO::TypeDesc::UINT8);
    spec.attribute("oiio:ColorSpace", "Linear");
    spec.attribute("oiio:UnassociatedAlpha", 1);  // write the values as they are, never un-premultiplied
    staged.write(out, spec, OIIO::TypeDesc::UINT8, bytes.data());
  } else {
    OIIO::ImageSpec spec(f.width, f.height, 4, OIIO::TypeDesc::FLOAT);  // channels R, G, B, A
    spec.attribute("oiio:ColorSpace", "Linear");
    spec.attribute("compression", "zip");
    staged.write(out, spec, OIIO::TypeDesc::FLOAT, f.rgba.data());
  }
  if (!depthFile.empty()) {
    OIIO::ImageSpec spec(f.width, f.height, 1, OIIO::TypeDesc::FLOAT);
    spec.channelnames = {"Z"};
    spec.attribute("compression", "zip");
    staged.write(depthFile, spec, OIIO::TypeDesc::FLOAT, f.depth.data());
  }
  if (!idsFile.empty()) {
    OIIO::ImageSpec spec(f.width, f.height, 1, OIIO::TypeDesc::UINT32);
    spec.channelnames = {"id"};
    spec.attribute("compression", "zip");
    staged.write(idsFile, spec, OIIO::TypeDesc::UINT32, f.ids.data());
  }
  staged.commit();
}

const char* kUsage =
    "usage: tessera-gl SCENE.json|EXPORT_DIR -o OUT.png|OUT.exr [options]\n"
    "Draws a `tessera glsl` export (run on SCENE.json, or read from EXPORT_DIR) with\n"
    "OpenGL 3.3 core on headless EGL and writes the images `tessera render` writes.\n"
    "  -o, --output FILE        colour: .png (8-bit linear) or .exr (float RGBA)\n"
    "  --depth FILE.exr         window depth, one float channel \"Z\"\n"
    "  --primitive-ids FILE.exr primitive IDs, one uint channel \"id\" (0xFFFFFFFF: none)\n"
    "  --size WxH               passed to `tessera glsl` (scene files only)\n"
    "  --device N               EGL device N (default: the surfaceless platform, else device 0)\n"
    "  --list-devices           list the EGL devices and exit\n"
    "  --no-clip-control        draw clip_depth zero_to_one as a strict 3.3 host does\n"
    "The tessera executable: $TESSERA, else the one beside tessera-gl.\n"
    "Exit status: 0 success, 1 error, 2 usage error, 3 no OpenGL 3.3 core context.\n";

}  // namespace

int main(int argc, char** argv) {
  std::string input, out, depthFile, idsFile, size;
  int device = -1;
  bool list = false, allowClipControl = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "tessera-gl: %s needs a value\n%s", a.c_str(), kUsage);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "-h" || a == "--help") return std::fputs(kUsage, stdout), 0;
    if (a == "-o" || a == "--output") out = value();
    else if (a == "--depth") depthFile = value();
    else if (a == "--primitive-ids") idsFile = value();
    else if (a == "--size") size = value();
    else if (a == "--device") {
      const std::string n = value();
      char* end = nullptr;
      device = int(std::strtol(n.c_str(), &end, 10));
      if (n.empty() || *end != '\0' || device < 0) return std::fprintf(stderr, "tessera-gl: --device: not an index: %s\n", n.c_str()), 2;
    } else if (a == "--list-devices") list = true;
    else if (a == "--no-clip-control") allowClipControl = false;
    else if (!a.empty() && a[0] == '-') return std::fprintf(stderr, "tessera-gl: unknown option %s\n%s", a.c_str(), kUsage), 2;
    else if (input.empty()) input = a;
    else return std::fprintf(stderr, "tessera-gl: one input only (%s)\n%s", a.c_str(), kUsage), 2;
  }
  try {
    if (list) return listDevices();
    if (input.empty() || out.empty()) return std::fprintf(stderr, "%s", kUsage), 2;
    const std::string outExt = fs::path(out).extension().string();
    if (outExt != ".png" && outExt != ".exr") throw Error(out + ": unsupported extension (use .png or .exr)");
    for (const std::string& f : {depthFile, idsFile}) {
      if (!f.empty() && fs::path(f).extension() != ".exr") throw Error(f + ": unsupported extension (use .exr)");
    }

    // The export: the given directory, or `tessera glsl` into a temporary one.
    std::unique_ptr<TempDir> temp;
    fs::path dir = input;
    if (fs::is_directory(dir)) {
      if (!size.empty()) throw Error("--size applies to scene files only: " + input + " is an export");
    } else {
      temp = std::make_unique<TempDir>();
      dir = temp->path / "export";
      runTesseraGlsl(input, dir, size, temp->path / "glsl.log");
    }
    json uniforms;
    try {
      uniforms = json::parse(readFile(dir / "uniforms.json"));
    } catch (const json::exception& e) {
      throw Error((dir / "uniforms.json").string() + ": " + e.what());
    }

    Egl egl;
    std::string chosen;
    openEgl(egl, device, chosen);
    std::fprintf(stderr, "tessera-gl: %s: %s, OpenGL %s\n", chosen.c_str(), glString(GL_RENDERER).c_str(),
                 glString(GL_VERSION).c_str());
    const Frame frame = draw(dir, uniforms, allowClipControl);
    writeOutputs(frame, out, depthFile, idsFile);
    return 0;
  } catch (const NoContext& e) {
    std::fprintf(stderr, "tessera-gl: no OpenGL context: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tessera-gl: %s\n", e.what());
    return 1;
  }
}
