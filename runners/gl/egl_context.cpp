// egl_context.cpp — the EGL display, config and context (egl_context.h), and
// the GL entry points loaded from it (gl_functions.h).
//
// EGL 1.5 with the extensions named: EGL_EXT_platform_base
// (eglGetPlatformDisplayEXT), EGL_MESA_platform_surfaceless,
// EGL_EXT_device_enumeration + EGL_EXT_platform_device, EGL_KHR_create_context
// (3.3 core), EGL_KHR_no_config_context, EGL_KHR_surfaceless_context (current
// with no surface).
#include "egl_context.h"

#include <EGL/eglext.h>

#include <cstdio>
#include <vector>

#include "common/runner.h"
#include "gl_functions.h"

namespace tessera_gl {

#define TESSERA_GL_DEFINE(type, name) type name = nullptr;
TESSERA_GL_FUNCTIONS(TESSERA_GL_DEFINE)
#undef TESSERA_GL_DEFINE

void loadGl() {
#define TESSERA_GL_LOAD(type, name)                        \
  name = reinterpret_cast<type>(eglGetProcAddress(#name)); \
  if (name == nullptr) runner::fail("eglGetProcAddress(\"" #name "\") found no function");
  TESSERA_GL_FUNCTIONS(TESSERA_GL_LOAD)
#undef TESSERA_GL_LOAD
}

std::string glString(GLenum name) {
  const GLubyte* s = glGetString(name);
  return s != nullptr ? reinterpret_cast<const char*>(s) : "";
}

namespace {

bool hasWord(const char* list, const std::string& word) {  // a space-separated extension list
  std::string padded = " ", needle = " ";  // (appended: GCC 12 warns falsely on " " + string)
  padded += list != nullptr ? list : "";
  padded += ' ';
  needle += word;
  needle += ' ';
  return padded.find(needle) != std::string::npos;
}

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

}  // namespace

EglContext::~EglContext() {
  if (display == EGL_NO_DISPLAY) return;
  eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (context != EGL_NO_CONTEXT) eglDestroyContext(display, context);
  eglTerminate(display);
}

void openEgl(EglContext& egl, std::optional<std::uint32_t> device) {
  using runner::NoDevice;
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto getPlatformDisplay =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (getPlatformDisplay == nullptr) runner::fail("EGL has no eglGetPlatformDisplayEXT (EGL_EXT_platform_base)");
  if (!device && hasWord(client, "EGL_MESA_platform_surfaceless")) {
    egl.display = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    egl.chosen = "surfaceless platform";
  } else {
    const std::vector<EGLDeviceEXT> devices = eglDevices();
    const std::uint32_t index = device.value_or(0);
    if (devices.empty()) throw NoDevice("EGL has neither the surfaceless platform nor a device");
    if (index >= devices.size()) runner::noSuchDevice(index, devices.size());
    egl.display = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[index], nullptr);
    egl.chosen = "device " + std::to_string(index);
  }
  const std::string& chosen = egl.chosen;
  EGLint major = 0, minor = 0;
  if (egl.display == EGL_NO_DISPLAY) throw NoDevice(eglError("eglGetPlatformDisplayEXT (" + chosen + ")"));
  if (!eglInitialize(egl.display, &major, &minor)) {
    egl.display = EGL_NO_DISPLAY;
    throw NoDevice(eglError("eglInitialize (" + chosen + ")"));
  }
  if (!eglBindAPI(EGL_OPENGL_API)) throw NoDevice(eglError("eglBindAPI(EGL_OPENGL_API)"));
  // No surface is ever drawn: any config that renders desktop GL (or none,
  // with EGL_KHR_no_config_context) will do.
  EGLConfig config = EGL_NO_CONFIG_KHR;
  if (!hasWord(eglQueryString(egl.display, EGL_EXTENSIONS), "EGL_KHR_no_config_context")) {
    const EGLint wanted[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_SURFACE_TYPE, 0, EGL_NONE};
    EGLint found = 0;
    if (!eglChooseConfig(egl.display, wanted, &config, 1, &found) || found < 1) {
      throw NoDevice(eglError("eglChooseConfig(EGL_OPENGL_BIT) (" + chosen + ")"));
    }
  }
  // 3.3 core asked for; a driver may give a later, compatible version (Mesa: 4.5).
  const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                               EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  egl.context = eglCreateContext(egl.display, config, EGL_NO_CONTEXT, attributes);
  if (egl.context == EGL_NO_CONTEXT) throw NoDevice(eglError("eglCreateContext(OpenGL 3.3 core) (" + chosen + ")"));
  if (!eglMakeCurrent(egl.display, EGL_NO_SURFACE, EGL_NO_SURFACE, egl.context)) {
    throw NoDevice(eglError("eglMakeCurrent(no surface) (" + chosen + ")"));
  }
  loadGl();
}

void listEglDevices() {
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
      EglContext egl;
      openEgl(egl, std::uint32_t(i));
      renderer = glString(GL_RENDERER) + ", OpenGL " + glString(GL_VERSION);
    } catch (const std::exception& e) {
      renderer = std::string("(no context: ") + e.what() + ")";
    }
    std::printf("%zu: %s\n   renderer: %s\n   extensions: %s\n", i, drm ? drm : "(no DRM device file)",
                renderer.c_str(), extensions ? extensions : "");
  }
}

}  // namespace tessera_gl
