// tessera_gl.cpp — tessera-gl: draws a `tessera glsl` export with desktop
// OpenGL 3.3 core on a headless EGL context, so that `tessera diff` can
// compare it with `tessera render` pixel by pixel.
//
// Inputs: the export as runner::openExport reads it (the 330 shaders,
// uniforms, object<i>.bin), a context from egl_context.cpp.
// Does not: parse the command line, read files or write images
// (runners/common/ does, for every runner); it only makes GL calls.
//
//   tessera-gl SCENE.json|EXPORT_DIR -o OUT [--depth F] [--primitive-ids F]
//              [--size WxH] [--device N] [--list-devices] [--no-clip-control]
//
// In the order of this file: the raster state, one program per object
// (shaders, uniforms, buffers, draw call), the draw (framebuffer object,
// clear, clip depth), the read-back, main.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "common/export.h"
#include "common/image_files.h"
#include "common/runner.h"
#include "egl_context.h"
#include "gl_functions.h"

namespace tessera_gl {

namespace {

using runner::fail;

PFNGLCLIPCONTROLPROC glClipControl = nullptr;  // GL 4.5 or ARB_clip_control only

GLenum depthFunc(runner::CompareOp op) {
  const GLenum funcs[] = {GL_NEVER, GL_LESS, GL_EQUAL, GL_LEQUAL, GL_GREATER, GL_NOTEQUAL, GL_GEQUAL, GL_ALWAYS};
  return funcs[int(op)];  // in runner::CompareOp's order
}

// Front faces, culling, the depth test and writes, from uniforms.json's raster.
void setRasterState(const runner::Export& x) {
  glFrontFace(x.raster.frontFace == runner::FrontFace::ccw ? GL_CCW : GL_CW);
  if (x.raster.cull == runner::Cull::none) {
    glDisable(GL_CULL_FACE);
  } else {
    glEnable(GL_CULL_FACE);
    glCullFace(x.raster.cull == runner::Cull::back ? GL_BACK : GL_FRONT);
  }
  if (x.raster.depthTest) {
    glEnable(GL_DEPTH_TEST);  // (with the test off, GL writes no depth either, as Tessera)
    glDepthFunc(depthFunc(x.raster.depthFunc));
  } else {
    glDisable(GL_DEPTH_TEST);
  }
  glDepthMask(x.raster.depthWrite ? GL_TRUE : GL_FALSE);
}

GLuint compileShader(GLenum stage, const runner::Shader& s) {
  const GLuint shader = glCreateShader(stage);
  const char* text = s.source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[4096] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    fail(s.file.string() + ": GLSL compile error:\n" + log);
  }
  return shader;
}

// One uniform, by its type and array length (GL 4.6 core, section 7.6.1:
// glUniform*fv for floats, *iv for ints and bools, *uiv for uints,
// glUniformMatrix*fv column-major with transpose GL_FALSE).
// `zeroToOneByMatrix`: z' = 2z - w on clipFromModel (see drawExport).
void setUniform(GLuint program, const runner::Uniform& u, bool zeroToOneByMatrix) {
  const GLint location = glGetUniformLocation(program, u.name.c_str());
  if (location < 0) return;  // declared but not used by the shaders: optimized out
  const GLsizei count = GLsizei(std::max<std::uint32_t>(u.array, 1));
  const int rows = u.type.rows;
  if (u.type.columns > 1) {
    std::vector<float> v = u.floats();
    if (u.name == "clipFromModel" && zeroToOneByMatrix) {
      // Column-major: row 2 of each column c becomes 2 z - w. Its rounding
      // (one float product and difference) is why depth then differs slightly.
      for (std::size_t c = 0; c < 4; ++c) v[4 * c + 2] = 2.0f * v[4 * c + 2] - v[4 * c + 3];
    }
    const PFNGLUNIFORMMATRIX4FVPROC matrix[] = {glUniformMatrix2fv, glUniformMatrix3fv, glUniformMatrix4fv};
    matrix[u.type.columns - 2](location, count, GL_FALSE, v.data());
  } else if (u.type.scalar == 'f') {
    const PFNGLUNIFORM1FVPROC vector[] = {glUniform1fv, glUniform2fv, glUniform3fv, glUniform4fv};
    vector[rows - 1](location, count, u.floats().data());
  } else if (u.type.scalar == 'u') {
    const PFNGLUNIFORM1UIVPROC vector[] = {glUniform1uiv, glUniform2uiv, glUniform3uiv, glUniform4uiv};
    vector[rows - 1](location, count, u.words.data());
  } else {
    std::vector<GLint> v(u.words.size());
    std::memcpy(v.data(), u.words.data(), u.words.size() * 4);
    const PFNGLUNIFORM1IVPROC vector[] = {glUniform1iv, glUniform2iv, glUniform3iv, glUniform4iv};
    vector[rows - 1](location, count, v.data());
  }
  if (glGetError() != GL_NO_ERROR) fail(u.where + ": glUniform failed: is \"" + u.typeName + "\" the shader's type?");
}

// One program of the export: compile, link, set the uniforms, upload the
// vertex and index views of object<i>.bin, draw. GL objects are left for
// eglTerminate to free.
void drawProgram(const runner::Program& p, bool zeroToOneByMatrix) {
  const GLuint vertex = compileShader(GL_VERTEX_SHADER, p.vertex);
  const GLuint fragment = compileShader(GL_FRAGMENT_SHADER, p.fragment);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vertex);
  glAttachShader(program, fragment);
  const runner::Geometry& g = p.geometry;
  for (const runner::Attribute& a : g.attributes) glBindAttribLocation(program, a.location, a.name.c_str());
  glLinkProgram(program);
  glDeleteShader(vertex);
  glDeleteShader(fragment);
  GLint linked = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &linked);
  if (linked != GL_TRUE) {
    char log[4096] = {};
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    fail(p.where + " (" + p.vertex.file.filename().string() + ", " + p.fragment.file.filename().string() +
         "): GLSL link error:\n" + log);
  }
  glUseProgram(program);
  if (zeroToOneByMatrix) runner::clipFromModel(p);  // a mat4, or a message
  for (const runner::Uniform& u : p.uniforms) setUniform(program, u, zeroToOneByMatrix);

  // The vertex array: one interleaved buffer, float attributes at their locations.
  GLuint vao = 0, vbo = 0, ebo = 0;
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(1, &vbo);
  glBindBuffer(GL_ARRAY_BUFFER, vbo);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(g.vertexBytes), g.bytes.data() + g.vertexOffset, GL_STATIC_DRAW);
  for (const runner::Attribute& a : g.attributes) {
    glEnableVertexAttribArray(a.location);
    glVertexAttribPointer(a.location, GLint(a.components), GL_FLOAT, GL_FALSE, GLsizei(g.stride),
                          reinterpret_cast<const void*>(std::uintptr_t(a.offset)));
  }
  if (g.indexed) {
    glGenBuffers(1, &ebo);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, ebo);  // part of the VAO's state
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(g.indexBytes), g.bytes.data() + g.indexOffset, GL_STATIC_DRAW);
    glDrawElements(GL_TRIANGLES, GLsizei(g.count), GL_UNSIGNED_INT, nullptr);
  } else {
    glDrawArrays(GL_TRIANGLES, 0, GLsizei(g.count));
  }
  glBindVertexArray(0);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR) fail(p.where + ": OpenGL error " + std::to_string(e));
}

// Reads attachment `buffer` (or depth) bottom-up (GL's row 0 is the bottom),
// returns rows top-down, as Tessera's files store them.
template <class T>
std::vector<T> readRows(std::uint32_t w, std::uint32_t h, int channels, GLenum buffer, GLenum format, GLenum type) {
  if (buffer != GL_NONE) glReadBuffer(buffer);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  std::vector<T> bottomUp(std::size_t(w) * std::size_t(h) * std::size_t(channels)), out(bottomUp.size());
  glReadPixels(0, 0, GLsizei(w), GLsizei(h), format, type, bottomUp.data());
  const std::size_t row = std::size_t(w) * std::size_t(channels);
  for (std::size_t y = 0; y < std::size_t(h); ++y) {
    std::memcpy(&out[y * row], &bottomUp[(std::size_t(h) - 1 - y) * row], row * sizeof(T));
  }
  return out;
}

// Whether this context can take clip_depth zero_to_one as it is: GL 4.5, or
// GL_ARB_clip_control (the GL 4.6 core spec, sections 13.7 and 13.8.1).
bool hasClipControl() {
  GLint major = 0, minor = 0, extensions = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  glGetIntegerv(GL_NUM_EXTENSIONS, &extensions);
  bool clipControl = major > 4 || (major == 4 && minor >= 5);
  for (GLint i = 0; i < extensions && !clipControl; ++i) {
    clipControl = reinterpret_cast<const char*>(glGetStringi(GL_EXTENSIONS, GLuint(i))) == std::string("GL_ARB_clip_control");
  }
  if (clipControl) glClipControl = reinterpret_cast<PFNGLCLIPCONTROLPROC>(eglGetProcAddress("glClipControl"));
  return glClipControl != nullptr;
}

runner::Frame drawExport(const runner::Options& o, const runner::Export& x) {
  EglContext egl;
  openEgl(egl, o.device);
  std::fprintf(stderr, "tessera-gl: %s: %s, OpenGL %s\n", egl.chosen.c_str(), glString(GL_RENDERER).c_str(),
               glString(GL_VERSION).c_str());
  runner::Frame f;
  f.width = x.width;
  f.height = x.height;

  // The clip-space depth range. zero_to_one needs glClipControl. A strict
  // 3.3 host gets the same window depth z/w from [-w, w] by premultiplying
  // clipFromModel with z' = 2z - w, but not the same floats: the product
  // and z'/w round differently (an ulp or so of depth), and z/w near 0
  // (reversed_z: far away) passes through -1 + 2z/w, which keeps none of
  // the small values' precision: what reversed depth in [0, w] buys is lost.
  const bool zeroToOne = x.raster.clipDepth == runner::ClipDepth::zero_to_one;
  const bool clipControl = hasClipControl() && !o.has("--no-clip-control");
  const bool byMatrix = zeroToOne && !clipControl;
  if (zeroToOne && !byMatrix) glClipControl(GL_LOWER_LEFT, GL_ZERO_TO_ONE);  // origin stays lower left: NDC y up
  if (byMatrix) {
    std::fprintf(stderr, "tessera-gl: without glClipControl: clip_depth zero_to_one drawn with clipFromModel premultiplied by "
                         "z' = 2z - w; depth differs from Tessera's by rounding%s\n",
                 x.raster.reversedZ ? ", and reversed_z keeps none of its precision near depth 0 (depth ties far away)" : "");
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
    glRenderbufferStorage(GL_RENDERBUFFER, formats[i], GLsizei(f.width), GLsizei(f.height));
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachments[i], GL_RENDERBUFFER, rb[i]);
  }
  const GLenum drawBuffers[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};  // fragment outputs 0 and 1
  glDrawBuffers(2, drawBuffers);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) fail("framebuffer object is not complete");
  glViewport(0, 0, GLsizei(f.width), GLsizei(f.height));
  glDisable(GL_DITHER);

  // Clear to uniforms.json's `clear` (the depth mask must be on for the
  // depth clear), then the raster state.
  const GLuint noId[4] = {x.clear.primitiveId, 0, 0, 0};
  glDepthMask(GL_TRUE);
  glClearBufferfv(GL_COLOR, 0, x.clear.color);
  glClearBufferuiv(GL_COLOR, 1, noId);
  glClearBufferfv(GL_DEPTH, 0, &x.clear.depth);
  setRasterState(x);

  // The objects in program order; primitive IDs continue across them
  // through each program's firstPrimitiveId uniform.
  for (const runner::Program& p : x.programs) drawProgram(p, byMatrix);
  glFinish();

  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  f.rgba = readRows<float>(f.width, f.height, 4, GL_COLOR_ATTACHMENT0, GL_RGBA, GL_FLOAT);
  f.ids = readRows<std::uint32_t>(f.width, f.height, 1, GL_COLOR_ATTACHMENT1, GL_RED_INTEGER, GL_UNSIGNED_INT);
  f.depth = readRows<float>(f.width, f.height, 1, GL_NONE, GL_DEPTH_COMPONENT, GL_FLOAT);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR) fail("OpenGL error " + std::to_string(e) + " while drawing");
  return f;
}

}  // namespace

}  // namespace tessera_gl

int main(int argc, char** argv) {
  const runner::Runner gl = {
      .name = "tessera-gl",
      .glsl = "330",
      .summary = "Draws a `tessera glsl` export (of SCENE.json, or EXPORT_DIR) with OpenGL 3.3 core\n"
                 "on headless EGL.\n",
      .device = "EGL device N (default: the surfaceless platform, else device 0)",
      .list = "list the EGL devices and exit",
      .noDevice = "no OpenGL 3.3 core context",
      .flags = {{"--no-clip-control", "draw clip_depth zero_to_one as a strict 3.3 host does"}},
      .listDevices = tessera_gl::listEglDevices,
      .draw = tessera_gl::drawExport,
  };
  return runner::runnerMain(argc, argv, gl);
}
