// gl_functions.h — the OpenGL entry points tessera-gl calls, as pointers
// that loadGl() fills with eglGetProcAddress once a context is current: no
// loader library (GLEW, libepoxy). GL/glcorearb.h gives the types and enums.
//
// EGL 1.5 (section 3.10; before it EGL_KHR_get_all_proc_addresses) lets
// eglGetProcAddress return core functions too. The pointers live in
// namespace tessera_gl: they clash with no library's glXxx symbols.
#pragma once

#include <GL/glcorearb.h>  // types and enums only: no GL_GLEXT_PROTOTYPES

#include <string>

#define TESSERA_GL_FUNCTIONS(X)                                                                                     \
  X(PFNGLGETSTRINGPROC, glGetString) X(PFNGLGETSTRINGIPROC, glGetStringi) X(PFNGLGETINTEGERVPROC, glGetIntegerv)    \
  X(PFNGLGETERRORPROC, glGetError) X(PFNGLCREATESHADERPROC, glCreateShader)                                         \
  X(PFNGLSHADERSOURCEPROC, glShaderSource) X(PFNGLCOMPILESHADERPROC, glCompileShader)                               \
  X(PFNGLGETSHADERIVPROC, glGetShaderiv) X(PFNGLGETSHADERINFOLOGPROC, glGetShaderInfoLog)                           \
  X(PFNGLDELETESHADERPROC, glDeleteShader) X(PFNGLCREATEPROGRAMPROC, glCreateProgram)                               \
  X(PFNGLATTACHSHADERPROC, glAttachShader) X(PFNGLBINDATTRIBLOCATIONPROC, glBindAttribLocation)                     \
  X(PFNGLLINKPROGRAMPROC, glLinkProgram) X(PFNGLGETPROGRAMIVPROC, glGetProgramiv)                                   \
  X(PFNGLGETPROGRAMINFOLOGPROC, glGetProgramInfoLog) X(PFNGLUSEPROGRAMPROC, glUseProgram)                           \
  X(PFNGLGETUNIFORMLOCATIONPROC, glGetUniformLocation)                                                              \
  X(PFNGLUNIFORM1FVPROC, glUniform1fv) X(PFNGLUNIFORM2FVPROC, glUniform2fv)                                         \
  X(PFNGLUNIFORM3FVPROC, glUniform3fv) X(PFNGLUNIFORM4FVPROC, glUniform4fv)                                         \
  X(PFNGLUNIFORM1IVPROC, glUniform1iv) X(PFNGLUNIFORM2IVPROC, glUniform2iv)                                         \
  X(PFNGLUNIFORM3IVPROC, glUniform3iv) X(PFNGLUNIFORM4IVPROC, glUniform4iv)                                         \
  X(PFNGLUNIFORM1UIVPROC, glUniform1uiv) X(PFNGLUNIFORM2UIVPROC, glUniform2uiv)                                     \
  X(PFNGLUNIFORM3UIVPROC, glUniform3uiv) X(PFNGLUNIFORM4UIVPROC, glUniform4uiv)                                     \
  X(PFNGLUNIFORMMATRIX2FVPROC, glUniformMatrix2fv) X(PFNGLUNIFORMMATRIX3FVPROC, glUniformMatrix3fv)                 \
  X(PFNGLUNIFORMMATRIX4FVPROC, glUniformMatrix4fv)                                                                  \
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

namespace tessera_gl {

#define TESSERA_GL_DECLARE(type, name) extern type name;
TESSERA_GL_FUNCTIONS(TESSERA_GL_DECLARE)
#undef TESSERA_GL_DECLARE

// Every pointer above, from the current context; fails naming a missing one.
void loadGl();
std::string glString(GLenum name);  // glGetString, "" for none

}  // namespace tessera_gl
