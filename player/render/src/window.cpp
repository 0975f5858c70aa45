#include "fala/render/window.h"

#define GLFW_INCLUDE_NONE
#include <cmath>
#include <cstring>
#include <string>

#include <GLFW/glfw3.h>

#include "fala/core/error.h"

#include "gl.h"

namespace fala::render {
namespace {

int gGlfwUsers = 0;  // GLFW is main-thread only, so no lock

std::string lastGlfwError() {
  const char* description = nullptr;
  glfwGetError(&description);
  return description != nullptr ? description : "no description";
}

void acquireGlfw() {
  if (gGlfwUsers == 0 && glfwInit() != GLFW_TRUE) {
    throw SystemError("no display: cannot open a window (" + lastGlfwError() +
                      "); run under xvfb-run, or set DISPLAY to a running X server");
  }
  ++gGlfwUsers;
}

void releaseGlfw() {
  if (--gGlfwUsers == 0) glfwTerminate();
}

Window* self(GLFWwindow* w) {
  return static_cast<Window*>(glfwGetWindowUserPointer(w));
}

}  // namespace

Window::Window(const WindowOptions& options) {
  acquireGlfw();
  glfwDefaultWindowHints();
  glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_API);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_DEPTH_BITS, 24);
  glfwWindowHint(GLFW_VISIBLE, options.visible ? GLFW_TRUE : GLFW_FALSE);
  glfwWindowHint(GLFW_SAMPLES, options.samples > 1 ? options.samples : 0);
  window_ = glfwCreateWindow(options.width, options.height, options.title.c_str(), nullptr, nullptr);
  if (window_ == nullptr) {
    const std::string why = lastGlfwError();
    releaseGlfw();
    throw SystemError("no OpenGL 3.3 core context for a window (" + why + ")");
  }
  glfwMakeContextCurrent(window_);
  glfwSwapInterval(options.vsync ? 1 : 0);
  try {
    const GlInfo info = currentGlInfo();
    if (info.major * 10 + info.minor < 33 || !info.core) {
      throw SystemError("the window's context is OpenGL " + info.version + ", not a 3.3 core profile");
    }
    GLint given = 0;
    glGetIntegerv(GL_SAMPLES, &given);
    samples_ = given;
    if (samples_ > 1) glEnable(GL_MULTISAMPLE);  // on by default in GL; said for clarity
    renderer_ = std::make_unique<HeadRenderer>(options.lighting);
  } catch (...) {
    glfwDestroyWindow(window_);
    releaseGlfw();
    throw;
  }
  glfwSetWindowUserPointer(window_, this);
  glfwSetCursorPosCallback(window_, &Window::cursorCallback);
  glfwSetMouseButtonCallback(window_, &Window::buttonCallback);
  glfwSetScrollCallback(window_, &Window::scrollCallback);
}

Window::~Window() {
  glfwMakeContextCurrent(window_);
  // Fails while an EGL context holds this thread (glvnd): then the renderer's
  // names must not be deleted in that other context; the window's context frees them.
  if (glfwGetCurrentContext() != window_) renderer_->forgetGlObjects();
  renderer_.reset();
  glfwDestroyWindow(window_);
  releaseGlfw();
}

bool Window::shouldClose() const {
  return glfwWindowShouldClose(window_) == GLFW_TRUE;
}
void Window::requestClose() {
  glfwSetWindowShouldClose(window_, GLFW_TRUE);
}
void Window::pollEvents() {
  glfwPollEvents();
}
void Window::swapBuffers() {
  glfwSwapBuffers(window_);
}
void Window::makeCurrent() {
  glfwMakeContextCurrent(window_);
}
void Window::releaseCurrent() {
  glfwMakeContextCurrent(nullptr);
}

int Window::framebufferWidth() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return w;
}

int Window::framebufferHeight() const {
  int w = 0, h = 0;
  glfwGetFramebufferSize(window_, &w, &h);
  return h;
}

void Window::drawFrame() {
  makeCurrent();
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  renderer_->draw(camera_, framebufferWidth(), framebufferHeight());
}

std::vector<uint8_t> Window::readBackBuffer() const {
  const int w = framebufferWidth(), h = framebufferHeight();
  glfwMakeContextCurrent(window_);
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  const size_t row = static_cast<size_t>(w) * 4;
  std::vector<uint8_t> bottomUp(row * h), rgba(row * h);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, bottomUp.data());
  detail::checkGl("reading the window's back buffer");
  for (int y = 0; y < h; ++y) std::memcpy(rgba.data() + row * y, bottomUp.data() + row * (h - 1 - y), row);
  return rgba;
}

void Window::onDrag(double dx_px, double dy_px) {
  // Dragging right turns the head to the viewer's right: the eye moves to -x.
  camera_.orbit(static_cast<float>(-dx_px * kOrbitRadPerPixel),
                static_cast<float>(dy_px * kOrbitRadPerPixel));
}

void Window::onScroll(double dy_notches) {
  camera_.zoom(static_cast<float>(std::pow(kZoomPerNotch, dy_notches)));
}

void Window::cursorCallback(GLFWwindow* w, double x, double y) {
  Window* win = self(w);
  if (win->dragging_) win->onDrag(x - win->lastX_, y - win->lastY_);
  win->lastX_ = x;
  win->lastY_ = y;
}

void Window::buttonCallback(GLFWwindow* w, int button, int action, int /*mods*/) {
  if (button != GLFW_MOUSE_BUTTON_LEFT) return;
  Window* win = self(w);
  // The drag starts from the last cursor event, not from glfwGetCursorPos: that
  // asks the X server for the pointer NOW, which may be ahead of the queued events.
  win->dragging_ = action == GLFW_PRESS;
}

void Window::scrollCallback(GLFWwindow* w, double /*dx*/, double dy) {
  self(w)->onScroll(dy);
}

}  // namespace fala::render
