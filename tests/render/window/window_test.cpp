// The GLFW window path, run under xvfb-run (see ../CMakeLists.txt): a 3.3 core
// context through GLX on Mesa, the same renderer as offscreen, mouse orbit and zoom.
#include <gtest/gtest.h>

#define GLFW_INCLUDE_NONE
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <thread>

#include <GLFW/glfw3.h>

#include "fala/render/image_measures.h"
#include "fala/render/offscreen_renderer.h"
#include "fala/render/window.h"

#include "test_meshes.h"

namespace fala::render {
namespace {

WindowOptions testWindow() {
  WindowOptions o;
  o.title = "fala render test";
  o.width = 320;
  o.height = 240;
  o.vsync = false;
  return o;
}

std::vector<uint8_t> drawAndRead(Window& w) {
  w.drawFrame();
  std::vector<uint8_t> rgba = w.readBackBuffer();
  w.swapBuffers();
  return rgba;
}

TEST(Window, HasAnOpenGl33CoreContext) {
  Window w(testWindow());
  const GlInfo info = currentGlInfo();
  std::cout << "window GL: " << info.version << " | " << info.renderer << "\n";
  EXPECT_GE(info.major * 10 + info.minor, 33);
  EXPECT_TRUE(info.core);
  EXPECT_EQ(w.framebufferWidth(), 320);
  EXPECT_EQ(w.framebufferHeight(), 240);
}

TEST(Window, DrawsTheSameFrameAsTheOffscreenPath) {
  const face::HeadMesh mesh = test::sphereMesh();
  Window w(testWindow());
  w.renderer().upload(mesh);
  w.camera() = frameBox(meshBounds(mesh), 320.0f / 240.0f, 0.8f);
  const std::vector<uint8_t> onScreen = drawAndRead(w);
  const uint8_t* bg = w.renderer().lighting().background;
  ASSERT_EQ(onScreen.size(), 320u * 240u * 4u);
  const auto box = foregroundBounds(onScreen, 320, 240, bg);
  ASSERT_TRUE(box.has_value());
  EXPECT_NEAR(box->x + box->width / 2.0, 160.0, 2.0);
  EXPECT_NEAR(box->y + box->height / 2.0, 120.0, 2.0);

  // One current context per thread across GLX and EGL (glvnd): hand over explicitly.
  w.releaseCurrent();
  OffscreenOptions options;
  options.width = 320;
  options.height = 240;
  OffscreenRenderer offscreen(options);
  offscreen.setMesh(mesh);
  const Image offImage = offscreen.render(w.camera());
  offscreen.context().release();
  // Same llvmpipe, same shader: at most a sliver of pixels may differ (window visuals carry no alpha).
  const size_t differing = differingPixelCount(onScreen, offImage.rgba);
  std::cout << "pixels differing between the window and the offscreen frame: " << differing << "\n";
  EXPECT_LT(differing, 320u * 240u / 100u);
  w.makeCurrent();
  EXPECT_EQ(drawAndRead(w), onScreen) << "window frames repeat byte for byte";
}

TEST(Window, DragOrbitsAndScrollZooms) {
  const face::HeadMesh mesh = test::sphereMesh();
  Window w(testWindow());
  w.renderer().upload(mesh);
  w.camera() = frameBox(meshBounds(mesh), 320.0f / 240.0f, 0.5f);
  const uint8_t* bg = w.renderer().lighting().background;
  const auto before = drawAndRead(w);
  const auto b0 = foregroundBounds(before, 320, 240, bg);

  w.onDrag(100.0, 0.0);
  EXPECT_NEAR(w.camera().yaw_rad, -100.0 * Window::kOrbitRadPerPixel, 1e-6);
  const auto turned = drawAndRead(w);
  EXPECT_GT(differingPixelCount(before, turned), 1000u) << "the lighting moves across the sphere";

  const float d = w.camera().distance;
  w.onScroll(3.0);
  EXPECT_NEAR(w.camera().distance, d * std::pow(Window::kZoomPerNotch, 3.0), 1e-4 * d);
  const auto b1 = foregroundBounds(drawAndRead(w), 320, 240, bg);
  ASSERT_TRUE(b0 && b1);
  EXPECT_GT(b1->height, b0->height * 1.25) << "zoomed in by 1/0.9^3 = 1.37";
}

#ifdef FALA_XDOTOOL
// A real pointer drag through the X server reaches the orbit through GLFW's callbacks.
TEST(Window, XdotoolDragTurnsTheCamera) {
  Window w(testWindow());
  for (int i = 0; i < 20; ++i) {  // let the window map
    w.pollEvents();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  int x = 0, y = 0;
  glfwGetWindowPos(w.handle(), &x, &y);
  const int cx = x + 160, cy = y + 120;
  const std::string cmd = std::string(FALA_XDOTOOL) + " mousemove " + std::to_string(cx) + " " +
                          std::to_string(cy) + " sleep 0.1 mousedown 1 sleep 0.1 mousemove " +
                          std::to_string(cx + 60) + " " + std::to_string(cy) + " sleep 0.1 mouseup 1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  for (int i = 0; i < 50 && w.camera().yaw_rad == 0.0f; ++i) {
    w.pollEvents();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_NEAR(w.camera().yaw_rad, -60.0 * Window::kOrbitRadPerPixel, 1e-3);
}
#endif

}  // namespace
}  // namespace fala::render
