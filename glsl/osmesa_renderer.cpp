// osmesa_renderer.cpp — the OSMesa/llvmpipe context, shader compilation,
// buffer objects, the framebuffer object and the per-frame draw loop.
#include "glsl/osmesa_renderer.h"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "glsl/emitter.h"
#include "glsl/geometry_export.h"

namespace tessera::glsl {

namespace {

GLuint compile(GLenum stage, const std::string& source, const std::string& what) {
  const GLuint shader = glCreateShader(stage);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    char log[4096] = {};
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    throw std::runtime_error(what + ": GLSL compile error: " + log);
  }
  return shader;
}

GLenum depthFunc(raster::DepthFunc func) {
  switch (func) {
    case raster::DepthFunc::Never: return GL_NEVER;
    case raster::DepthFunc::Less: return GL_LESS;
    case raster::DepthFunc::LEqual: return GL_LEQUAL;
    case raster::DepthFunc::Equal: return GL_EQUAL;
    case raster::DepthFunc::Greater: return GL_GREATER;
    case raster::DepthFunc::GEqual: return GL_GEQUAL;
    case raster::DepthFunc::NotEqual: return GL_NOTEQUAL;
    case raster::DepthFunc::Always: return GL_ALWAYS;
  }
  return GL_LESS;
}

}  // namespace

struct OsmesaRenderer::Impl {
  OSMesaContext context = nullptr;
  unsigned char dummyPixel[4] = {};  // OSMesa needs a buffer; frames go to the FBO

  struct Draw {
    GLuint program = 0, vao = 0, vbo = 0, ebo = 0;
    GLsizei count = 0;
    bool indexed = true;
  };
  std::vector<Draw> draws;
  GLuint fbo = 0, color = 0, depth = 0, ids = 0;
  OsmesaTarget target;
  raster::RasterState state;
  float clearDepth = 1.0f;  // raster::clearDepth of the camera's depth convention
  PFNGLCLIPCONTROLPROC clipControl = nullptr;  // glClipControl, looked up in prepare()
  glm::vec4 background{0.0f};

  void releaseTarget() {
    if (fbo != 0) glDeleteFramebuffers(1, &fbo);
    GLuint buffers[3] = {color, depth, ids};
    glDeleteRenderbuffers(3, buffers);
    fbo = color = depth = ids = 0;
  }
  void releaseDraws() {
    for (Draw& d : draws) {
      glDeleteProgram(d.program);
      glDeleteVertexArrays(1, &d.vao);
      glDeleteBuffers(1, &d.vbo);
      if (d.ebo != 0) glDeleteBuffers(1, &d.ebo);
    }
    draws.clear();
  }
};

std::unique_ptr<OsmesaRenderer> OsmesaRenderer::create(int threads, std::string& why) {
  setenv("GALLIUM_DRIVER", "llvmpipe", 1);
  if (threads > 0) setenv("LP_NUM_THREADS", std::to_string(threads).c_str(), 1);
  const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                            OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  std::unique_ptr<OsmesaRenderer> renderer(new OsmesaRenderer());
  renderer->impl_ = std::make_unique<Impl>();
  Impl& impl = *renderer->impl_;
  impl.context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (impl.context == nullptr) {
    why = "OSMesaCreateContextAttribs(core 3.3) failed";
    return nullptr;
  }
  if (!OSMesaMakeCurrent(impl.context, impl.dummyPixel, GL_UNSIGNED_BYTE, 1, 1)) {
    why = "OSMesaMakeCurrent failed";
    return nullptr;
  }
  const std::string name = renderer->rendererName();
  if (name.find("llvmpipe") == std::string::npos) {
    why = "renderer is '" + name + "', not llvmpipe";
    return nullptr;
  }
  return renderer;
}

OsmesaRenderer::~OsmesaRenderer() {
  if (impl_ && impl_->context != nullptr) {
    OSMesaMakeCurrent(impl_->context, impl_->dummyPixel, GL_UNSIGNED_BYTE, 1, 1);
    impl_->releaseTarget();
    impl_->releaseDraws();
    OSMesaDestroyContext(impl_->context);
  }
}

std::string OsmesaRenderer::rendererName() const {
  const GLubyte* s = glGetString(GL_RENDERER);
  return s != nullptr ? reinterpret_cast<const char*>(s) : "";
}

std::string OsmesaRenderer::glVersion() const {
  const GLubyte* s = glGetString(GL_VERSION);
  return s != nullptr ? reinterpret_cast<const char*>(s) : "";
}

void OsmesaRenderer::prepare(const scenes::Scene& scene, const OsmesaTarget& target) {
  Impl& impl = *impl_;
  impl.releaseDraws();
  impl.state = scene.raster;
  impl.clearDepth = raster::clearDepth(scene.cameraSettings.depth);
  // Set in every frame where available (the context may be shared by
  // scenes of different conventions); required only for zero_to_one.
  impl.clipControl = reinterpret_cast<PFNGLCLIPCONTROLPROC>(OSMesaGetProcAddress("glClipControl"));
  if (impl.clipControl == nullptr && scene.raster.clipDepth != raster::ClipDepthRange::NegativeOneToOne) {
    throw std::runtime_error("OSMesa has no glClipControl: cannot draw with clip_depth zero_to_one");
  }
  impl.background = scene.image.background;
  width_ = scene.image.width;
  height_ = scene.image.height;
  const std::vector<GlslProgram> programs = emitScene(scene);
  for (const GlslProgram& p : programs) {
    Impl::Draw draw;
    const std::string what = "object " + std::to_string(p.object) + " (" + p.objectName + ")";
    const GLuint vs = compile(GL_VERTEX_SHADER, p.vertex330, what + " vertex shader");
    const GLuint fs = compile(GL_FRAGMENT_SHADER, p.fragment330, what + " fragment shader");
    draw.program = glCreateProgram();
    glAttachShader(draw.program, vs);
    glAttachShader(draw.program, fs);
    glLinkProgram(draw.program);
    glDeleteShader(vs);
    glDeleteShader(fs);
    GLint linked = GL_FALSE;
    glGetProgramiv(draw.program, GL_LINK_STATUS, &linked);
    if (linked != GL_TRUE) {
      char log[4096] = {};
      glGetProgramInfoLog(draw.program, sizeof log, nullptr, log);
      throw std::runtime_error(what + ": GLSL link error: " + log);
    }
    glUseProgram(draw.program);
    for (const Uniform& u : p.uniforms) {
      const GLint location = glGetUniformLocation(draw.program, u.name.c_str());
      if (location < 0) continue;  // declared but optimized out
      const GLsizei count = std::max(u.arrayLength, 1);
      if (u.type == "mat4") glUniformMatrix4fv(location, 1, GL_FALSE, u.values.data());
      else if (u.type == "mat3") glUniformMatrix3fv(location, 1, GL_FALSE, u.values.data());
      else if (u.type == "vec3") glUniform3fv(location, count, u.values.data());
      else if (u.type == "float") glUniform1fv(location, count, u.values.data());
      else if (u.type == "uint") glUniform1ui(location, GLuint(u.values[0]));
    }

    const VertexData data = buildVertexData(scene.objects[p.object], p);
    glGenVertexArrays(1, &draw.vao);
    glBindVertexArray(draw.vao);
    glGenBuffers(1, &draw.vbo);
    glBindBuffer(GL_ARRAY_BUFFER, draw.vbo);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.vertices.size() * sizeof(float)), data.vertices.data(), GL_STATIC_DRAW);
    const GLsizei stride = GLsizei(p.layout.floatsPerVertex * sizeof(float));
    for (const VertexAttribute& a : p.layout.attributes) {
      glEnableVertexAttribArray(GLuint(a.location));
      glVertexAttribPointer(GLuint(a.location), a.components, GL_FLOAT, GL_FALSE, stride,
                            reinterpret_cast<const void*>(std::uintptr_t(a.offsetFloats) * sizeof(float)));
    }
    draw.indexed = p.layout.indexed;
    if (draw.indexed) {
      glGenBuffers(1, &draw.ebo);
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, draw.ebo);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(data.indices.size() * sizeof(std::uint32_t)), data.indices.data(),
                   GL_STATIC_DRAW);
      draw.count = GLsizei(data.indices.size());
    } else {
      draw.count = GLsizei(data.vertices.size() / std::size_t(p.layout.floatsPerVertex));
    }
    glBindVertexArray(0);
    impl.draws.push_back(draw);
  }
  setTarget(target);
}

void OsmesaRenderer::setTarget(const OsmesaTarget& target) {
  Impl& impl = *impl_;
  impl.releaseTarget();
  impl.target = target;
  glGenFramebuffers(1, &impl.fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, impl.fbo);
  auto renderbuffer = [&](GLenum format, GLenum attachment) {
    GLuint rb = 0;
    glGenRenderbuffers(1, &rb);
    glBindRenderbuffer(GL_RENDERBUFFER, rb);
    glRenderbufferStorage(GL_RENDERBUFFER, format, width_, height_);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, rb);
    return rb;
  };
  impl.color = renderbuffer(target.floatColor ? GL_RGBA32F : GL_RGBA8, GL_COLOR_ATTACHMENT0);
  impl.depth = renderbuffer(target.depthBits == 24 ? GL_DEPTH_COMPONENT24 : GL_DEPTH_COMPONENT32F, GL_DEPTH_ATTACHMENT);
  if (target.primitiveIds) impl.ids = renderbuffer(GL_R32UI, GL_COLOR_ATTACHMENT1);
  const GLenum buffers[2] = {GL_COLOR_ATTACHMENT0, target.primitiveIds ? GLenum(GL_COLOR_ATTACHMENT1) : GLenum(GL_NONE)};
  glDrawBuffers(2, buffers);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    throw std::runtime_error("OSMesa framebuffer object is not complete");
  }
}

void OsmesaRenderer::renderFrame() {
  Impl& impl = *impl_;
  glBindFramebuffer(GL_FRAMEBUFFER, impl.fbo);
  glViewport(0, 0, width_, height_);
  glDisable(GL_BLEND);
  glDisable(GL_DITHER);
  glDisable(GL_SCISSOR_TEST);
  // The scene's state (raster/raster_state.h): CCW front faces, culling, depth.
  glFrontFace(GL_CCW);
  // The clip-space depth range (GL 4.5 / ARB_clip_control, which libOSMesa
  // does not export: looked up in prepare(); the origin stays OpenGL's lower
  // left, as Tessera's NDC y is up).
  if (impl.clipControl != nullptr) {
    impl.clipControl(GL_LOWER_LEFT, impl.state.clipDepth == raster::ClipDepthRange::ZeroToOne ? GL_ZERO_TO_ONE
                                                                                             : GL_NEGATIVE_ONE_TO_ONE);
  }
  if (impl.state.cull == raster::CullMode::None) {
    glDisable(GL_CULL_FACE);
  } else {
    glEnable(GL_CULL_FACE);
    glCullFace(impl.state.cull == raster::CullMode::Back ? GL_BACK : GL_FRONT);
  }
  if (impl.state.depth.test) {
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(depthFunc(impl.state.depth.func));
  } else {
    glDisable(GL_DEPTH_TEST);
  }
  glDepthMask(GL_TRUE);  // so that the clear reaches the depth buffer
  const GLfloat background[4] = {impl.background.r, impl.background.g, impl.background.b, impl.background.a};
  glClearBufferfv(GL_COLOR, 0, background);
  if (impl.target.primitiveIds) {
    const GLuint none[4] = {0xFFFFFFFFu, 0, 0, 0};
    glClearBufferuiv(GL_COLOR, 1, none);
  }
  glClearBufferfv(GL_DEPTH, 0, &impl.clearDepth);
  glDepthMask(impl.state.depth.write ? GL_TRUE : GL_FALSE);
  for (const Impl::Draw& d : impl.draws) {
    glUseProgram(d.program);
    glBindVertexArray(d.vao);
    if (d.indexed) {
      glDrawElements(GL_TRIANGLES, d.count, GL_UNSIGNED_INT, nullptr);
    } else {
      glDrawArrays(GL_TRIANGLES, 0, d.count);
    }
  }
  glBindVertexArray(0);
  glFinish();
}

std::vector<float> OsmesaRenderer::readColor() const {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, impl_->fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT0);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  const std::size_t row = std::size_t(width_) * 4;
  std::vector<float> bottomUp(row * std::size_t(height_));
  glReadPixels(0, 0, width_, height_, GL_RGBA, GL_FLOAT, bottomUp.data());
  std::vector<float> out(bottomUp.size());
  for (int y = 0; y < height_; ++y) {
    const float* src = &bottomUp[std::size_t(height_ - 1 - y) * row];
    float* dst = &out[std::size_t(y) * row];
    // The framebuffer write's clamp (Tessera's, and any UNORM target's).
    for (std::size_t i = 0; i < row; ++i) dst[i] = std::clamp(src[i], 0.0f, 1.0f);
  }
  return out;
}

std::vector<float> OsmesaRenderer::readDepth() const {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, impl_->fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  const std::size_t row = std::size_t(width_);
  std::vector<float> bottomUp(row * std::size_t(height_));
  glReadPixels(0, 0, width_, height_, GL_DEPTH_COMPONENT, GL_FLOAT, bottomUp.data());
  std::vector<float> out(bottomUp.size());
  for (int y = 0; y < height_; ++y) {
    std::memcpy(&out[std::size_t(y) * row], &bottomUp[std::size_t(height_ - 1 - y) * row], row * sizeof(float));
  }
  return out;
}

std::vector<std::uint32_t> OsmesaRenderer::readPrimitiveIds() const {
  if (!impl_->target.primitiveIds) throw std::logic_error("render target has no primitive-ID attachment");
  glBindFramebuffer(GL_READ_FRAMEBUFFER, impl_->fbo);
  glReadBuffer(GL_COLOR_ATTACHMENT1);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  const std::size_t row = std::size_t(width_);
  std::vector<std::uint32_t> bottomUp(row * std::size_t(height_));
  glReadPixels(0, 0, width_, height_, GL_RED_INTEGER, GL_UNSIGNED_INT, bottomUp.data());
  std::vector<std::uint32_t> out(bottomUp.size());
  for (int y = 0; y < height_; ++y) {
    std::memcpy(&out[std::size_t(y) * row], &bottomUp[std::size_t(height_ - 1 - y) * row], row * sizeof(std::uint32_t));
  }
  return out;
}

}  // namespace tessera::glsl
