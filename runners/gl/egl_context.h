// egl_context.h — a headless EGL context for desktop OpenGL 3.3 core: no
// window, no surface; the runner draws into a framebuffer object.
//
// Inputs: --device N, or none: the Mesa surfaceless platform when EGL lists
// it (EGL_MESA_platform_surfaceless), else device 0 of EGL_EXT_device_enumeration
// through EGL_EXT_platform_device.
// Does not: draw. Replace this file for GLX, WGL or a window system.
#pragma once

#include <EGL/egl.h>

#include <cstdint>
#include <optional>
#include <string>

namespace tessera_gl {

// The display and context, current on this thread until this goes away.
struct EglContext {
  EglContext() = default;
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;
  ~EglContext();
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  std::string chosen;  // "surfaceless platform" or "device N", for messages
};

// Makes `egl` current and loads the GL entry points (gl_functions.h).
// runner::NoDevice (exit status 3) when no OpenGL 3.3 core context can be made.
void openEgl(EglContext& egl, std::optional<std::uint32_t> device);

// --list-devices: the default, then per EGL device its DRM device file
// (EGL_EXT_device_drm), the renderer and version a context on it reports,
// and its extensions.
void listEglDevices();

}  // namespace tessera_gl
