// minimal_gl_host EXPORT_DIR OUT.ppm — draws a `tessera glsl` export with headless EGL and
// OpenGL 4.5 core, written from glsl/README.md alone: no geometry code, everything comes from
// uniforms.json and the object<i>.bin files. Output: binary PPM (P6), rows top to bottom.
#define GL_GLEXT_PROTOTYPES
#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/glcorearb.h>
#include <nlohmann/json.hpp>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

using nlohmann::json;
using std::string;
static void fail(const string& what) { throw std::runtime_error(what); }
static string slurp(const string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail("cannot read " + path);
  return {std::istreambuf_iterator<char>(in), {}};
}

static std::vector<float> floats(const json& values) {  // doubles of floats: the same bits back
  const auto d = values.get<std::vector<double>>();
  return std::vector<float>(d.begin(), d.end());
}

// files.330 of a program, compiled and linked (the shaders give their own attribute locations).
static GLuint buildProgram(const string& dir, const json& files) {
  GLuint program = glCreateProgram();
  char log[4096] = "";
  for (auto [stage, key] : {std::pair{GL_VERTEX_SHADER, "vertex"}, {GL_FRAGMENT_SHADER, "fragment"}}) {
    const string src = slurp(dir + "/" + files[key].get<string>());
    const char* text = src.c_str();
    GLuint shader = glCreateShader(stage);
    glShaderSource(shader, 1, &text, nullptr);
    glCompileShader(shader);
    if (glGetShaderInfoLog(shader, sizeof log, nullptr, log); *log) std::cerr << key << ": " << log;
    glAttachShader(program, shader);
  }
  GLint ok = 0;
  glLinkProgram(program);
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (glGetProgramInfoLog(program, sizeof log, nullptr, log); !ok) fail("link: " + string(log));
  return program;
}

static void setUniform(GLuint program, const string& name, const json& u) {
  const GLint at = glGetUniformLocation(program, name.c_str());
  if (at < 0) return;  // declared but inactive: the compiler dropped it
  const string type = u["type"];
  const GLsizei n = std::max(u["array"].get<int>(), 1);
  const std::vector<float> f = floats(u["value"]);
  if (type == "float") glUniform1fv(at, n, f.data());
  else if (type == "vec3") glUniform3fv(at, n, f.data());
  else if (type == "mat3") glUniformMatrix3fv(at, n, GL_FALSE, f.data());  // column-major
  else if (type == "mat4") glUniformMatrix4fv(at, n, GL_FALSE, f.data());
  else if (type == "uint") glUniform1uiv(at, n, u["value"].get<std::vector<GLuint>>().data());
  else fail("unknown uniform type " + type);
}

// Step 5 of glsl/README.md. Objects are leaked: the process ends after one frame.
static void drawProgram(const string& dir, const json& p) {
  const GLuint program = buildProgram(dir, p["files"]["330"]);
  glUseProgram(program);
  for (auto& [name, u] : p["uniforms"].items()) setUniform(program, name, u);
  // One buffer holds the whole .bin: the vertex array, then (indexed paths) the indices.
  const json& g = p["geometry"];
  const string bin = slurp(dir + "/" + g["uri"].get<string>());
  GLuint vao = 0, buffer = 0;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(1, &buffer);
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffer);
  glBufferData(GL_ARRAY_BUFFER, bin.size(), bin.data(), GL_STATIC_DRAW);
  const json& view = g["vertex_buffer_view"];
  for (auto& [name, a] : g["attributes"].items()) {  // every attribute is a float32 vec3
    const size_t offset = view["byte_offset"].get<size_t>() + a["byte_offset"].get<size_t>();
    glEnableVertexAttribArray(a["location"]);
    glVertexAttribPointer(a["location"], 3, GL_FLOAT, GL_FALSE, view["byte_stride"], (void*)offset);
  }
  const GLsizei count = g["draw"]["count"];
  if (g["draw"]["call"] == "arrays") return glDrawArrays(GL_TRIANGLES, 0, count);
  glDrawElements(GL_TRIANGLES, count, GL_UNSIGNED_INT, (void*)g["index_buffer_view"]["byte_offset"].get<size_t>());
}

int main(int argc, char** argv) try {
  if (argc != 3) fail("usage: minimal_gl_host EXPORT_DIR OUT.ppm");
  const string dir = argv[1];
  const json doc = json::parse(slurp(dir + "/uniforms.json"));
  const int w = doc["image"]["width"], h = doc["image"]["height"];

  // Headless EGL (Mesa's surfaceless platform, else the default display): a 4.5 core context
  // with no config and no surface (EGL_KHR_no_config_context, _surfaceless_context): an FBO.
  auto get = (PFNEGLGETPLATFORMDISPLAYEXTPROC)eglGetProcAddress("eglGetPlatformDisplayEXT");
  EGLDisplay dpy = get ? get(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr) : EGL_NO_DISPLAY;
  if (dpy == EGL_NO_DISPLAY) dpy = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (!eglInitialize(dpy, nullptr, nullptr) || !eglBindAPI(EGL_OPENGL_API)) fail("no EGL for desktop GL");
  const EGLint attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                            EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  EGLContext ctx = eglCreateContext(dpy, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attribs);
  if (!eglMakeCurrent(dpy, EGL_NO_SURFACE, EGL_NO_SURFACE, ctx)) fail("no OpenGL 4.5 core context");

  // Target (step 1): float colour (clamped at read-back: exact 8-bit rounding), float depth.
  GLuint fbo = 0, rb[2] = {};
  glCreateFramebuffers(1, &fbo);
  glCreateRenderbuffers(2, rb);
  glNamedRenderbufferStorage(rb[0], GL_RGBA32F, w, h);
  glNamedRenderbufferStorage(rb[1], GL_DEPTH_COMPONENT32F, w, h);
  glNamedFramebufferRenderbuffer(fbo, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, rb[0]);
  glNamedFramebufferRenderbuffer(fbo, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, rb[1]);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);  // (incomplete: the glGetError below reports it)
  glViewport(0, 0, w, h);

  // Clear (step 2) before the state (steps 3-4): glClear obeys glDepthMask.
  glClearBufferfv(GL_COLOR, 0, floats(doc["clear"]["color"]).data());
  glClearBufferfv(GL_DEPTH, 0, floats(json::array({doc["clear"]["depth"]})).data());
  const json& r = doc["raster"];
  glFrontFace(r["front_face"] == "ccw" ? GL_CCW : GL_CW);
  if (r["cull"] != "none") glEnable(GL_CULL_FACE);
  glCullFace(r["cull"] == "front" ? GL_FRONT : GL_BACK);
  if (r["depth"]["test"].get<bool>()) glEnable(GL_DEPTH_TEST);
  const string funcs[] = {"never", "less", "equal", "lequal", "greater", "notequal", "gequal", "always"};
  glDepthFunc(GL_NEVER + (std::find(funcs, funcs + 8, r["depth"]["func"]) - funcs));  // in GL_NEVER.. order
  glDepthMask(r["depth"]["write"].get<bool>() ? GL_TRUE : GL_FALSE);
  if (r["clip_depth"] == "zero_to_one") glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);
  for (const json& p : doc["programs"]) drawProgram(dir, p);  // in programs order

  // Read back (step 6): clamp (NaN to 0), floor(255 c + 1/2), GL's bottom-up rows flipped.
  std::vector<float> rgb(size_t(w) * h * 3);  // rows of 12 w bytes: the default alignment fits
  glReadPixels(0, 0, w, h, GL_RGB, GL_FLOAT, rgb.data());
  if (GLenum e = glGetError(); e != GL_NO_ERROR) fail("OpenGL error " + std::to_string(e));
  std::ofstream out(argv[2], std::ios::binary);
  out << "P6\n" << w << " " << h << "\n255\n";
  for (int y = h - 1; y >= 0; --y)
    for (size_t i = size_t(y) * w * 3; i < size_t(y + 1) * w * 3; ++i)  // fmax(NaN, 0) = 0
      out.put(char(int(std::floor(255.0f * std::min(std::fmax(rgb[i], 0.0f), 1.0f) + 0.5f))));
  if (!out.flush()) fail(string("cannot write ") + argv[2]);
  eglTerminate(dpy);
  return 0;
} catch (const std::exception& e) {
  std::cerr << "minimal_gl_host: " << e.what() << "\n";
  return 1;
}
