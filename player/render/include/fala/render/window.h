// A GLFW window with an OpenGL 3.3 core context (GLX under X11/Xvfb) drawing
// the same HeadRenderer into its default framebuffer: the live preview
// (`fala preview`) and, later, the voting GUI. Mouse drag orbits the camera
// (left button), the scroll wheel zooms. GLFW must be used from the main thread.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "fala/render/camera.h"
#include "fala/render/egl_context.h"
#include "fala/render/head_renderer.h"

struct GLFWwindow;

namespace fala::render {

struct WindowOptions {
  std::string title = "fala";
  int width = 640;
  int height = 480;
  bool visible = true;
  bool vsync = true;
  /// MSAA samples of the default framebuffer (GLFW_SAMPLES); ≤ 1 = off. The
  /// server may give fewer (or none): samples() says what was given.
  int samples = 0;
  Lighting lighting = studioLighting();
};

class Window {
 public:
  /// Opens the window and makes its context current. Throws SystemError
  /// "no display: run under xvfb-run ..." when GLFW cannot reach a display,
  /// and a SystemError naming the missing 3.3 core context otherwise.
  explicit Window(const WindowOptions& options = {});
  ~Window();
  Window(const Window&) = delete;
  Window& operator=(const Window&) = delete;

  bool shouldClose() const;
  void requestClose();
  void pollEvents();
  void swapBuffers();
  /// Makes the window's context current; an EGL context current on this
  /// thread must be released first (EglContext::release).
  void makeCurrent();
  /// Detaches any GL context from this thread (before using an EglContext).
  void releaseCurrent();

  /// Framebuffer size in pixels (may differ from the window size on HiDPI).
  int framebufferWidth() const;
  int framebufferHeight() const;
  /// MSAA samples of the default framebuffer as created (GL_SAMPLES; 0 = none).
  int samples() const { return samples_; }

  /// Draws the mesh with the window's camera into the default framebuffer.
  void drawFrame();
  /// Reads the back buffer (call after drawFrame, before swapBuffers) as
  /// RGBA8 with row 0 at the top.
  std::vector<uint8_t> readBackBuffer() const;

  Camera& camera() { return camera_; }
  HeadRenderer& renderer() { return *renderer_; }
  GLFWwindow* handle() const { return window_; }

  /// Input handlers (called by the GLFW callbacks; public for scripted use):
  /// a drag of (dx, dy) pixels orbits by kOrbitRadPerPixel; a scroll of dy
  /// notches zooms by kZoomPerNotch^dy.
  void onDrag(double dx_px, double dy_px);
  void onScroll(double dy_notches);
  static constexpr double kOrbitRadPerPixel = 0.01;
  static constexpr double kZoomPerNotch = 0.9;

 private:
  static void cursorCallback(GLFWwindow* w, double x, double y);
  static void buttonCallback(GLFWwindow* w, int button, int action, int mods);
  static void scrollCallback(GLFWwindow* w, double dx, double dy);

  GLFWwindow* window_ = nullptr;
  Camera camera_;
  std::unique_ptr<HeadRenderer> renderer_;
  int samples_ = 0;
  bool dragging_ = false;
  double lastX_ = 0.0;
  double lastY_ = 0.0;
};

}  // namespace fala::render
