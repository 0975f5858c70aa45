#include "fala/render/egl_context.h"

#include <cstdio>
#include <cstring>
#include <mutex>
#include <string>
#include <vector>

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include "fala/core/error.h"

#include "gl.h"

namespace fala::render {
namespace {

std::string eglErrorName(EGLint code) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "EGL error 0x%04x", static_cast<unsigned>(code));
  return buf;
}

bool hasExtension(const char* list, const char* name) {
  if (list == nullptr) return false;
  const size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)) != nullptr; p += n) {
    const bool startOk = p == list || p[-1] == ' ';
    const bool endOk = p[n] == ' ' || p[n] == '\0';
    if (startOk && endOk) return true;
  }
  return false;
}

// One EGL display for the whole process: eglTerminate is not reference-counted
// in EGL 1.5, so contexts count themselves here and the last one terminates.
struct SharedDisplay {
  std::mutex mutex;
  EGLDisplay display = EGL_NO_DISPLAY;
  std::string platform;
  int users = 0;
};

SharedDisplay& shared() {
  static SharedDisplay s;
  return s;
}

EGLDisplay tryInitialize(EGLDisplay display, const char* label, std::string& failures) {
  if (display == EGL_NO_DISPLAY) {
    failures += std::string(label) + ": no display (" + eglErrorName(eglGetError()) + "); ";
    return EGL_NO_DISPLAY;
  }
  EGLint major = 0, minor = 0;
  if (eglInitialize(display, &major, &minor) != EGL_TRUE) {
    failures += std::string(label) + ": eglInitialize failed (" + eglErrorName(eglGetError()) + "); ";
    return EGL_NO_DISPLAY;
  }
  return display;
}

// Surfaceless Mesa first (no display server, no DRM device needed), then the
// default display, then the first EGL device.
EGLDisplay openDisplay(std::string& platform) {
  std::string failures;
  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  auto getPlatformDisplay =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (getPlatformDisplay != nullptr && hasExtension(client, "EGL_MESA_platform_surfaceless")) {
    EGLDisplay d =
        tryInitialize(getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr),
                      "surfaceless", failures);
    if (d != EGL_NO_DISPLAY) return platform = "surfaceless", d;
  } else {
    failures += "surfaceless: EGL_MESA_platform_surfaceless not offered; ";
  }
  if (EGLDisplay d = tryInitialize(eglGetDisplay(EGL_DEFAULT_DISPLAY), "default", failures);
      d != EGL_NO_DISPLAY) {
    return platform = "default", d;
  }
  auto queryDevices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  EGLDeviceEXT device = nullptr;
  EGLint count = 0;
  if (getPlatformDisplay != nullptr && queryDevices != nullptr &&
      queryDevices(1, &device, &count) == EGL_TRUE && count > 0) {
    EGLDisplay d =
        tryInitialize(getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, device, nullptr), "device", failures);
    if (d != EGL_NO_DISPLAY) return platform = "device", d;
  } else {
    failures += "device: no EGL device; ";
  }
  throw SystemError("no EGL display for offscreen rendering (" + failures +
                    "is Mesa's libEGL installed? see docs/render.md)");
}

EGLDisplay acquireDisplay() {
  SharedDisplay& s = shared();
  std::lock_guard lock(s.mutex);
  if (s.users == 0) s.display = openDisplay(s.platform);
  ++s.users;
  return s.display;
}

void releaseDisplay() {
  SharedDisplay& s = shared();
  std::lock_guard lock(s.mutex);
  if (--s.users == 0) {
    eglTerminate(s.display);
    s.display = EGL_NO_DISPLAY;
  }
}

// A config able to back a pbuffer, or EGL_NO_CONFIG_KHR when the display
// allows config-less contexts (we draw into FBOs, so the config hardly matters).
EGLConfig chooseConfig(EGLDisplay display) {
  const EGLint attributes[] = {EGL_SURFACE_TYPE,
                               EGL_PBUFFER_BIT,
                               EGL_RENDERABLE_TYPE,
                               EGL_OPENGL_BIT,
                               EGL_RED_SIZE,
                               8,
                               EGL_GREEN_SIZE,
                               8,
                               EGL_BLUE_SIZE,
                               8,
                               EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (eglChooseConfig(display, attributes, &config, 1, &count) == EGL_TRUE && count > 0) return config;
  if (hasExtension(eglQueryString(display, EGL_EXTENSIONS), "EGL_KHR_no_config_context"))
    return EGL_NO_CONFIG_KHR;
  throw SystemError(
      "no EGL config with EGL_PBUFFER_BIT and EGL_OPENGL_BIT, and no EGL_KHR_no_config_context");
}

}  // namespace

GlInfo currentGlInfo() {
  auto text = [](GLenum name) {
    const auto* s = reinterpret_cast<const char*>(glGetString(name));
    return std::string(s != nullptr ? s : "");
  };
  GlInfo info{text(GL_VERSION), text(GL_RENDERER), text(GL_VENDOR), text(GL_SHADING_LANGUAGE_VERSION)};
  glGetIntegerv(GL_MAJOR_VERSION, &info.major);
  glGetIntegerv(GL_MINOR_VERSION, &info.minor);
  GLint mask = 0;
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &mask);
  info.core = (mask & GL_CONTEXT_CORE_PROFILE_BIT) != 0;
  return info;
}

EglContext::EglContext() {
  EGLDisplay display = acquireDisplay();
  try {
    if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) {
      throw SystemError("EGL cannot bind the desktop OpenGL API (" + eglErrorName(eglGetError()) + ")");
    }
    EGLConfig config = chooseConfig(display);
    const EGLint attributes[] = {EGL_CONTEXT_MAJOR_VERSION,
                                 3,
                                 EGL_CONTEXT_MINOR_VERSION,
                                 3,
                                 EGL_CONTEXT_OPENGL_PROFILE_MASK,
                                 EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                 EGL_NONE};
    context_ = eglCreateContext(display, config, EGL_NO_CONTEXT, attributes);
    if (context_ == EGL_NO_CONTEXT) {
      throw SystemError("no OpenGL 3.3 core context from EGL on the " + platform() + " platform (" +
                        eglErrorName(eglGetError()) + ")");
    }
    if (!hasExtension(eglQueryString(display, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context")) {
      if (config == EGL_NO_CONFIG_KHR)
        throw SystemError("EGL offers neither surfaceless contexts nor pbuffers");
      const EGLint pbuffer[] = {EGL_WIDTH, 1, EGL_HEIGHT, 1, EGL_NONE};
      surface_ = eglCreatePbufferSurface(display, config, pbuffer);
      if (surface_ == EGL_NO_SURFACE) {
        throw SystemError("cannot create a 1x1 EGL pbuffer (" + eglErrorName(eglGetError()) + ")");
      }
    }
    makeCurrent();
    const GlInfo info = currentGlInfo();
    if (info.major * 10 + info.minor < 33 || !info.core) {
      throw SystemError("EGL gave OpenGL " + info.version + ", not a 3.3 core profile");
    }
  } catch (...) {
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (surface_ != nullptr) eglDestroySurface(display, surface_);
    if (context_ != nullptr) eglDestroyContext(display, context_);
    releaseDisplay();
    throw;
  }
}

EglContext::~EglContext() {
  EGLDisplay display = shared().display;
  if (eglGetCurrentContext() == context_)
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  if (surface_ != nullptr) eglDestroySurface(display, surface_);
  eglDestroyContext(display, context_);
  releaseDisplay();
}

void EglContext::makeCurrent() {
  if (eglGetCurrentContext() == context_) return;
  if (eglMakeCurrent(shared().display, surface_, surface_, context_) != EGL_TRUE) {
    const EGLint code = eglGetError();
    // glvnd allows one current context per thread across EGL and GLX.
    const std::string hint =
        code == EGL_BAD_ACCESS ? ": a context of another API (a GLFW/GLX window?) is current on this thread; "
                                 "release it first (Window::releaseCurrent)"
                               : "";
    throw SystemError("cannot make the EGL context current (" + eglErrorName(code) + ")" + hint);
  }
}

void EglContext::release() {
  if (eglGetCurrentContext() == context_) {
    eglMakeCurrent(shared().display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  }
}

const std::string& EglContext::platform() const {
  return shared().platform;
}

}  // namespace fala::render
