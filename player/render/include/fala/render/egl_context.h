// An OpenGL 3.3 core context with no window and no display server, for
// offline rendering and tests: EGL on Mesa's surfaceless platform
// (EGL_PLATFORM_SURFACELESS_MESA), with the default display and the device
// platform as fallbacks. Drawing goes into an FBO (framebuffer.h); the context
// itself has no surface (EGL_KHR_surfaceless_context) or a 1x1 pbuffer.
// See docs/render.md "Context creation".
#pragma once

#include <string>

namespace fala::render {

/// What the current GL context is (glGetString), for logs and reports.
struct GlInfo {
  std::string version;   ///< GL_VERSION, e.g. "4.5 (Core Profile) Mesa 22.3.6"
  std::string renderer;  ///< GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  std::string vendor;
  std::string glsl;  ///< GL_SHADING_LANGUAGE_VERSION
  int major = 0;
  int minor = 0;
  bool core = false;  ///< GL_CONTEXT_CORE_PROFILE_BIT set
};

/// GlInfo of the context current on this thread.
GlInfo currentGlInfo();

/// An offscreen OpenGL >= 3.3 core-profile context. Several may live in one
/// process (they share one reference-counted EGL display). Construction makes
/// it current on the calling thread. Throws fala::SystemError naming the step
/// that failed (no EGL display, no config, no 3.3 core context, ...).
class EglContext {
 public:
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  /// Makes this context current on the calling thread (no-op if it is).
  /// Throws SystemError when it cannot, e.g. while a GLX (GLFW window) context
  /// is current on this thread: glvnd allows one current context per thread
  /// across EGL and GLX, so release the window's context first.
  void makeCurrent();
  /// Detaches this context from the calling thread if it is current.
  void release();

  /// Which EGL platform gave the display: "surfaceless", "default" or "device".
  const std::string& platform() const;
  /// True when the context is current without any surface (no pbuffer).
  bool surfaceless() const { return surface_ == nullptr; }

 private:
  void* context_ = nullptr;  // EGLContext
  void* surface_ = nullptr;  // EGLSurface (1x1 pbuffer) or null when surfaceless
};

}  // namespace fala::render
